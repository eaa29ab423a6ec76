//! The parent's side of isolation: starts a child per workspace (and again after a script
//! that stopped its child), reads its steps, and enforces the limits.

use super::{failed, Doing, Isolation, Message};
use crate::testrun::{Case, Options, Report};
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How often the parent looks at the clock and the child's memory between its lines.
const TICK: Duration = Duration::from_millis(100);

/// How a child ended.
enum Ended {
    /// It ran every script it was given.
    All { renderer: String },
    /// It stopped in the script after those it finished: why, in one line, and how long
    /// that script had run.
    Stopped(String, f64),
    /// It could not open the workspace: every script left fails with this.
    Refused(String),
}

/// Runs `scripts` against `opts.root`, in as many children as it takes: a script that stops
/// its child fails with the reason, and the next child starts at the script after it. When
/// the first two scripts both stop their children and none has finished, the fault is the
/// workspace's own (its shaders or scripts, which every script loads): the rest fail
/// without running, so that one broken workspace costs at most two time limits.
/// `progress` gets each case as it is known.
pub fn run(
    iso: &Isolation,
    scripts: &[PathBuf],
    opts: &Options,
    progress: &mut dyn FnMut(&Case),
) -> Report {
    let mut report = Report::default();
    let mut next = 0;
    let mut stops = 0;
    while next < scripts.len() {
        let before = report.cases.len();
        let ended = child(iso, &scripts[next..], opts, &mut |case| {
            progress(&case);
            report.cases.push(case);
        });
        next += report.cases.len() - before;
        let left = &scripts[next.min(scripts.len())..];
        match ended {
            Ended::All { renderer } => {
                if report.renderer.is_empty() {
                    report.renderer = renderer;
                }
            }
            Ended::Stopped(why, seconds) => {
                // A child that stops after its last script loses nothing.
                if let Some(script) = left.first() {
                    let case = Case {
                        seconds,
                        ..failed(script, why.clone())
                    };
                    progress(&case);
                    report.cases.push(case);
                    next += 1;
                }
                stops += 1;
                if stops == 2 && next == 2 {
                    let why = format!("not run: the workspace's first two scripts stopped their child processes ({why})");
                    fail_all(&scripts[next..], &why, progress, &mut report);
                    next = scripts.len();
                }
            }
            Ended::Refused(why) => {
                fail_all(left, &why, progress, &mut report);
                next = scripts.len();
            }
        }
    }
    report
}

/// Each of `scripts` fails with `why`, without running.
fn fail_all(scripts: &[PathBuf], why: &str, progress: &mut dyn FnMut(&Case), report: &mut Report) {
    for script in scripts {
        let case = failed(script, why.to_string());
        progress(&case);
        report.cases.push(case);
    }
}

/// [`run`] for each workspace, `jobs` of them side by side. `progress` gets the
/// workspace's index with each case, and with None once the workspace is done. The reports
/// come back in the order of `workspaces`.
pub fn run_all(
    iso: &Isolation,
    scripts: &[PathBuf],
    workspaces: &[Options],
    jobs: usize,
    progress: &(dyn Fn(usize, Option<&Case>) + Sync),
) -> Vec<Report> {
    let next = AtomicUsize::new(0);
    let reports: Mutex<Vec<Option<Report>>> = Mutex::new(workspaces.iter().map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, workspaces.len().max(1)) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(opts) = workspaces.get(i) else {
                    break;
                };
                let report = run(iso, scripts, opts, &mut |case| progress(i, Some(case)));
                progress(i, None);
                if let Ok(mut reports) = reports.lock() {
                    reports[i] = Some(report);
                }
            });
        }
    });
    let reports = reports.into_inner().unwrap_or_else(|e| e.into_inner());
    reports.into_iter().map(Option::unwrap_or_default).collect()
}

/// One child over `scripts`, until it ends or is stopped.
fn child(
    iso: &Isolation,
    scripts: &[PathBuf],
    opts: &Options,
    done: &mut dyn FnMut(Case),
) -> Ended {
    let mut child = match spawn(iso, scripts, opts) {
        Ok(child) => child,
        Err(e) => return Ended::Refused(format!("cannot start {}: {e}", iso.exe.display())),
    };
    let (from_child, reader) = read_lines(&mut child);
    let mut watch = Watch::new(scripts);
    let stopped = supervise(iso, &mut child, &from_child, &mut watch, done);
    // The script's time ends here, before the wait: a killed child's gigabytes take the
    // kernel a while to free, and that is not the script's time.
    let seconds = watch.started.elapsed().as_secs_f64();
    let status = child.wait();
    if let Some(reader) = reader {
        let _ = reader.join();
    }
    watch.ended(stopped, status, seconds)
}

/// `relief test --child` over `scripts` in `opts`'s workspace, its steps on a pipe.
fn spawn(iso: &Isolation, scripts: &[PathBuf], opts: &Options) -> std::io::Result<Child> {
    let mut command = Command::new(&iso.exe);
    command
        .arg("test")
        .arg("--child")
        .arg("--root")
        .arg(&opts.root)
        .arg("--out-dir")
        .arg(&opts.out_dir);
    if let Some(lab) = &opts.lab {
        command.arg("--lab").arg(&lab.source);
    }
    if opts.bless {
        command.arg("--bless");
    }
    command.arg("--").args(scripts);
    command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
}

