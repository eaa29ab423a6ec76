//! The command line (SPEC §4): parses arguments, picks a mode, nothing else.

use clap::{Args, Parser, Subcommand, ValueEnum};
use relief::capture::Offscreen;
use relief::render::Output;
use relief::scene::Scene;
use relief::script::ScriptSet;
use relief::textures::TextureImage;
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "relief",
    version,
    about = "A live playground for tessellated, displaced surfaces"
)]
struct Cli {
    #[command(subcommand)]
    verb: Option<Verb>,
    /// A Rhai script whose surfaces join the f cycle (after scripts/*.rhai).
    script: Option<PathBuf>,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    scene: SceneArgs,
}

#[derive(Args, Clone)]
struct Common {
    /// The workspace folder (shaders/, scripts/, textures/); default: the current directory.
    #[arg(long, global = true, value_name = "DIR", default_value = ".")]
    root: PathBuf,
}

#[derive(Args, Clone, Default)]
struct SceneArgs {
    /// Key presses applied in order, e.g. "f f g PAGEUP" (the window's key names).
    #[arg(long, value_name = "KEYS", default_value = "")]
    keys: String,
    /// Set a scene property, e.g. --set z_scale=2 (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    sets: Vec<String>,
    /// Scene time in seconds (runs the animation when it is unpaused).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    time: Option<f64>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum Aov {
    Color,
    /// The displaced position as drawn (the tessellated, clipped geometry).
    Position,
    /// The evaluation stage's numerical normal as drawn.
    Normal,
    /// The exact surface's position at each pixel.
    SurfacePosition,
    /// The exact surface's normal at each pixel.
    SurfaceNormal,
}

#[derive(Subcommand)]
enum Verb {
    /// Render one frame headless to a PNG (or, with --aov position|normal, a float32 EXR).
    Shot {
        /// A Rhai script whose surfaces join the f cycle (after scripts/*.rhai).
        script: Option<PathBuf>,
        /// Where to write the image.
        #[arg(short = 'o', long = "output", value_name = "OUT")]
        output: Option<PathBuf>,
        /// Image size in pixels.
        #[arg(long, value_name = "WxH", default_value = "900x600", value_parser = parse_size)]
        size: (u32, u32),
        /// What to write: the lit colour image, or world position/normal per pixel.
        #[arg(long, value_enum, default_value = "color")]
        aov: Aov,
        /// Print the scene state (name=value lines) after the keys and sets.
        #[arg(long)]
        print_state: bool,
        #[command(flatten)]
        scene: SceneArgs,
    },
    /// Render a script's timeline headless, with a fixed timestep, to numbered PNGs in DIR or
    /// to a video (OUT.mp4, OUT.webm: needs ffmpeg).
    Record(RecordArgs),
    /// Run test scripts headless: compare each screenshot(name) with
    /// golden/<script>/<name>.png beside the script and check every assert (exit 1 on failure).
    Test {
        /// Test scripts, or folders of them (default: tests/scenes).
        paths: Vec<PathBuf>,
        /// Write the goldens (new or differing) instead of failing.
        #[arg(long)]
        bless: bool,
        /// Also write the results as JUnit XML to FILE.
        #[arg(long, value_name = "FILE")]
        junit: Option<PathBuf>,
    },
    /// Print the GLSL that relief generates from a script's surfaces.
    Transpile {
        /// The Rhai script.
        script: PathBuf,
    },
    /// Compile every shader program headless and print all diagnostics (exit 1 on errors).
    Check {
        /// Workspace folders, shaders/ folders or shader files (default: the workspace).
        paths: Vec<PathBuf>,
    },
    /// Write the default shaders/, scripts/ and textures/ into DIR to edit.
    Init {
        /// The folder to create or fill (existing files are kept).
        dir: PathBuf,
    },
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("expected WIDTHxHEIGHT such as 900x600, each 1..=16384, got {text:?}");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        return Err(bad());
    }
    Ok((w, h))
}

fn parse_fps(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(f) if f.is_finite() && f > 0.0 && f <= 1000.0 => Ok(f),
        _ => Err(format!(
            "expected frames per second in (0, 1000], got {text:?}"
        )),
    }
}

