//! The command line (README, "Command line"): parses the arguments into a verb's options,
//! runs it from [`relief::verbs`], and turns its failure into lines on stderr and the exit
//! code. Everything a verb does is in the library.

#![deny(unsafe_code)]

#[allow(unsafe_code)]
mod process;

use clap::{Args, CommandFactory, Parser, Subcommand, ValueEnum};
use relief::verbs::{self, Failure, Output, SceneOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "relief",
    // `relief 0.1.0 (1a2b3c4d5e6f)`.
    version = relief::verbs::VERSION,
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
    /// `relief test` takes several, to run the same tests against each (grading).
    #[arg(long, global = true, value_name = "DIR", action = clap::ArgAction::Append)]
    root: Vec<PathBuf>,
}

#[derive(Args)]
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
    /// The texture coordinates at the drawn point (red u, green v).
    Texcoord,
}

/// `relief shot --view`: key r's three views, named as `scene::Compare::NAMES` names them.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum ViewArg {
    /// The workspace's shaders.
    Yours,
    /// The built-in reference solution, on the same scene.
    Reference,
    /// Yours against the reference: a heat image with its legend.
    Difference,
}

#[derive(Subcommand)]
enum Verb {
    /// Render one frame headless to a PNG (or, with --aov position|normal, a float32 EXR).
    Shot(ShotArgs),
    /// Render a script's timeline headless, with a fixed timestep, to numbered PNGs in DIR or
    /// to a video (OUT.mp4, OUT.webm: needs ffmpeg).
    Record(RecordArgs),
    /// Run test scripts headless: compare each screenshot(name) with
    /// golden/<script>/<name>.png beside the script and check every assert (exit 1 on failure).
    Test(TestArgs),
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
        /// A student's starter instead of the finished lab: the parts the lab asks for are
        /// cut out, each left as a stub that compiles between `// TODO E3: …` and
        /// `// END E3` (labs: tp6).
        #[arg(long, value_name = "LAB")]
        lab: Option<String>,
    },
    /// Print the completions of relief's verbs and options for a shell, e.g.
    /// `relief completions bash > ~/.local/share/bash-completion/completions/relief`.
    Completions {
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print relief's man page (roff), e.g. `relief man > relief.1`.
    Man,
}

fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 && s <= 86_400.0 => Ok(s),
        _ => Err(format!(
            "expected seconds, above 0 and at most 86400, got {text:?}"
        )),
    }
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

/// `--duration`: within the timeline's one-hour limit (docs/scripting.md, Timelines).
fn parse_duration(text: &str) -> Result<f64, String> {
    let max = verbs::MAX_SECONDS;
    match text.trim().parse::<f64>() {
        Ok(d) if (0.0..=max).contains(&d) => Ok(d),
        _ => Err(format!(
            "expected seconds in [0, {max}] (a timeline lasts at most an hour), got {text:?}"
        )),
    }
}

impl SceneArgs {
    fn options(self) -> SceneOptions {
        SceneOptions {
            keys: self.keys,
            sets: self.sets,
            time: self.time,
        }
    }
}

/// `--view VIEW` is `--set compare=VIEW`, after the other sets; the numeric outputs are your
/// shaders' only.
fn view_options(
    mut scene: SceneOptions,
    view: Option<ViewArg>,
    aov: Aov,
) -> Result<SceneOptions, Failure> {
    let Some(view) = view else {
        return Ok(scene);
    };
    // clap's own name of the value: the scene's names of key r's views.
    let name = view.to_possible_value().map(|v| v.get_name().to_string());
    let name = name.unwrap_or_default();
    if aov != Aov::Color && view != ViewArg::Yours {
        return Err(verbs::usage(format!(
            "--view {name}: the views draw the colour image; --aov writes your shaders' numbers only"
        )));
    }
    scene.sets.push(format!("compare={name}"));
    Ok(scene)
}

impl From<Aov> for Output {
    fn from(aov: Aov) -> Output {
        match aov {
            Aov::Color => Output::Color,
            Aov::Position => Output::Position,
            Aov::Normal => Output::Normal,
            Aov::SurfacePosition => Output::SurfacePosition,
            Aov::SurfaceNormal => Output::SurfaceNormal,
            Aov::Texcoord => Output::TexCoord,
        }
    }
}

#[derive(Args)]
struct ShotArgs {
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
    /// Which of key r's views to draw (the same as --set compare=VIEW).
    #[arg(long, value_enum, value_name = "VIEW")]
    view: Option<ViewArg>,
    /// Print the scene state (name=value lines) after the keys and sets.
    #[arg(long)]
    print_state: bool,
    /// Print the frame's GPU counters: primitives=, gpu_surface_ms=, gpu_deco_ms=,
    /// gpu_frame_ms= (renders even without -o).
    #[arg(long)]
    stats: bool,
    #[command(flatten)]
    scene: SceneArgs,
}

