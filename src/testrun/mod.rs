//! `relief test [PATH...]`: runs test scripts headless on one off-screen context. Each
//! script plays its timeline; every `screenshot(name)` is compared with
//! `golden/<script-stem>/<name>.png` beside the script, and every `assert` that fails, every
//! event that cannot run and every script that does not load is a failure with its line. A
//! script checks something only if a screenshot was compared or an assert ran. The keys
//! that ask the program act as in the window: `v` re-reads the workspace, F12 saves the frame.
//! Each script plays on a [`Session`] of its own, drawn by the one [`Canvas`] of the run.

mod files;
pub mod grades;
pub mod isolate;
mod junit;
mod play;
mod report;
mod shard;
pub use files::{collect, golden_dir, suffixed, CollectError};
pub use junit::junit;
pub use report::{write_grades, write_report, ReportError};
pub use shard::{Shard, ShardError};

use crate::capture::golden;
use crate::capture::host::mixed;
use crate::live::Live;
use crate::render::programs::Kind;
use crate::scene::Effect;
use crate::session::{Canvas, Session};
use crate::textures::TextureImage;
use crate::workspace::{Workspace, WorkspaceError};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// The frame size when a test script does not call `size(w, h)`.
pub const DEFAULT_SIZE: (u32, u32) = (900, 600);

#[derive(Clone, Debug)]
pub struct Options {
    /// The workspace whose shaders/, scripts/ and textures/ the tests use.
    pub root: PathBuf,
    /// Write missing or differing goldens instead of failing.
    pub bless: bool,
    /// Where the runner writes, under `<script-stem>/`: a failing comparison's
    /// `<name>.actual.png` and `<name>.diff.png`, and the frames F12 saves (`relief-NNN.png`).
    pub out_dir: PathBuf,
    /// The lab whose reference grades the workspace's requirements, each on its own code
    /// (`lab::graded`). None: every script runs on the workspace's files as they are.
    pub lab: Option<Arc<crate::lab::Lab>>,
}

impl Options {
    /// The workspace `root`, no blessing, writing into `target/relief-test/`, graded by the
    /// lab it is (`lab::folder::of_workspace`).
    pub fn new(root: impl Into<PathBuf>) -> Options {
        let root = root.into();
        Options {
            lab: crate::lab::folder::of_workspace(&root).map(Arc::new),
            root,
            bless: false,
            out_dir: golden::failure_dir(),
        }
    }
}

/// One test script's outcome.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Case {
    pub file: String,
    pub screenshots: usize,
    pub blessed: usize,
    pub failures: Vec<String>,
    pub seconds: f64,
    /// The frames F12 saved.
    pub saved: Vec<PathBuf>,
    /// Every screenshot compared, passed or not (for `--report`).
    pub shots: Vec<Shot>,
    /// What the script declared it checks (`requirement()`), for grading.
    pub requirements: Vec<crate::script::requirement::Requirement>,
    /// What the script read from what was drawn (its probes, counts and screenshots),
    /// folded: two runs that drew the same for it read the same.
    #[serde(default)]
    pub observed: u64,
    /// The workspace's shaders did not compile for it.
    #[serde(default)]
    pub uncompiled: bool,
}

/// One screenshot's comparison with its golden.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Shot {
    pub name: String,
    pub golden: PathBuf,
    /// Written on a failure: the frame and the difference image.
    pub actual: Option<PathBuf>,
    pub diff: Option<PathBuf>,
    /// None when there was nothing to compare with (no golden, or another size).
    pub comparison: Option<golden::Comparison>,
    pub tolerance: crate::tolerance::Tolerance,
    pub passed: bool,
}

#[derive(Clone, Debug, Default)]
pub struct Report {
    pub cases: Vec<Case>,
    /// The GL version and renderer the run drew with (empty when nothing was drawn).
    pub renderer: String,
    /// `--shard K/N`, when the run was one slice of the scripts.
    pub shard: Option<Shard>,
}

impl Report {
    pub fn passed(&self) -> usize {
        self.cases.iter().filter(|c| c.failures.is_empty()).count()
    }

    pub fn failed(&self) -> usize {
        self.cases.len() - self.passed()
    }

    /// The closing line.
    pub fn summary(&self) -> String {
        format!("{} passed, {} failed", self.passed(), self.failed())
    }
}