fn parse_duration(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(d) if (0.0..=86_400.0).contains(&d) => Ok(d),
        _ => Err(format!("expected seconds in [0, 86400], got {text:?}")),
    }
}

/// A failure: the message (one line per problem) and the exit code.
struct Failure(String, u8);

fn usage(message: impl ToString) -> Failure {
    Failure(message.to_string(), 2)
}

/// Opens the workspace with the verb's SCRIPT and loads its scripts' surfaces.
fn open_workspace(
    root: &Path,
    script: Option<PathBuf>,
) -> Result<(Workspace, std::sync::Arc<ScriptSet>), Failure> {
    let mut workspace = Workspace::open(root).map_err(usage)?.with_script(script);
    let set = workspace.load_scripts().map_err(usage)?;
    for w in set.warnings() {
        eprintln!("{w}");
    }
    Ok((workspace, set))
}

/// Decodes the workspace's textures; a bad file is reported and skipped, never fatal.
fn textures(workspace: &Workspace) -> Vec<TextureImage> {
    let (good, bad) = workspace.load_textures();
    for e in bad {
        eprintln!("relief: {e} (skipped; the other textures stay)");
    }
    good
}

fn scene_from(
    args: &SceneArgs,
    size: (u32, u32),
    texture_count: usize,
    scripts: &ScriptSet,
) -> Result<Scene, Failure> {
    let mut scene = scripts.scene(size.0, size.1, texture_count);
    scene
        .configure_with(&args.sets, &args.keys, args.time, &mut |scene, key| {
            scripts
                .press(key, scene)
                .map(|effects| {
                    effects
                        .last()
                        .copied()
                        .unwrap_or(relief::scene::Effect::None)
                })
                .map_err(|e| e.to_string())
        })
        .map_err(usage)?;
    Ok(scene)
}

fn check_extension(path: &Path, aov: Aov) -> Result<(), Failure> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let ok = match aov {
        Aov::Color => matches!(ext.as_str(), "png" | "jpg" | "jpeg" | "bmp"),
        _ => ext == "exr",
    };
    if ok {
        return Ok(());
    }
    Err(usage(match aov {
        Aov::Color => format!(
            "-o {}: a colour shot is written as .png (or .jpg, .bmp)",
            path.display()
        ),
        _ => format!(
            "-o {}: --aov position/normal writes float32 OpenEXR: name the file .exr",
            path.display()
        ),
    }))
}

fn shot(
    root: &Path,
    script: Option<PathBuf>,
    output: Option<PathBuf>,
    size: (u32, u32),
    aov: Aov,
    print_state: bool,
    args: &SceneArgs,
) -> Result<(), Failure> {
    let started = std::time::Instant::now();
    let since = |what: &str| {
        log::info!(
            "shot: {what} at {:.1} ms",
            started.elapsed().as_secs_f64() * 1e3
        )
    };
    let (workspace, surfaces) = open_workspace(root, script)?;
    let images = textures(&workspace);
    since("scripts and textures loaded");
    // A script's timeline plays to --time (timeline seconds) instead of the clock jumping.
    let player = relief::script::player::Player::new(&surfaces);
    let timeline = player.has_timeline();
    let time = args.time;
    let args = &SceneArgs {
        time: if timeline { None } else { args.time },
        ..args.clone()
    };
    let mut scene = scene_from(args, size, images.len(), &surfaces)?;
    let print = |scene: &Scene| {
        for line in scene.state_lines() {
            println!("{line}");
        }
    };
    let Some(output) = output else {
        if print_state {
            if timeline {
                // No renderer: probe() in the timeline reports that it needs one.
                play_to(None, &surfaces, &mut scene, player, time.unwrap_or(0.0));
            }
            print(&scene);
            return Ok(());
        }
        return Err(usage("shot: give -o OUT.png (or --print-state)"));
    };
    check_extension(&output, aov)?;
    let (offscreen, refused) = Offscreen::new(&workspace, &images).map_err(usage)?;
    since("context, programs and textures ready");
    for e in &refused {
        eprintln!("relief: {e} (skipped)");
    }
    if !refused.is_empty() {
        // Fewer textures made it to the GPU: re-apply the options against the real cycle.
        scene = scene_from(args, size, offscreen.renderer.texture_count(), &surfaces)?;
    }
    let mode = match aov {
        Aov::Color => Output::Color,
        Aov::Position => Output::Position,
        Aov::Normal => Output::Normal,
        Aov::SurfacePosition => Output::SurfacePosition,
        Aov::SurfaceNormal => Output::SurfaceNormal,
    };
    let captions = if timeline {
        play_to(
            Some((&offscreen, &images)),
            &surfaces,
            &mut scene,
            player,
            time.unwrap_or(0.0),
        )
    } else {
        Vec::new()
    };
    let frame = if mode == Output::Color && !captions.is_empty() {
        // The timeline's captions, as `record` burns them in.
        let mut painter = relief::caption::CaptionPainter::new(offscreen.gpu()).map_err(usage)?;
        let lines: Vec<&str> = captions.iter().map(String::as_str).collect();
        relief::capture::render_captioned(
            offscreen.gpu(),
            &offscreen.renderer,
            &scene,
            &mut painter,
            &lines,
        )
        .map(relief::capture::Frame::Color)
        .map_err(usage)?
    } else {
        offscreen.render(&scene, mode).map_err(usage)?
    };
    since("frame read back");
    frame.save(&output).map_err(usage)?;
    since("image written");
    if print_state {
        print(&scene);
    }
    Ok(())
}

