//! `relief shot`: one frame headless, to a PNG (or a float32 EXR of a numeric output). With a
//! script that has a timeline the session plays it to `--time` first, so the shot is the
//! frame the window and `relief record` show then, captions included.

use super::{
    open_workspace, refused_lines, say, scene_from, textures, usage, Failure, SceneOptions,
};
use crate::gpu::headless::Headless;
use crate::gpu::GpuError;
use crate::render::{Kind, Output};
use crate::scene::{Scene, View};
use crate::script::ScriptError;
use crate::script::ScriptSet;
use crate::session::{Canvas, Frames, Session, SessionError, StepTarget};
use crate::textures::TextureImage;
use crate::workspace::Workspace;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub struct ShotOptions {
    /// The workspace folder.
    pub root: PathBuf,
    /// A script whose surfaces join the f cycle (and whose timeline plays).
    pub script: Option<PathBuf>,
    /// Where to write the image; None: only `--print-state`.
    pub output: Option<PathBuf>,
    pub size: (u32, u32),
    /// What to write: the lit colour image, or a numeric output.
    pub aov: Output,
    /// Print every property as `name=value` after the options.
    pub print_state: bool,
    /// Print the frame's GPU counters as `name=value` (primitives, gpu_*_ms).
    pub stats: bool,
    /// `--step N|TITLE`: the frame where that step of the timeline begins, instead of
    /// `--time`.
    pub step: Option<String>,
    pub scene: SceneOptions,
}

fn check_extension(path: &Path, aov: Output) -> Result<(), Failure> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let ok = match aov {
        Output::Color => matches!(ext.as_str(), "png" | "jpg" | "jpeg" | "bmp"),
        _ => ext == "exr",
    };
    if ok {
        return Ok(());
    }
    Err(usage(match aov {
        Output::Color => format!(
            "-o {}: a colour shot is written as .png (or .jpg, .bmp)",
            path.display()
        ),
        _ => format!(
            "-o {}: --aov position/normal writes float32 OpenEXR: name the file .exr",
            path.display()
        ),
    }))
}

/// Plays the session's timeline to `t` seconds, or to where `--step` begins; its errors go
/// to stderr (each event that fails changes nothing), and q stops it there. A shot has one
/// frame, `-o`: the timeline's stills and F12 frames are `relief record`'s and `relief
/// test`'s.
fn play_to(
    session: &mut Session,
    t: f64,
    step: Option<&str>,
    err: &mut dyn Write,
) -> Result<(), Failure> {
    struct Stderr<'a>(&'a mut dyn Write);
    impl Frames for Stderr<'_> {
        fn error(&mut self, e: &ScriptError) {
            let _ = writeln!(self.0, "{e}");
        }
    }
    let Some(step) = step else {
        // Played::Stopped comes only from a still or an F12 frame, which a shot does not take.
        let _ = session.play_on(t, &mut Stderr(err));
        return Ok(());
    };
    let target = match step.parse::<usize>() {
        Ok(0) => return Err(usage("--step 0: steps count from 1")),
        Ok(n) => StepTarget::Index(n - 1),
        Err(_) => StepTarget::Title(step.to_string()),
    };
    session
        .go_to_step(target, &mut Stderr(err))
        .map_err(|e| usage(format!("--step {step}: {e}")))
}

/// What a shot drew with, handed back so that the caller decides when the GL context goes:
/// dropping it releases the context (a test that takes many shots in one process), while
/// `relief shot` ends the process with it alive (`exit_now` in src/process.rs): tearing down
/// the context and the driver only repeats what the kernel does (docs/performance.md).
#[must_use = "dropping it releases the GL context"]
pub struct Drawn(Option<Session>);

impl Drawn {
    /// Whether a frame was drawn (false for `--print-state` alone).
    pub fn drew(&self) -> bool {
        self.0.is_some()
    }
}