/// The child's stdout as lines on a channel, read by a thread of their own so that the
/// parent can look at the clock while the child is silent.
fn read_lines(child: &mut Child) -> (mpsc::Receiver<String>, Option<JoinHandle<()>>) {
    let (lines, from_child) = mpsc::channel();
    let reader = child.stdout.take().map(|stdout| {
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                if lines.send(line).is_err() {
                    break;
                }
            }
        })
    });
    (from_child, reader)
}

/// Follows the child's lines until its stdout closes, or until it breaks a limit: then it
/// is killed, and the reason comes back.
fn supervise(
    iso: &Isolation,
    child: &mut Child,
    from_child: &mpsc::Receiver<String>,
    watch: &mut Watch,
    done: &mut dyn FnMut(Case),
) -> Option<String> {
    loop {
        match from_child.recv_timeout(TICK) {
            Ok(line) => watch.line(&line, done),
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => return None,
        }
        if let Some(why) = watch.over_limit(iso, child.id()) {
            let _ = child.kill();
            return Some(why);
        }
    }
}

/// What the parent knows of a child from its lines.
struct Watch<'s> {
    scripts: &'s [PathBuf],
    /// How many of the scripts it finished.
    finished: usize,
    doing: Doing,
    /// When the script it is in started.
    started: Instant,
    renderer: Option<String>,
    refused: Option<String>,
}

impl<'s> Watch<'s> {
    fn new(scripts: &'s [PathBuf]) -> Self {
        Watch {
            scripts,
            finished: 0,
            doing: Doing::Loading,
            started: Instant::now(),
            renderer: None,
            refused: None,
        }
    }

    /// One line of the child's stdout.
    fn line(&mut self, line: &str, done: &mut dyn FnMut(Case)) {
        match serde_json::from_str::<Message>(line) {
            Ok(Message::Start) => {
                self.doing = Doing::Loading;
                self.started = Instant::now();
            }
            Ok(Message::Compiling) => self.doing = Doing::Compiling,
            Ok(Message::Playing) => self.doing = Doing::Playing,
            Ok(Message::Screenshot { name }) => self.doing = Doing::Screenshot(name),
            Ok(Message::Done { case }) => {
                done(case);
                self.finished += 1;
                self.doing = Doing::Loading;
                self.started = Instant::now();
            }
            Ok(Message::Renderer { info }) => self.renderer = Some(info),
            Ok(Message::Refused { message }) => self.refused = Some(message),
            // Not the protocol's: a library's print; the child's stderr shows it.
            Err(_) => log::debug!("child: {line}"),
        }
    }

    /// Why the child must stop now, if it is over the time or the memory limit.
    fn over_limit(&self, iso: &Isolation, pid: u32) -> Option<String> {
        if self.started.elapsed() > iso.timeout() {
            return Some(format!(
                "timed out after {} s {}",
                iso.timeout_s,
                self.where_()
            ));
        }
        let limit = iso.memory_mb?;
        resident_mb(pid)
            .is_some_and(|mb| mb > limit)
            .then(|| format!("killed: over the {limit} MB memory limit {}", self.where_()))
    }

    /// Which script the child is in, and doing what.
    fn where_(&self) -> String {
        let script = self
            .scripts
            .get(self.finished)
            .map_or(Path::new("?"), |p| p.as_path());
        format!("in {} {}", crate::paths::shown(script), self.doing)
    }

    /// How the child ended, from why it was stopped, its exit status and what it said.
    fn ended(
        mut self,
        stopped: Option<String>,
        status: std::io::Result<ExitStatus>,
        seconds: f64,
    ) -> Ended {
        if let Some(why) = stopped {
            return Ended::Stopped(why, seconds);
        }
        if let Some(message) = self.refused.take() {
            return Ended::Refused(message);
        }
        match (status, self.renderer.take()) {
            (Ok(status), Some(renderer)) if status.success() => Ended::All { renderer },
            (Ok(status), _) => Ended::Stopped(
                format!("crashed: {} {}", described(status), self.where_()),
                seconds,
            ),
            (Err(e), _) => Ended::Stopped(format!("lost the child process: {e}"), seconds),
        }
    }
}

/// An exit status as a grader reads it: the signal by name, or the exit code.
fn described(status: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            let name = match signal {
                4 => " (SIGILL)",
                6 => " (SIGABRT)",
                7 => " (SIGBUS)",
                8 => " (SIGFPE)",
                9 => " (SIGKILL)",
                11 => " (SIGSEGV)",
                15 => " (SIGTERM)",
                _ => "",
            };
            return format!("signal {signal}{name}");
        }
    }
    match status.code() {
        // Windows reports an exception as its NTSTATUS, e.g. 0xC0000005 (access violation).
        Some(code) if cfg!(windows) && code < 0 => format!("exception {:#010X}", code as u32),
        Some(code) => format!("exit code {code}"),
        None => "no exit code".into(),
    }
}

/// The child's resident memory in MB, where the platform tells it.
fn resident_mb(pid: u32) -> Option<u64> {
    if cfg!(target_os = "linux") {
        // VmRSS: the resident set, in kB.
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
        let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb / 1024)
    } else if cfg!(unix) {
        // macOS and the BSDs: ps prints the resident set in kB.
        let out = Command::new("ps")
            .args(["-o", "rss=", "-p", &pid.to_string()])
            .output()
            .ok()?;
        let kb: u64 = String::from_utf8_lossy(&out.stdout).trim().parse().ok()?;
        Some(kb / 1024)
    } else {
        // Windows: no limit is enforced (docs/instructors.md says so); the timeout still is.
        None
    }
}