#[derive(Args)]
struct RecordArgs {
    /// The Rhai script whose timeline plays.
    script: PathBuf,
    /// A folder for frame_00000.png, ... or a video file (.mp4, .webm, .mkv, .mov, .gif).
    #[arg(short = 'o', long = "output", value_name = "DIR|OUT.mp4")]
    output: PathBuf,
    /// Frames per second.
    #[arg(long, default_value = "30", value_parser = parse_fps)]
    fps: f64,
    /// Seconds to record (default: until the timeline ends).
    #[arg(long, value_name = "SECONDS", value_parser = parse_duration, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Frame size in pixels (default: the script's size(), else 900x600).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
    #[command(flatten)]
    scene: SceneArgs,
}

fn record(root: &Path, args: RecordArgs) -> Result<(), Failure> {
    use relief::capture::record::{self, Sink, Take, Writer};
    let (workspace, scripts) = open_workspace(root, Some(args.script.clone()))?;
    let images = textures(&workspace);
    let player = relief::script::player::Player::new(&scripts);
    if args.duration.is_none() && !(player.has_timeline() && player.end() > 0.0) {
        return Err(usage(format!(
            "{}: the script's timeline is empty (no at/wait/tween/camera_path/caption); give --duration SECONDS",
            args.script.display()
        )));
    }
    let size = args.size.or(scripts.size()).unwrap_or((900, 600));
    let sink = Sink::for_output(&args.output);
    let stills = match &sink {
        Sink::Pngs(dir) => {
            // Frames of an earlier, longer recording would pass for this one's.
            let old = record::clear_frames(dir).map_err(usage)?;
            if old > 0 {
                eprintln!("relief: replacing {old} frames in {}", dir.display());
            }
            dir.clone()
        }
        Sink::Video(path) => path.parent().map(Path::to_path_buf).unwrap_or_default(),
    };
    let scene = scene_from(&args.scene, size, images.len(), &scripts)?;
    let (offscreen, refused) = Offscreen::new(&workspace, &images).map_err(usage)?;
    for e in &refused {
        eprintln!("relief: {e} (skipped)");
    }
    let frames = args.duration.map(|d| record::frame_count(d, args.fps));
    let writer = Writer::new(sink, size.0, size.1, args.fps).map_err(usage)?;
    let bar = indicatif::ProgressBar::new(
        frames.unwrap_or_else(|| record::frame_count(player.end(), args.fps)) as u64,
    );
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "relief record {bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let take = Take {
        offscreen: &offscreen,
        scripts: &scripts,
        textures: &images,
        fps: args.fps,
        frames,
        stills,
    };
    let mut reported = Vec::new();
    let started = std::time::Instant::now();
    let recorded = record::record_timeline(
        &take,
        scene,
        writer,
        &mut |done, expected| {
            bar.set_length(expected as u64);
            bar.set_position(done as u64);
        },
        &mut |cue| {
            if let relief::script::player::Cue::Failure(e) | relief::script::player::Cue::Error(e) =
                &cue
            {
                let line = e.to_string();
                if !reported.contains(&line) {
                    bar.suspend(|| eprintln!("{line}"));
                    reported.push(line);
                }
            }
        },
    )
    .map_err(usage)?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    eprintln!(
        "relief: recorded {} frames ({}x{}, {} fps, {:.2} s of timeline) to {} in {:.1} s ({:.1} frames/s)",
        recorded.frames,
        size.0,
        size.1,
        args.fps,
        recorded.seconds,
        args.output.display(),
        seconds,
        recorded.frames as f64 / seconds.max(1e-9)
    );
    if recorded.errors > 0 {
        // The frames are written; a CI job still learns that the timeline did not hold.
        return Err(Failure(
            format!(
                "record: {} timeline error(s) or failed assert(s), reported above",
                recorded.errors
            ),
            1,
        ));
    }
    Ok(())
}