#[derive(Args)]
struct TestArgs {
    /// Test scripts, or folders of them (default: tests/scenes).
    paths: Vec<PathBuf>,
    /// Write the goldens (new or differing) instead of failing.
    #[arg(long)]
    bless: bool,
    /// Also write the results as JUnit XML to FILE.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Run the K-th of N disjoint slices of the scripts, ordered by path (a CI matrix).
    #[arg(long, value_name = "K/N")]
    shard: Option<verbs::Shard>,
    /// Also write a self-contained HTML report (index.html and its images) into DIR.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
    /// Also write the points per workspace and requirement: FILE.csv (a gradebook's
    /// import) or FILE.json (Gradescope's results.json, one per workspace); repeatable.
    #[arg(long, value_name = "FILE")]
    grades: Vec<PathBuf>,
    /// Fail a script still running after S seconds (default 120). Given, or with several
    /// --root, each workspace runs in child processes.
    #[arg(long, value_name = "S", value_parser = parse_seconds)]
    timeout: Option<f64>,
    /// Kill a workspace's child over MB megabytes resident (default 2048; Linux, macOS).
    #[arg(long, value_name = "MB", value_parser = clap::value_parser!(u64).range(1..))]
    memory: Option<u64>,
    /// Isolated workspaces run N side by side (default 2, or 1 on a one-core machine).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=64))]
    jobs: Option<u64>,
    /// A grading run's child: steps as JSON lines on stdout.
    #[arg(long, hide = true)]
    child: bool,
    /// Where failure images go (a grading run's child).
    #[arg(long, hide = true, value_name = "DIR")]
    out_dir: Option<PathBuf>,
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

fn run(cli: Cli) -> Result<(), Failure> {
    let roots = cli.common.root;
    let testing = matches!(cli.verb, Some(Verb::Test(_)));
    if roots.len() > 1 && !testing {
        return Err(verbs::usage(
            "--root given more than once: only relief test takes several workspaces",
        ));
    }
    let root = roots.first().cloned().unwrap_or_else(|| PathBuf::from("."));
    let out = &mut std::io::stdout();
    let err = &mut std::io::stderr();
    match cli.verb {
        None => verbs::window(
            &root,
            cli.script,
            &cli.scene.options(),
            Box::new(std::io::stderr()),
        ),
        // The process ends right after (exit_now in main), context and all.
        Some(Verb::Shot(args)) => verbs::shot(&args.options(root)?, out, err).map(std::mem::forget),
        Some(Verb::Check { paths }) => verbs::check(&root, &paths, out, err),
        Some(Verb::Record(args)) => verbs::record(&args.options(root), err),
        Some(Verb::Test(args)) => {
            let roots = if roots.is_empty() { vec![root] } else { roots };
            let options = args.options(roots, err)?;
            verbs::test(&options, out, err)
        }
        Some(Verb::Transpile { script }) => verbs::transpile(&script, out),
        Some(Verb::Init { dir, lab }) => verbs::init(&dir, lab.as_deref(), out),
        Some(Verb::Completions { shell }) => {
            let mut text = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "relief", &mut text);
            write_out(out, &text)
        }
        Some(Verb::Man) => {
            let mut text = Vec::new();
            // The release alone, not the commit: the page the archives ship (share/man/) is
            // the same at every commit of a release.
            let command = Cli::command().version(env!("CARGO_PKG_VERSION"));
            clap_mangen::Man::new(command)
                .render(&mut text)
                .map_err(|e| verbs::io("man", e))?;
            write_out(out, &text)
        }
    }
}

impl ShotArgs {
    fn options(self, root: PathBuf) -> Result<verbs::ShotOptions, Failure> {
        Ok(verbs::ShotOptions {
            root,
            script: self.script,
            output: self.output,
            size: self.size,
            aov: self.aov.into(),
            print_state: self.print_state,
            stats: self.stats,
            scene: view_options(self.scene.options(), self.view, self.aov)?,
        })
    }
}

impl RecordArgs {
    fn options(self, root: PathBuf) -> verbs::RecordOptions {
        verbs::RecordOptions {
            root,
            script: self.script,
            output: self.output,
            fps: self.fps,
            duration: self.duration,
            size: self.size,
            scene: self.scene.options(),
        }
    }
}

impl TestArgs {
    fn options(
        self,
        roots: Vec<PathBuf>,
        err: &mut dyn std::io::Write,
    ) -> Result<verbs::TestOptions, Failure> {
        let limits = verbs::Limits {
            timeout_s: self.timeout,
            memory_mb: self.memory,
            jobs: self.jobs,
        };
        verbs::TestOptions {
            roots,
            paths: self.paths,
            bless: self.bless,
            junit: self.junit,
            shard: self.shard,
            report: self.report,
            grades: self.grades,
            child: self.child,
            out_dir: self.out_dir,
            ..verbs::TestOptions::default()
        }
        .limited(limits, err)
    }
}

/// `text` on standard output; a closed or full output is one line, not a panic.
fn write_out(out: &mut dyn std::io::Write, text: &[u8]) -> Result<(), Failure> {
    out.write_all(text)
        .and_then(|()| out.flush())
        .map_err(|e| verbs::io("cannot write to standard output", e))
}

fn main() -> ExitCode {
    process::keep_driver_heap();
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
    let code = match run(cli) {
        Ok(()) => 0,
        Err(failure) => {
            for line in failure.to_string().lines() {
                if line.starts_with("relief") {
                    eprintln!("{line}");
                } else {
                    eprintln!("relief: {line}");
                }
            }
            failure.code()
        }
    };
    // Every verb has closed its files; the driver's exit handlers would only cost time.
    process::exit_now(code)
}
