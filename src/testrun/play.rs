//! One script's session as the runner plays it: the timeline to its end, each
//! `screenshot(name)` compared with its golden, F12's frames saved into the output folder,
//! the failures and errors kept with their lines, and `v` re-reading the workspace before
//! what follows (the session says what each cue means: `session::cues`).

use super::{golden_dir, Case, Options, Shot, Step};
use crate::capture::golden;
use crate::capture::record::{RecordError, MAX_UNTIL_END};
use crate::capture::Frame;
use crate::live::Live;
use crate::scene::Effect;
use crate::script::ScriptError;
use crate::session::{FrameError, Frames, Moment, Played, Session, StepBegun};
use crate::tolerance::Tolerance;
use crate::workspace::Workspace;
use std::path::{Path, PathBuf};

pub(super) struct Play<'a> {
    pub script: &'a Path,
    pub case: &'a mut Case,
    pub opts: &'a Options,
    pub workspace: Workspace,
    pub live: Live,
    pub trace: &'a mut dyn FnMut(Step),
}

/// Why a test script's play failed as a whole (its case's failure line is made from it).
#[derive(Debug, thiserror::Error)]
pub enum PlayError {
    #[error("{}: the timeline is still going after {MAX_UNTIL_END} s (does a closure keep scheduling itself?)", .0.display())]
    Endless(PathBuf),
    /// A still that could not be taken or compared.
    #[error(transparent)]
    Stopped(FrameError),
    #[error("{}: nothing to check: a test script calls screenshot(name) or assert(cond, message)", .0.display())]
    NothingToCheck(PathBuf),
}

impl Play<'_> {
    pub fn run(self, session: &mut Session) -> Result<(), PlayError> {
        let Play {
            script,
            case,
            opts,
            mut workspace,
            mut live,
            trace,
        } = self;
        let stem = script
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let mut goldens = Goldens {
            script,
            golden_dir: golden_dir(script),
            out: opts.out_dir.join(&stem),
            stem,
            opts,
            case,
            trace,
            taken: Vec::new(),
            step: None,
        };
        // Until the timeline ends, as it plays: closures may schedule past the first end.
        while !session.player().finished() {
            if session.player().now() > MAX_UNTIL_END {
                return Err(PlayError::Endless(script.to_path_buf()));
            }
            match session.play(session.player().end(), &mut goldens) {
                Played::Reached | Played::Held => {}
                Played::Quit => break,
                Played::Reload => goldens.reload(session, &mut live, &mut workspace),
                Played::Stopped(e) => return Err(PlayError::Stopped(e)),
            }
        }
        if goldens.case.screenshots == 0 && session.player().asserts_run() == 0 {
            return Err(PlayError::NothingToCheck(script.to_path_buf()));
        }
        Ok(())
    }
}

/// Where a test script's frames and lines go.
struct Goldens<'a> {
    script: &'a Path,
    golden_dir: PathBuf,
    stem: String,
    /// The script's output folder: failure images and F12's frames.
    out: PathBuf,
    opts: &'a Options,
    case: &'a mut Case,
    trace: &'a mut dyn FnMut(Step),
    /// The screenshot names taken so far (each name once per run).
    taken: Vec<String>,
    /// The presenter's step the play is in (`step 2 "Lighting"`), for the failure lines.
    step: Option<String>,
}

impl Goldens<'_> {
    /// A failure line, with the step it happened in when the timeline has steps.
    fn in_step(&self, line: String) -> String {
        match &self.step {
            Some(step) => format!("{line} (in {step})"),
            None => line,
        }
    }

    /// `v`: the workspace re-read, its errors failures of the script.
    fn reload(&mut self, session: &mut Session, live: &mut Live, workspace: &mut Workspace) {
        (self.trace)(Step::Compiling);
        session.reload(live, workspace, None);
        (self.trace)(Step::Playing);
        let status = &live.status;
        let errors = status.script_errors.iter();
        let errors = errors.chain(&status.shader_errors);
        let errors = errors.chain(&status.texture_errors);
        self.case.failures.extend(errors.map(|e| format!("v: {e}")));
    }
}