fn test(
    root: &Path,
    paths: Vec<PathBuf>,
    bless: bool,
    junit: Option<PathBuf>,
) -> Result<(), Failure> {
    use relief::testrun;
    let paths = if paths.is_empty() {
        let default = root.join("tests").join("scenes");
        if !default.is_dir() {
            return Err(usage(format!(
                "test: give test scripts or folders (there is no {})",
                default.display()
            )));
        }
        vec![default]
    } else {
        paths
    };
    let scripts = testrun::collect(&paths).map_err(usage)?;
    let options = testrun::Options {
        bless,
        ..testrun::Options::new(root)
    };
    let report = testrun::run(&scripts, &options, &mut |case| {
        if case.failures.is_empty() {
            let blessed = if case.blessed > 0 {
                format!(", {} blessed", case.blessed)
            } else {
                String::new()
            };
            println!(
                "ok   {} ({} screenshot(s){blessed}, {:.2} s)",
                case.file, case.screenshots, case.seconds
            );
        } else {
            println!("FAIL {}", case.file);
            for f in &case.failures {
                println!("     {f}");
            }
        }
    })
    .map_err(usage)?;
    if let Some(path) = junit {
        std::fs::write(&path, testrun::junit(&report))
            .map_err(|e| usage(format!("--junit {}: {e}", path.display())))?;
    }
    println!("{}", report.summary());
    if report.failed() > 0 {
        return Err(Failure(String::new(), 1));
    }
    Ok(())
}

/// Plays a script's timeline on `scene` up to `t` seconds, as the window and `record` do;
/// its errors are reported on stderr (each event that fails changes nothing). Returns the
/// captions on screen then.
fn play_to(
    renderer: Option<(&Offscreen, &[TextureImage])>,
    scripts: &ScriptSet,
    scene: &mut Scene,
    mut player: relief::script::player::Player,
    t: f64,
) -> Vec<String> {
    use relief::capture::host::RenderHost;
    use relief::script::api::Host;
    use relief::script::player::Cue;
    let mut host =
        renderer.map(|(o, images)| RenderHost::new(o.gpu(), &o.renderer, scripts, images));
    let host = host.as_mut().map(|h| h as &mut dyn Host);
    for cue in player.advance_to(scripts, scene, t, host) {
        if let Cue::Failure(e) | Cue::Error(e) = cue {
            eprintln!("{e}");
        }
    }
    player.captions().into_iter().map(String::from).collect()
}

