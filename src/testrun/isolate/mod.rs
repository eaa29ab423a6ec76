//! Grading untrusted workspaces (docs/instructors.md, "Isolation"): each workspace's scripts
//! run in a child process of relief itself (`relief test --child`), which reports every
//! [`Step`] as a JSON line on its stdout. The parent (`supervise`) watches the child: a
//! script that runs past the time limit, a child over the memory limit, or a child that
//! crashes becomes that script's failure, one line naming what happened and where, and a new
//! child goes on with the scripts after it. Nothing a workspace does reaches another's
//! results: each has its own process, context and driver state.

mod supervise;

pub use supervise::{run, run_all};

use super::{run_traced, Case, Options, Step};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// A script's time limit when none is given: a correct lab's slowest check takes seconds.
pub const DEFAULT_TIMEOUT_S: f64 = 120.0;
/// A workspace's memory limit when none is given: a lab's run stays in a few hundred MB.
pub const DEFAULT_MEMORY_MB: u64 = 2048;

/// How many workspaces run side by side when not told: two on a machine with two cores or
/// more, which grades a class faster than one (a script's compile is single-threaded while
/// llvmpipe's drawing takes every core; docs/performance.md); more is not measured.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

/// How child processes are made and bounded.
#[derive(Clone, Debug)]
pub struct Isolation {
    /// The relief executable that runs the children.
    pub exe: PathBuf,
    /// Per script, from its start to its end (loading, compiling, playing).
    pub timeout_s: f64,
    /// Per workspace, its resident memory; None: no limit.
    pub memory_mb: Option<u64>,
}

impl Isolation {
    pub fn new(exe: PathBuf) -> Isolation {
        Isolation {
            exe,
            timeout_s: DEFAULT_TIMEOUT_S,
            memory_mb: Some(DEFAULT_MEMORY_MB),
        }
    }

    /// Children of `exe` bounded by the limits given, the defaults for the others.
    pub fn within(exe: PathBuf, limits: &Limits) -> Isolation {
        let iso = Isolation::new(exe);
        Isolation {
            timeout_s: limits.timeout_s.unwrap_or(iso.timeout_s),
            memory_mb: limits.memory_mb.or(iso.memory_mb),
            ..iso
        }
    }

    fn timeout(&self) -> Duration {
        Duration::from_secs_f64(self.timeout_s)
    }
}

/// The limits a grading run is given (`relief test --timeout --memory --jobs`); None: not
/// given.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits {
    pub timeout_s: Option<f64>,
    pub memory_mb: Option<u64>,
    /// How many workspaces run side by side.
    pub jobs: Option<u64>,
}

impl Limits {
    /// Whether any limit was given: then even one workspace runs isolated.
    pub fn given(&self) -> bool {
        self.timeout_s.is_some() || self.memory_mb.is_some() || self.jobs.is_some()
    }
}

/// One line of a child's stdout.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
enum Message {
    Start,
    Compiling,
    Playing,
    Screenshot {
        name: String,
    },
    Done {
        case: Case,
    },
    /// The run ended; what it drew with.
    Renderer {
        info: String,
    },
    /// The workspace could not be opened: every script fails with this.
    Refused {
        message: String,
    },
}

/// Where a script was when its child stopped, for the failure line.
#[derive(Clone, Debug, PartialEq)]
enum Doing {
    Loading,
    Compiling,
    Playing,
    Screenshot(String),
}

impl std::fmt::Display for Doing {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Doing::Loading => write!(f, "while loading the scripts"),
            Doing::Compiling => write!(f, "while compiling the shaders"),
            Doing::Playing => write!(f, "while playing the timeline"),
            Doing::Screenshot(name) => write!(f, "at screenshot {name:?}"),
        }
    }
}

/// The child's side: runs `scripts` against `opts.root` and writes each step to `out`, a
/// JSON line each, flushed at once so that the parent always knows where the child is. Its
/// warnings go to `err` (the parent passes the child's stderr through).
pub fn serve(scripts: &[PathBuf], opts: &Options, out: &mut dyn Write, err: &mut dyn Write) {
    let mut send = |message: &Message| {
        if let Ok(line) = serde_json::to_string(message) {
            let _ = writeln!(out, "{line}");
            let _ = out.flush();
        }
    };
    let ran = run_traced(scripts, opts, &mut |step| {
        let message = match step {
            Step::Start(_) => Message::Start,
            Step::Compiling => Message::Compiling,
            Step::Playing => Message::Playing,
            Step::Screenshot(name) => Message::Screenshot { name: name.into() },
            Step::Done(case) => Message::Done { case: case.clone() },
            Step::Effect(_) => return,
            Step::Warning(line) => {
                let _ = writeln!(err, "{line}");
                return;
            }
        };
        send(&message);
    });
    send(&match ran {
        Ok(report) => Message::Renderer {
            info: report.renderer,
        },
        Err(e) => Message::Refused {
            message: e.to_string(),
        },
    });
}

/// A script that its child did not finish: one failure line.
fn failed(script: &Path, why: String) -> Case {
    Case {
        file: crate::paths::shown(script),
        failures: vec![why],
        ..Case::default()
    }
}