impl Frames for Goldens<'_> {
    fn still(
        &mut self,
        moment: &mut Moment,
        name: &str,
        tolerance: &Tolerance,
    ) -> Result<(), FrameError> {
        if self.taken.iter().any(|n| n == name) {
            self.case.failures.push(format!(
                "{}: screenshot({name:?}) is taken twice in one run; give each a name of its own",
                self.script.display()
            ));
            return Ok(());
        }
        self.taken.push(name.to_string());
        (self.trace)(Step::Screenshot(name));
        self.case.screenshots += 1;
        let img = moment.frame()?;
        self.case.observed = crate::capture::host::mixed(self.case.observed, img.as_raw());
        let golden = self.golden_dir.join(format!("{name}.png"));
        let existed = golden.exists();
        let named = format!("{}/{name}", self.stem);
        let (bless, out_dir) = (self.opts.bless, &self.opts.out_dir);
        let compared = golden::compare_or_bless(&img, &golden, &named, tolerance, bless, out_dir);
        let mut shot = Shot {
            name: name.to_string(),
            golden: golden.clone(),
            actual: None,
            diff: None,
            comparison: compared.as_ref().ok().cloned(),
            tolerance: *tolerance,
            passed: compared.is_ok(),
        };
        match compared {
            Ok(_) if bless && !existed => self.case.blessed += 1,
            Ok(_) => {}
            Err(e) => {
                let renderer = moment
                    .gpu()
                    .map(|g| g.info().to_string())
                    .unwrap_or_default();
                let written = |suffix| {
                    Some(golden::failure_path(out_dir, &named, suffix)).filter(|p| p.exists())
                };
                shot.actual = written(".actual.png");
                shot.diff = written(".diff.png");
                shot.comparison = image::open(&golden).ok().and_then(|g| {
                    golden::compare(&img, &g.into_rgba8(), tolerance)
                        .ok()
                        .map(|(c, _)| c)
                });
                let line = match (&self.case.requirements[..], &shot.comparison) {
                    // A lab's requirement: the student is told what, not where the files went
                    // (the report shows the pictures).
                    ([first, ..], Some(c)) => format!(
                        "{}: the picture {name:?} differs from the reference's: {c}: {}? (relief test --report shows both)",
                        first.id, first.title
                    ),
                    _ => format!("{e} [{renderer}]"),
                };
                let line = self.in_step(line);
                self.case.failures.push(line);
            }
        }
        self.case.shots.push(shot);
        Ok(())
    }

    /// F12: the frame of that moment, captions included, as the window saves it.
    fn f12(&mut self, moment: &mut Moment, name: &str) -> Result<(), FrameError> {
        let path = self.out.join(name);
        match save_f12(&self.out, &path, moment) {
            Ok(()) => self.case.saved.push(path),
            Err(e) => self.case.failures.push(format!("F12: {e}")),
        }
        Ok(())
    }

    fn error(&mut self, e: &ScriptError) {
        let line = self.in_step(e.to_string());
        self.case.failures.push(line);
    }

    fn step(&mut self, _: &mut Moment, step: &StepBegun) -> Result<(), FrameError> {
        self.step = Some(format!("step {} {:?}", step.index + 1, step.title));
        Ok(())
    }

    fn effect(&mut self, effect: Effect) {
        (self.trace)(Step::Effect(effect));
    }
}

/// An F12 frame of `moment` written to `path` in the folder `out` (made if need be).
fn save_f12(out: &Path, path: &Path, moment: &mut Moment) -> Result<(), FrameError> {
    std::fs::create_dir_all(out).map_err(|source| RecordError::File {
        path: out.to_path_buf(),
        source,
    })?;
    let img = moment.frame()?;
    Frame::Color(img).save(path)?;
    Ok(())
}