fn check(root: &Path, paths: &[PathBuf]) -> Result<(), Failure> {
    let targets: Vec<(PathBuf, Option<PathBuf>)> = if paths.is_empty() {
        vec![(root.to_path_buf(), None)]
    } else {
        paths
            .iter()
            .map(|p| relief::check::resolve(p))
            .collect::<Result<_, _>>()
            .map_err(usage)?
    };
    let mut workspaces: Vec<(Workspace, Option<PathBuf>)> = targets
        .into_iter()
        .map(|(r, f)| Workspace::open(&r).map(|w| (w, f)))
        .collect::<Result<_, _>>()
        .map_err(usage)?;
    let headless = relief::gpu::headless::Headless::new().map_err(usage)?;
    let mut report = relief::check::Report::default();
    for (ws, file) in &mut workspaces {
        relief::check::check_workspace(&headless.gpu, ws, file.as_deref(), &mut report);
    }
    for line in &report.lines {
        println!("{line}");
    }
    let summary = format!(
        "relief check: {} program(s), {} error(s)",
        report.programs, report.errors
    );
    if report.errors > 0 {
        return Err(Failure(summary, 1));
    }
    eprintln!("{summary}");
    Ok(())
}

fn run(cli: Cli) -> Result<(), Failure> {
    let root = cli.common.root;
    match cli.verb {
        None => {
            if let Some(s) = &cli.script {
                // `relief shoot`: a mistyped verb, not a script.
                if !s.exists() && s.extension().is_none() && s.components().count() == 1 {
                    return Err(usage(format!(
                        "{}: not a verb (shot, record, test, check, transpile, init) nor a script file",
                        s.display()
                    )));
                }
            }
            let (workspace, surfaces) = open_workspace(&root, cli.script)?;
            let images = textures(&workspace);
            let scene = scene_from(&cli.scene, (900, 600), images.len(), &surfaces)?;
            relief::app::run(workspace, scene, images).map_err(usage)
        }
        Some(Verb::Shot {
            script,
            output,
            size,
            aov,
            print_state,
            scene,
        }) => shot(&root, script, output, size, aov, print_state, &scene),
        Some(Verb::Check { paths }) => check(&root, &paths),
        Some(Verb::Record(args)) => record(&root, args),
        Some(Verb::Test {
            paths,
            bless,
            junit,
        }) => test(&root, paths, bless, junit),
        Some(Verb::Transpile { script }) => {
            let shown = relief::paths::shown(&script);
            let source =
                std::fs::read_to_string(&script).map_err(|e| usage(format!("{shown}: {e}")))?;
            let loaded = relief::script::Script::load(&shown, &source)
                .map_err(|e| Failure(e.to_string(), 1))?;
            for s in &loaded.surfaces {
                println!(
                    "// surface {:?}: {} (from `{}`)",
                    s.name, s.glsl, s.function
                );
            }
            println!("{}", loaded.glsl);
            Ok(())
        }
        Some(Verb::Init { dir }) => {
            let (written, kept) = Workspace::init(&dir).map_err(usage)?;
            println!(
                "relief: wrote {} files into {} ({} existing kept); run `relief --root {}` to edit them live",
                written.len(),
                dir.display(),
                kept.len(),
                dir.display()
            );
            Ok(())
        }
    }
}

/// Mesa's llvmpipe compiles shaders far faster without LLVM's optimisation passes, and
/// relief's frames are bound by rasterisation, not shader code: take that default unless the
/// user chose otherwise. Must run before any thread starts (it edits the environment).
fn software_rendering_defaults() {
    if std::env::var_os("GALLIVM_PERF").is_none() {
        // SAFETY (edition 2021: safe, but documented as unsound with concurrent readers):
        // called first thing in main, while the process has one thread.
        std::env::set_var("GALLIVM_PERF", "no_opt");
    }
}

fn main() -> ExitCode {
    software_rendering_defaults();
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    std::panic::set_hook(Box::new(|info| {
        eprintln!("relief: internal error (please report): {info}");
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            // One clear line: clap's first line, without the usage block.
            let text = e.render().to_string();
            let first = text
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("bad usage");
            eprintln!("relief: {}", first.trim_start_matches("error: "));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message, code)) => {
            for line in message.lines() {
                if line.starts_with("relief") {
                    eprintln!("{line}");
                } else {
                    eprintln!("relief: {line}");
                }
            }
            ExitCode::from(code)
        }
    }
}
