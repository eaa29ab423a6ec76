//! The live checklist (F2 in the window): the workspace's `checks/` scripts, run in the
//! background after every good reload, graded per requirement as `relief test --grades`
//! grades them (docs/instructors.md, "Points and partial credit").
//!
//! The scripts run on a worker thread of their own, on a headless context of its own (any
//! backend makes one on any thread: ARCHITECTURE.md, "Contexts and threads"), through the
//! same [`Runner`] as `relief test`, so a check means one thing in the window and in CI. The
//! window only sends requests and reads results: it keeps drawing and answering keys while a
//! run goes. The worker runs at the lowest thread priority, so a run takes what the window
//! leaves. A newer request supersedes a run still going: that run stops after its current
//! script, and the latest state of the workspace is what the list shows.

use crate::testrun::{self, grades, Options, Report, Runner, Step};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

/// The folder of a workspace that the checklist runs.
pub const CHECKS_DIR: &str = "checks";

pub use crate::panels::{Broken, Item, Results, State};
pub use lines::panel_line;

mod lines;

/// A request: its number, and whether the textures changed (the worker then decodes them
/// again).
struct Request {
    generation: u64,
    textures: bool,
    asked: Instant,
}

enum Update {
    Started { total: usize },
    Progress { done: usize, total: usize },
    Finished(Results),
    Note(String),
    Warning(String),
}

/// The window's handle on the worker.
pub struct Checklist {
    requests: Option<mpsc::Sender<Request>>,
    updates: mpsc::Receiver<(u64, Update)>,
    /// The newest request's number; the worker stops a run that is no longer the newest.
    latest: Arc<AtomicU64>,
    pub state: State,
    /// A request made while the workspace was broken, sent at the next good save: whether
    /// the textures changed.
    deferred: Option<bool>,
    worker: Option<std::thread::JoinHandle<()>>,
    /// The runner's warnings (a texture it skips: for stderr, not the panel), not yet taken
    /// ([`Checklist::take_warnings`]).
    warnings: Vec<String>,
}

impl Checklist {
    /// Starts the worker for the workspace at `root`; `notify` is called from the worker
    /// after each update (the window wakes its event loop there and then calls
    /// [`Checklist::poll`]). Nothing runs before the first [`Checklist::request`].
    pub fn start(root: &Path, notify: impl Fn() + Send + 'static) -> Checklist {
        let (requests, inbox) = mpsc::channel::<Request>();
        let (outbox, updates) = mpsc::channel();
        let latest = Arc::new(AtomicU64::new(0));
        let root = root.to_path_buf();
        let shared = latest.clone();
        let send: Sender = Box::new(move |generation, update| {
            let _ = outbox.send((generation, update));
            notify();
        });
        // The worker (its runner holds a context, which stays on its thread) is made there.
        let spawned = std::thread::Builder::new()
            .name("relief-checklist".into())
            .spawn(move || {
                let worker = Worker {
                    root,
                    latest: shared,
                    send,
                    runner: None,
                };
                worker.serve(inbox)
            });
        let (requests, worker, note) = match spawned {
            Ok(handle) => (Some(requests), Some(handle), None),
            Err(e) => (
                None,
                None,
                Some(format!("checklist: cannot start a thread: {e}")),
            ),
        };
        Checklist {
            requests,
            updates,
            latest,
            state: State {
                note,
                ..State::default()
            },
            deferred: None,
            worker,
            warnings: Vec::new(),
        }
    }

    /// Runs the checks again on the workspace as it is on disk now, superseding any run
    /// still going. `textures`: the textures changed since the last request.
    /// While the workspace is broken ([`Checklist::after_reload`]) the request waits for
    /// the next good save: the checks would only fail on the compile error.
    pub fn request(&mut self, textures: bool) {
        if self.state.broken.is_some() {
            self.deferred = Some(self.deferred.unwrap_or(false) | textures);
            return;
        }
        let generation = self.latest.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some(tx) = &self.requests {
            let asked = Instant::now();
            let _ = tx.send(Request {
                generation,
                textures,
                asked,
            });
        }
    }