/// What a run is doing, as it does it: enough for a supervisor to say where a script that
/// never finished was (isolate).
pub enum Step<'a> {
    /// A script begins.
    Start(&'a Path),
    /// The workspace's shaders are being compiled (for a script, or after `v`).
    Compiling,
    /// The timeline plays.
    Playing,
    /// A screenshot is drawn and compared.
    Screenshot(&'a str),
    /// A key asks for this effect; the runner acts on it next.
    Effect(Effect),
    /// A script ended.
    Done(&'a Case),
    /// A line for the person running the tests, not a failure: a texture that is skipped.
    Warning(&'a str),
}

/// Runs every script on one [`Runner`]; `progress` gets each case as it finishes (the
/// warnings are [`run_traced`]'s).
pub fn run(
    scripts: &[PathBuf],
    opts: &Options,
    progress: &mut dyn FnMut(&Case),
) -> Result<Report, WorkspaceError> {
    run_traced(scripts, opts, &mut |step| {
        if let Step::Done(case) = step {
            progress(case)
        }
    })
}

/// [`run`], telling `trace` every [`Step`].
pub fn run_traced(
    scripts: &[PathBuf],
    opts: &Options,
    trace: &mut dyn FnMut(Step),
) -> Result<Report, WorkspaceError> {
    let mut runner = Runner::new(opts.clone())?;
    let mut report = Report::default();
    for script in scripts {
        trace(Step::Start(script));
        let case = runner.run_traced(script, trace);
        trace(Step::Done(&case));
        report.cases.push(case);
    }
    if let Some(canvas) = &runner.canvas {
        report.renderer = canvas.gpu.info().to_string();
    }
    Ok(report)
}

/// Runs test scripts one at a time on one off-screen context, made for the first script.
/// Before each script the workspace's shaders are read again and what changed is rebuilt, so
/// a caller may edit the workspace between scripts (the mutation tests do).
pub struct Runner {
    opts: Options,
    workspace: Workspace,
    /// The decoded textures, until the canvas is made with them.
    images: Vec<TextureImage>,
    /// The context, renderer and caption painter every script's session draws with.
    canvas: Option<Canvas>,
    /// Warnings not yet handed to a trace ([`Step::Warning`]).
    pending: Vec<String>,
}

impl Runner {
    pub fn new(opts: Options) -> Result<Runner, WorkspaceError> {
        let workspace = Workspace::open(&opts.root)?;
        let (images, bad) = workspace.load_textures();
        let pending = bad
            .iter()
            .map(|e| format!("relief: {e} (skipped; the other textures stay)"))
            .collect();
        Ok(Runner {
            opts,
            workspace,
            images,
            canvas: None,
            pending,
        })
    }

    /// Plays one script and says how it went.
    pub fn run_one(&mut self, script: &Path) -> Case {
        self.run_observed(script, &mut |_| {})
    }

    /// [`Runner::run_one`], handing `observe` each effect a key asks for (v, F1, F9, F12, q)
    /// just before the runner acts on it: a test can change the workspace on disk there.
    pub fn run_observed(&mut self, script: &Path, observe: &mut dyn FnMut(Effect)) -> Case {
        self.run_traced(script, &mut |step| {
            if let Step::Effect(effect) = step {
                observe(effect)
            }
        })
    }

    /// [`Runner::run_one`], telling `trace` the steps within the script.
    pub fn run_traced(&mut self, script: &Path, trace: &mut dyn FnMut(Step)) -> Case {
        let started = Instant::now();
        let mut case = Case {
            file: crate::paths::shown(script),
            ..Case::default()
        };
        let mut lab = LabLines::default();
        self.warn(trace);
        let played = self.play(script, &mut case, &mut lab, trace);
        self.warn(trace);
        if let Err(e) = played {
            case.failures.push(e);
        }
        if !case.failures.is_empty() {
            // The given code first: a changed given line is what a student looks at first.
            case.failures.splice(0..0, lab.given);
            case.failures.extend(lab.notes);
        }
        case.seconds = started.elapsed().as_secs_f64();
        case
    }

    fn play(
        &mut self,
        script: &Path,
        case: &mut Case,
        lab: &mut LabLines,
        trace: &mut dyn FnMut(Step),
    ) -> Result<(), String> {
        let mut workspace = self
            .workspace
            .clone()
            .with_script(Some(script.to_path_buf()));
        let set = workspace.load_scripts_all().map_err(|errors| {
            let lines: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
            lines.join("\n")
        })?;
        // The test script loads last, after the workspace's scripts/.
        if let Some(own) = set.scripts.last() {
            case.requirements = own.timeline.requirements.clone();
        }
        // A lab's requirement is graded with the reference's code in the other parts.
        let ids: Vec<String> = case.requirements.iter().map(|r| r.id.clone()).collect();
        let reference = self.opts.lab.as_deref().filter(|_| !ids.is_empty());
        let graded = reference
            .and_then(|reference| crate::lab::graded(&self.opts.root, &ids, reference))
            .unwrap_or_default();
        lab.given = graded.given;
        lab.notes = graded.marks;
        let spliced = (!graded.overrides.is_empty()).then(|| Arc::new(graded.overrides));
        // One context for the whole run: each script only rebuilds what its surfaces change.
        trace(Step::Compiling);
        let workspace = match spliced {
            Some(overrides) => {
                let with = workspace.clone().with_overrides(Some(overrides));
                match self.compile(&with) {
                    Ok(()) => with,
                    Err(e) => {
                        // Your own files' error, when they have one, is the failure.
                        self.compile(&workspace)
                            .inspect_err(|_| case.uncompiled = true)?;
                        lab.notes.push(format!(
                            "{}: graded on your files as they are: with the reference's code in the other parts they do not compile ({})",
                            ids.join(", "),
                            e.lines().next().unwrap_or_default()
                        ));
                        workspace
                    }
                }
            }
            None => {
                self.compile(&workspace)
                    .inspect_err(|_| case.uncompiled = true)?;
                workspace
            }
        };
        trace(Step::Playing);
        let mut canvas = self.canvas.take().ok_or("no off-screen context")?;
        canvas.observed = 0;
        let live = Live::new(&workspace, &canvas.renderer);
        let (w, h) = set.size().unwrap_or(DEFAULT_SIZE);
        let scene = set.scene(w, h, canvas.textures.len());
        let mut session = Session::new(set, scene).with_canvas(canvas);
        let play = play::Play {
            script,
            case,
            opts: &self.opts,
            workspace,
            live,
            trace,
        };
        // The case's failure line.
        let result = play.run(&mut session).map_err(|e| e.to_string());
        self.canvas = session.into_canvas();
        if let Some(canvas) = &self.canvas {
            case.observed = mixed(case.observed, &canvas.observed.to_le_bytes());
        }
        result
    }
}

/// How many of a failure's lines a person is shown (the command line, F2, the report and
/// the gradebooks): the first ones, then how many more there are.
pub const SHOWN_LINES: usize = 3;

/// `failures` as a person is shown them: each line once, at most [`SHOWN_LINES`], then
/// `and N more`.
pub fn shown(failures: &[String]) -> Vec<String> {
    let mut lines: Vec<&str> = Vec::new();
    for line in failures.iter().flat_map(|f| f.lines()) {
        if !line.is_empty() && !lines.contains(&line) {
            lines.push(line);
        }
    }
    let more = lines.len().saturating_sub(SHOWN_LINES);
    let mut out: Vec<String> = lines
        .iter()
        .take(SHOWN_LINES)
        .map(|l| l.to_string())
        .collect();
    if more > 0 {
        out.push(format!("and {more} more"));
    }
    out
}

/// The programs a script's frames and probes draw with, linked (and their errors reported)
/// before it plays. The heat view's links when a script first draws it: a lab graded on its
/// own code compiles a text per requirement, and no check looks at the heat view.
const LINKED_NOW: [Kind; 4] = [Kind::Surface, Kind::SurfaceAov, Kind::Deco, Kind::DecoWide];

/// How many swapped-out programs a run keeps for their text's return: the two programs a
/// requirement's text changes (colour and numeric surface) for each of a lab's requirements
/// graded on its own code (twelve in tp6), with room to spare. After a save, the checklist's
/// next run compiles only the texts the save changed.
const KEPT: usize = 48;

/// A lab workspace's lines for a failing requirement: its given code that differs from the
/// starter's (shown first), then its marks' problems and how it was graded.
#[derive(Default)]
struct LabLines {
    given: Vec<String>,
    notes: Vec<String>,
}

impl Runner {
    /// Hands the warnings gathered so far to `trace`.
    fn warn(&mut self, trace: &mut dyn FnMut(Step)) {
        for line in std::mem::take(&mut self.pending) {
            trace(Step::Warning(&line));
        }
    }

    /// Brings the run's context to `workspace`'s shaders: made on the first script, then
    /// rebuilt where the assembled text changed.
    fn compile(&mut self, workspace: &Workspace) -> Result<(), String> {
        match &mut self.canvas {
            Some(c) => {
                c.builder
                    .refresh_for(&c.gpu, &mut c.renderer, workspace, false, &LINKED_NOW)
                    .map_err(|e| e.to_string())?;
            }
            None => {
                let images = std::mem::take(&mut self.images);
                let (mut c, refused) = match Canvas::headless(workspace, images.clone()) {
                    Ok(made) => made,
                    Err(e) => {
                        // The images wait for the next attempt (another script's shaders).
                        self.images = images;
                        return Err(e.to_string());
                    }
                };
                let refused = refused.iter().map(|e| format!("relief: {e} (skipped)"));
                self.pending.extend(refused);
                c.builder.keep_programs(KEPT);
                self.canvas = Some(c);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_person_is_shown_three_lines_then_how_many_more() {
        let failures: Vec<String> = ["a", "b\nc", "a", "d", "e"].map(String::from).to_vec();
        assert_eq!(shown(&failures), ["a", "b", "c", "and 2 more"]);
        assert_eq!(shown(&failures[..2]), ["a", "b", "c"]);
        assert!(shown(&[]).is_empty());
    }

    #[test]
    fn goldens_live_beside_the_script() {
        assert_eq!(
            golden_dir(Path::new("tests/scenes/e1_tess.rhai")),
            PathBuf::from("tests/scenes/golden/e1_tess")
        );
        assert!(collect(&[PathBuf::from("/nonexistent/x.rhai")])
            .unwrap_err()
            .to_string()
            .contains("no such test script"));
    }
}