pub fn shot(
    options: &ShotOptions,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Drawn, Failure> {
    let since = Since(std::time::Instant::now());
    let output = options.output.as_ref();
    let draws = options.stats || output.is_some_and(|o| check_extension(o, options.aov).is_ok());
    let (loaded, headless) = load(options, draws, &since);
    let (workspace, surfaces, images, skipped) = loaded?;
    say(err, surfaces.warnings());
    say(err, skipped);
    let mut session = Session::new(surfaces.clone(), Scene::default());
    // A script's timeline plays to --time (timeline seconds) instead of the clock jumping.
    let timeline = session.player().has_timeline();
    if options.step.is_some() && !timeline {
        return Err(usage(
            "--step: the scripts have no timeline, so no steps (docs/scripting.md, \"Presenting\")",
        ));
    }
    let time = options.scene.time.unwrap_or(0.0);
    let args = &SceneOptions {
        time: if timeline { None } else { options.scene.time },
        ..options.scene.clone()
    };
    session.scene = scene_from(args, options.size, images.len(), &surfaces)?;
    if output.is_none() && !options.stats {
        return state_only(options, session, timeline, time, out, err);
    }
    if let Some(output) = output {
        check_extension(output, options.aov)?;
    }
    let headless = headless
        .expect("a context is made whenever a frame is drawn")
        .map_err(usage)?;
    let kinds = kinds_for(options.aov, timeline, &session.scene);
    let (canvas, refused) = Canvas::on(headless, &workspace, images, &kinds).map_err(usage)?;
    since.log("context, programs and textures ready");
    say(err, refused_lines(&refused));
    if !refused.is_empty() {
        // Fewer textures made it to the GPU: re-apply the options against the real cycle.
        let count = canvas.textures.len();
        session.scene = scene_from(args, options.size, count, &surfaces)?;
    }
    if options.stats {
        canvas.renderer.enable_stats(&canvas.gpu);
    }
    session.attach(canvas);
    if timeline {
        play_to(&mut session, time, options.step.as_deref(), err)?;
    }
    write_frame(options, &mut session, &since)?;
    if options.print_state {
        print_state(&session.scene, out);
    }
    if options.stats {
        let stats = session.canvas().and_then(|c| c.renderer.wait_stats());
        for line in stat_lines(stats) {
            let _ = writeln!(out, "{line}");
        }
    }
    Ok(Drawn(Some(session)))
}

/// Logs when each of a shot's steps is done, from its start.
struct Since(std::time::Instant);

impl Since {
    fn log(&self, what: &str) {
        log::info!(
            "shot: {what} at {:.1} ms",
            self.0.elapsed().as_secs_f64() * 1e3
        )
    }
}

/// The workspace, its scripts' surfaces, its textures and the lines of those skipped.
type Loaded = (Workspace, Arc<ScriptSet>, Vec<TextureImage>, Vec<String>);

/// The workspace loaded and, when the shot `draws`, the context made.
fn load(
    options: &ShotOptions,
    draws: bool,
    since: &Since,
) -> (Result<Loaded, Failure>, Option<Result<Headless, GpuError>>) {
    // The context is made on this thread (it is current where it was made) while a helper
    // loads the scripts and decodes the textures: the driver's start-up and that work
    // overlap (docs/performance.md).
    std::thread::scope(|s| {
        let loading = s.spawn(|| {
            let (workspace, surfaces) = open_workspace(&options.root, options.script.clone())?;
            let (images, skipped) = textures(&workspace);
            since.log("scripts and textures loaded");
            Ok::<_, Failure>((workspace, surfaces, images, skipped))
        });
        let headless = draws.then(Headless::new);
        since.log("context made");
        let loaded = loading
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (loaded, headless)
    })
}

/// `--print-state` without a frame: the properties after the timeline, if any.
fn state_only(
    options: &ShotOptions,
    mut session: Session,
    timeline: bool,
    time: f64,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Drawn, Failure> {
    if !options.print_state {
        return Err(usage("shot: give -o OUT.png (or --print-state, --stats)"));
    }
    if timeline {
        // No renderer: probe() in the timeline reports that it needs one.
        play_to(&mut session, time, options.step.as_deref(), err)?;
    }
    print_state(&session.scene, out);
    Ok(Drawn(None))
}

/// The programs a shot links up front, so that their errors fail it. The programs this
/// shot draws with are linked now; the others only if a timeline's frame needs them
/// (docs/performance.md). A timeline may change the view, the axes or the output on the
/// way to --time: it gets every program up front, so a broken one fails the shot rather
/// than a frame.
fn kinds_for(aov: Output, timeline: bool, scene: &Scene) -> Vec<Kind> {
    match aov {
        _ if timeline => Kind::ALL.to_vec(),
        Output::Color => {
            let mut kinds = vec![Kind::Deco];
            kinds.push(match scene.view {
                View::Shaded => Kind::Surface,
                View::Heat => Kind::SurfaceHeat,
            });
            if scene.axes {
                kinds.push(Kind::DecoWide);
            }
            kinds
        }
        _ => vec![Kind::SurfaceAov],
    }
}

/// Draws and reads back the frame, and writes it to `-o` when given.
fn write_frame(options: &ShotOptions, session: &mut Session, since: &Since) -> Result<(), Failure> {
    let frame = match (options.aov, session.canvas()) {
        // The scene with the timeline's captions, as the window and `record` show it.
        (Output::Color, _) => session.frame().map(crate::capture::Frame::Color),
        (aov, Some(canvas)) => canvas.render(&session.scene, aov).map_err(Into::into),
        (_, None) => Err(SessionError::NoRenderer("no renderer")),
    }
    .map_err(usage)?;
    since.log("frame read back");
    if let Some(output) = &options.output {
        frame.save(output)?;
        since.log("image written");
    }
    Ok(())
}

/// Every property as `name=value`, a line each.
fn print_state(scene: &Scene, out: &mut dyn Write) {
    for line in scene.state_lines() {
        let _ = writeln!(out, "{line}");
    }
}

/// `--stats`: the counters of the frame just drawn, one `name=value` a line; the times are
/// `n/a` when the driver gave none.
pub fn stat_lines(stats: Option<crate::gpu::query::FrameStats>) -> Vec<String> {
    let ms = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{v:.3}"));
    vec![
        format!(
            "primitives={}",
            stats.map_or("n/a".to_string(), |s| s.primitives.to_string())
        ),
        format!("gpu_surface_ms={}", ms(stats.map(|s| s.surface_ms))),
        format!("gpu_deco_ms={}", ms(stats.map(|s| s.deco_ms))),
        format!("gpu_frame_ms={}", ms(stats.map(|s| s.frame_ms))),
    ]
}
