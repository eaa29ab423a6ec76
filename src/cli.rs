//! The command line's definition (README, "Command line"; docs/cli.md): the verbs, their
//! arguments and how each becomes a verb's options. `src/main.rs` runs them.

use clap::{Args, Parser, Subcommand, ValueEnum};
use relief::verbs::{self, Failure, Output, SceneOptions};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "relief",
    // `relief 0.1.0 (1a2b3c4d5e6f)`.
    version = relief::verbs::VERSION,
    about = "A live playground for tessellated, displaced surfaces"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) verb: Option<Verb>,
    /// A Rhai script whose surfaces join the f cycle (after scripts/*.rhai).
    pub(crate) script: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) common: Common,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
}

#[derive(Args, Clone)]
pub(crate) struct Common {
    /// The workspace folder (shaders/, scripts/, textures/); default: the current directory.
    /// `relief test` takes several, to run the same tests against each (grading).
    #[arg(long, global = true, value_name = "DIR", action = clap::ArgAction::Append)]
    pub(crate) root: Vec<PathBuf>,
}

#[derive(Args)]
pub(crate) struct SceneArgs {
    /// Key presses applied in order, e.g. "f f g PAGEUP" (the window's key names).
    #[arg(long, value_name = "KEYS", default_value = "")]
    pub(crate) keys: String,
    /// Set a scene property, e.g. --set z_scale=2 (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub(crate) sets: Vec<String>,
    /// Scene time in seconds (runs the animation when it is unpaused).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub(crate) time: Option<f64>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub(crate) enum Aov {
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
pub(crate) enum ViewArg {
    /// The workspace's shaders.
    Yours,
    /// The built-in reference solution, on the same scene.
    Reference,
    /// Yours against the reference: a heat image with its legend.
    Difference,
}

#[derive(Subcommand)]
pub(crate) enum Verb {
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
        /// `// END E3`. A built-in lab (tp6, tess) or a lab folder.
        #[arg(long, value_name = "LAB|DIR")]
        lab: Option<String>,
    },
    /// Labs as data: write a lab out as a folder, or prove a lab folder's checks.
    Lab {
        #[command(subcommand)]
        verb: LabVerb,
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
    pub(crate) fn options(self) -> SceneOptions {
        SceneOptions {
            keys: self.keys,
            sets: self.sets,
            time: self.time,
        }
    }
}

/// `--view VIEW` is `--set compare=VIEW`, after the other sets; the numeric outputs are your
/// shaders' only.
pub(crate) fn view_options(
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

#[derive(Subcommand)]
pub(crate) enum LabVerb {
    /// Write a lab (a built-in one's name, or a folder) as a lab folder: lab.toml,
    /// reference/, checks/; mark your own reference in it.
    Export {
        lab: String,
        /// The folder to create or fill (existing files are kept).
        dir: PathBuf,
    },
    /// Prove a lab: its marks and checks agree, the reference earns full marks, the starter
    /// loses exactly the parts it cuts, and each part's mutants are killed by its own checks.
    Check {
        /// A lab folder, or a built-in lab's name.
        lab: String,
        /// Print the result as JSON (for CI) instead of the table.
        #[arg(long)]
        json: bool,
        /// At most N mutants of each marked part, spread over the kinds of mutation.
        #[arg(long, value_name = "N", default_value = "12")]
        max_mutants: usize,
        /// Mutants graded N side by side, each in a child process (default 2, or 1 on a
        /// one-core machine).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=64))]
        jobs: Option<u64>,
    },
}

#[derive(Args)]
pub(crate) struct ShotArgs {
    /// A Rhai script whose surfaces join the f cycle (after scripts/*.rhai).
    pub(crate) script: Option<PathBuf>,
    /// Where to write the image.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub(crate) output: Option<PathBuf>,
    /// Image size in pixels.
    #[arg(long, value_name = "WxH", default_value = "900x600", value_parser = parse_size)]
    pub(crate) size: (u32, u32),
    /// What to write: the lit colour image, or world position/normal per pixel.
    #[arg(long, value_enum, default_value = "color")]
    pub(crate) aov: Aov,
    /// Which of key r's views to draw (the same as --set compare=VIEW).
    #[arg(long, value_enum, value_name = "VIEW")]
    pub(crate) view: Option<ViewArg>,
    /// Print the scene state (name=value lines) after the keys and sets.
    #[arg(long)]
    pub(crate) print_state: bool,
    /// Print the frame's GPU counters: primitives=, gpu_surface_ms=, gpu_deco_ms=,
    /// gpu_frame_ms= (renders even without -o).
    #[arg(long)]
    pub(crate) stats: bool,
    /// The frame where the timeline's step N (from 1) or TITLE begins, instead of --time.
    #[arg(long, value_name = "N|TITLE", conflicts_with = "time")]
    pub(crate) step: Option<String>,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
}

#[derive(Args)]
pub(crate) struct TestArgs {
    /// Test scripts, or folders of them (default: tests/scenes).
    pub(crate) paths: Vec<PathBuf>,
    /// Write the goldens (new or differing) instead of failing.
    #[arg(long)]
    pub(crate) bless: bool,
    /// Also write the results as JUnit XML to FILE.
    #[arg(long, value_name = "FILE")]
    pub(crate) junit: Option<PathBuf>,
    /// Run the K-th of N disjoint slices of the scripts, ordered by path (a CI matrix).
    #[arg(long, value_name = "K/N")]
    pub(crate) shard: Option<verbs::Shard>,
    /// Also write a self-contained HTML report (index.html and its images) into DIR.
    #[arg(long, value_name = "DIR")]
    pub(crate) report: Option<PathBuf>,
    /// Also write the points per workspace and requirement: FILE.csv (a gradebook's
    /// import) or FILE.json (Gradescope's results.json, one per workspace); repeatable.
    #[arg(long, value_name = "FILE")]
    pub(crate) grades: Vec<PathBuf>,
    /// Fail a script still running after S seconds (default 120). Given, or with several
    /// --root, each workspace runs in child processes.
    #[arg(long, value_name = "S", value_parser = parse_seconds)]
    pub(crate) timeout: Option<f64>,
    /// Kill a workspace's child over MB megabytes resident (default 2048; Linux, macOS).
    #[arg(long, value_name = "MB", value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) memory: Option<u64>,
    /// Isolated workspaces run N side by side (default 2, or 1 on a one-core machine).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=64))]
    pub(crate) jobs: Option<u64>,
    /// A grading run's child: steps as JSON lines on stdout.
    #[arg(long, hide = true)]
    pub(crate) child: bool,
    /// Where failure images go (a grading run's child).
    #[arg(long, hide = true, value_name = "DIR")]
    pub(crate) out_dir: Option<PathBuf>,
    /// Grade with this lab's reference (a built-in lab's name or a lab folder), each
    /// requirement on its own code; default: the lab each workspace's lab.toml names.
    #[arg(long, value_name = "LAB|DIR")]
    pub(crate) lab: Option<String>,
}

#[derive(Args)]
pub(crate) struct RecordArgs {
    /// The Rhai script whose timeline plays.
    pub(crate) script: PathBuf,
    /// A folder for frame_00000.png, ... or a video file (.mp4, .webm, .mkv, .mov, .gif).
    #[arg(short = 'o', long = "output", value_name = "DIR|OUT.mp4")]
    pub(crate) output: PathBuf,
    /// Frames per second.
    #[arg(long, default_value = "30", value_parser = parse_fps)]
    pub(crate) fps: f64,
    /// Seconds to record (default: until the timeline ends).
    #[arg(long, value_name = "SECONDS", value_parser = parse_duration, allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
    /// Frame size in pixels (default: the script's size(), else 900x600).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub(crate) size: Option<(u32, u32)>,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
}

impl ShotArgs {
    pub(crate) fn options(self, root: PathBuf) -> Result<verbs::ShotOptions, Failure> {
        Ok(verbs::ShotOptions {
            root,
            script: self.script,
            output: self.output,
            size: self.size,
            aov: self.aov.into(),
            print_state: self.print_state,
            stats: self.stats,
            step: self.step,
            scene: view_options(self.scene.options(), self.view, self.aov)?,
        })
    }
}

impl RecordArgs {
    pub(crate) fn options(self, root: PathBuf) -> verbs::RecordOptions {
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
    pub(crate) fn options(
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
            lab: match self.lab {
                Some(spec) => Some(verbs::lab::resolve(&spec)?),
                None => None,
            },
            ..verbs::TestOptions::default()
        }
        .limited(limits, err)
    }
}