    /// After a reload: `broken`, what it left failing (None: all good), and `run`, whether
    /// it changed what the checks see (and if the textures changed). A broken workspace stops
    /// the run in progress (it would read the broken files) and holds every request back
    /// until the next good save, which sends the one held back.
    pub fn after_reload(&mut self, broken: Option<Broken>, run: Option<bool>) {
        if broken.is_some() {
            self.state.broken = broken;
            if self.state.running.take().is_some() {
                self.latest.fetch_add(1, Ordering::SeqCst);
                self.deferred = Some(self.deferred.unwrap_or(false));
            }
        }
        if let Some(textures) = run {
            self.request(textures);
        }
        if broken.is_none() {
            self.state.broken = None;
            if let Some(textures) = self.deferred.take() {
                self.request(textures);
            }
        }
    }

    /// The runner's warnings since the last call, for the window to print.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// Takes the worker's updates of the newest request into [`Checklist::state`]; true when
    /// something changed.
    pub fn poll(&mut self) -> bool {
        let latest = self.latest.load(Ordering::SeqCst);
        let mut changed = false;
        while let Ok((generation, update)) = self.updates.try_recv() {
            if generation != latest {
                continue;
            }
            changed = true;
            let state = &mut self.state;
            match update {
                Update::Started { total } => state.running = Some((0, total)),
                Update::Progress { done, total } => state.running = Some((done, total)),
                Update::Finished(results) => {
                    state.running = None;
                    state.note = None;
                    state.results = Some(results);
                    state.runs += 1;
                }
                Update::Note(note) => {
                    state.running = None;
                    state.results = None;
                    state.note = Some(note);
                }
                Update::Warning(line) => self.warnings.push(line),
            }
        }
        changed
    }
}

/// How long dropping a [`Checklist`] waits for its worker to end.
const JOIN_WITHIN: std::time::Duration = std::time::Duration::from_secs(2);

impl Drop for Checklist {
    fn drop(&mut self) {
        // Supersedes the run in progress (it stops after its current script) and closes the
        // channel, so the worker ends and frees its context. It is joined if it ends soon
        // (an idle worker ends at once): a context left to the process's exit can crash
        // there (Windows' driver unloads under it). One still busy after JOIN_WITHIN (a
        // student's shader that takes minutes to compile) is left running: quitting the
        // window never waits on it.
        self.latest.store(u64::MAX, Ordering::SeqCst);
        self.requests = None;
        if let Some(worker) = self.worker.take() {
            let started = Instant::now();
            while !worker.is_finished() && started.elapsed() < JOIN_WITHIN {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            if worker.is_finished() {
                let _ = worker.join();
            }
        }
    }
}

type Sender = Box<dyn Fn(u64, Update) + Send>;

struct Worker {
    root: PathBuf,
    latest: Arc<AtomicU64>,
    send: Sender,
    /// Kept from run to run: it re-reads shaders and scripts before each script, and keeps
    /// its context and decoded textures.
    runner: Option<Runner>,
}

impl Worker {
    fn serve(mut self, inbox: mpsc::Receiver<Request>) {
        if let Err(e) = lower_priority() {
            log::info!("checklist: the worker keeps the normal priority ({e:?})");
        }
        let out_dir = std::env::temp_dir().join(format!("relief-checklist-{}", std::process::id()));
        while let Ok(mut request) = inbox.recv() {
            // Only the newest request matters; the others were superseded while waiting.
            let mut textures = request.textures;
            while let Ok(newer) = inbox.try_recv() {
                textures |= newer.textures;
                request = Request {
                    asked: request.asked,
                    ..newer
                };
            }
            if textures {
                self.runner = None;
            }
            self.run(&request, &out_dir);
        }
        let _ = std::fs::remove_dir_all(&out_dir);
    }

