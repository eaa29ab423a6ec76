//! The command line (SPEC §4): parses arguments, picks a mode, nothing else.

use clap::{Args, Parser, Subcommand, ValueEnum};
use relief::capture::Offscreen;
use relief::render::Output;
use relief::scene::{Command, Scene};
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
#[command(args_conflicts_with_subcommands = true)]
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
    Position,
    Normal,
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
    let mut scene = Scene::default();
    scene.apply(Command::Surfaces(scripts.names.clone()));
    scene.apply(Command::Params(scripts.param_values()));
    scene.apply(Command::Bindings(scripts.bound_keys()));
    scene.apply(Command::Resize {
        width: size.0,
        height: size.1,
    });
    scene.apply(Command::TextureCount(texture_count));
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
        Aov::Position | Aov::Normal => ext == "exr",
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
    let mut scene = scene_from(args, size, images.len(), &surfaces)?;
    let print = |scene: &Scene| {
        for line in scene.state_lines() {
            println!("{line}");
        }
    };
    let Some(output) = output else {
        if print_state {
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
    };
    let frame = offscreen.render(&scene, mode).map_err(usage)?;
    since("frame read back");
    frame.save(&output).map_err(usage)?;
    since("image written");
    if print_state {
        print(&scene);
    }
    Ok(())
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
        Some(Verb::Transpile { script }) => {
            let shown = script.display().to_string();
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