    fn superseded(&self, generation: u64) -> bool {
        self.latest.load(Ordering::SeqCst) != generation
    }

    fn run(&mut self, request: &Request, out_dir: &Path) {
        let generation = request.generation;
        if self.superseded(generation) {
            return;
        }
        let dir = self.root.join(CHECKS_DIR);
        let scripts = match testrun::collect(std::slice::from_ref(&dir)) {
            Ok(s) => s,
            Err(_) => return (self.send)(generation, Update::Note(no_checks(&dir))),
        };
        let total = scripts.len();
        (self.send)(generation, Update::Started { total });
        if self.runner.is_none() {
            let opts = Options {
                out_dir: out_dir.to_path_buf(),
                ..Options::new(&self.root)
            };
            match Runner::new(opts) {
                Ok(r) => self.runner = Some(r),
                Err(e) => return (self.send)(generation, Update::Note(format!("checklist: {e}"))),
            }
        }
        let mut report = Report::default();
        for (i, script) in scripts.iter().enumerate() {
            if self.superseded(generation) {
                return;
            }
            let Some(runner) = self.runner.as_mut() else {
                return;
            };
            let send = &self.send;
            report.cases.push(runner.run_traced(script, &mut |step| {
                if let Step::Warning(line) = step {
                    send(generation, Update::Warning(line.to_string()));
                }
            }));
            (self.send)(generation, Update::Progress { done: i + 1, total });
        }
        if self.superseded(generation) {
            return;
        }
        let seconds = request.asked.elapsed().as_secs_f64();
        let results = results(report, seconds, &self.root, out_dir);
        (self.send)(generation, Update::Finished(results));
    }
}

/// Puts the calling thread, and the driver threads it starts later (they inherit it), at the
/// lowest priority of the normal class: the window comes first, and a window that redraws
/// without pause still leaves the checks a share (the idle class would starve them).
fn lower_priority() -> Result<(), thread_priority::Error> {
    thread_priority::set_current_thread_priority(thread_priority::ThreadPriority::Min)
}

/// What the panel says in a workspace without checks.
fn no_checks(dir: &Path) -> String {
    format!(
        "no checks in {}/: `relief init --lab tp6 {}` adds the lab's (your files are kept), or put test scripts there",
        crate::paths::shown(dir),
        crate::paths::shown(dir.parent().unwrap_or(Path::new(".")))
    )
}

/// The report graded per requirement, as `relief test --grades` grades one workspace, with
/// each failure line as the panel shows it ([`panel_line`]).
pub fn results(report: Report, seconds: f64, root: &Path, out_dir: &Path) -> Results {
    let lines = |text: &[String]| -> Vec<String> {
        text.iter()
            .flat_map(|t| t.lines())
            .map(|l| panel_line(l, root, out_dir))
            .collect()
    };
    let unlisted = report
        .cases
        .iter()
        .filter(|c| c.requirements.is_empty())
        .map(|c| (panel_line(&c.file, root, out_dir), lines(&c.failures)))
        .collect();
    let g = grades::grade(&[(String::new(), report)]);
    let row = &g.rows[0];
    let items = g
        .requirements
        .iter()
        .zip(&row.outputs)
        .map(|(r, output)| Item {
            id: r.id.clone(),
            title: r.title.clone(),
            points: r.points,
            passed: output.is_empty(),
            failures: lines(std::slice::from_ref(output)),
        })
        .collect();
    Results {
        items,
        earned: row.total,
        max: g.max,
        unlisted,
        seconds,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::script::requirement::Requirement;
    use crate::testrun::Case;

    pub(crate) const RENDERER: &str = "[OpenGL 4.5 (Core Profile) Mesa on llvmpipe]";

    pub(crate) fn golden_line(root: &str, out: &str) -> String {
        format!(
            "e05/directional: differs from {root}/checks/golden/e05/directional.png: score 0.93408, 18963 of 135000 pixels differ (14.047%); see {out}/e05/directional.actual.png and {out}/e05/directional.diff.png {RENDERER}"
        )
    }

    #[test]
    fn a_failing_requirement_keeps_every_line_as_the_panel_shows_it() {
        let (root, out) = (Path::new("/ws"), Path::new("/tmp/relief-checklist-7"));
        let requirement = |id: &str| vec![Requirement::new(id, "a title", 5.0, 1).unwrap()];
        let case = |file: &str, id: Option<&str>, failures: Vec<String>| Case {
            file: file.into(),
            failures,
            requirements: id.map(requirement).unwrap_or_default(),
            ..Case::default()
        };
        let report = Report {
            cases: vec![
                case(
                    "/ws/checks/e05.rhai",
                    Some("E5"),
                    vec![
                        "/ws/checks/e05.rhai:3:1: error: first".into(),
                        golden_line("/ws", "/tmp/relief-checklist-7"),
                        "and 2 more".into(),
                    ],
                ),
                case("/ws/checks/e10.rhai", Some("E10"), vec![]),
                case("/ws/checks/extra.rhai", None, vec!["one\ntwo".into()]),
            ],
            ..Report::default()
        };
        let r = results(report, 1.5, root, out);
        let e5 = &r.items[0];
        assert_eq!((e5.id.as_str(), e5.passed), ("E5", false));
        assert_eq!(e5.failures.len(), 3, "{:?}", e5.failures);
        assert_eq!(e5.failures[0], "checks/e05.rhai:3:1: error: first");
        assert!(
            e5.failures[1].starts_with("e05/directional: differs from checks/golden/")
                && !e5.failures[1].contains("/tmp/"),
            "{}",
            e5.failures[1]
        );
        assert_eq!(e5.failures[2], "and 2 more");
        assert!(r.items[1].passed && r.items[1].failures.is_empty());
        assert_eq!(
            r.unlisted,
            vec![("checks/extra.rhai".into(), vec!["one".into(), "two".into()])]
        );
        assert_eq!((r.earned, r.max), (5.0, 10.0));
    }

    #[test]
    fn a_broken_workspace_holds_the_checks_back_until_a_good_save() {
        // No checks/: the worker answers with a note and never makes a context.
        let dir = std::env::temp_dir().join(format!("relief-unit-broken-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut list = Checklist::start(&dir, || {});
        let sent = |l: &Checklist| l.latest.load(Ordering::SeqCst);
        list.after_reload(None, Some(false));
        assert_eq!((sent(&list), list.state.broken), (1, None));
        // The save breaks the shaders during a run: the run stops, the panel says so.
        list.state.running = Some((1, 12));
        list.after_reload(Some(Broken::Shaders), None);
        assert_eq!(list.state.broken, Some(Broken::Shaders));
        assert_eq!(list.state.running, None);
        assert_eq!(sent(&list), 2, "the run in progress is superseded");
        // F2, or a save that breaks the scripts too: nothing runs, the textures are kept.
        list.after_reload(Some(Broken::Both), Some(true));
        list.request(false);
        assert_eq!((sent(&list), list.deferred), (2, Some(true)));
        assert_eq!(list.state.broken, Some(Broken::Both));
        // The good save runs what was held back, once, even if it changed nothing.
        list.after_reload(None, None);
        assert_eq!(
            (sent(&list), list.deferred, list.state.broken),
            (3, None, None)
        );
        list.after_reload(None, None);
        assert_eq!(sent(&list), 3, "nothing held back, nothing changed: no run");
        // Broken and fixed with no run in between: the fix's change runs once.
        list.after_reload(Some(Broken::Scripts), None);
        list.after_reload(None, Some(false));
        assert_eq!(sent(&list), 4);
        drop(list);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
