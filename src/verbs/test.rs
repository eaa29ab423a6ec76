//! `relief test`: runs test scripts through the [`crate::testrun`] runner, prints a line
//! per script and the summary, and writes JUnit XML and an HTML report when asked. Given
//! several workspaces (`--root A --root B`), it runs the same tests against each: the
//! shaders, scripts and textures come from the workspace, the goldens from beside the tests
//! (grading, docs/scripting.md "Grading"). Several workspaces, or a limit given, run
//! isolated: each workspace in child processes bounded in time and memory
//! ([`testrun::isolate`]); one workspace with no limit runs in this process.

use super::{failed, io, usage, Failure};
use crate::testrun::isolate::{default_jobs, Isolation, Limits};
use crate::testrun::{self, Case, Report, Step};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

#[derive(Default)]
pub struct TestOptions {
    /// The workspace folders; one, or several to grade.
    pub roots: Vec<PathBuf>,
    /// Test scripts or folders of them; none: the (first) workspace's tests/scenes.
    pub paths: Vec<PathBuf>,
    /// Write missing or differing goldens instead of failing.
    pub bless: bool,
    /// Also write the results as JUnit XML to this file (one per workspace when several:
    /// FILE's stem gets `-<workspace>`).
    pub junit: Option<PathBuf>,
    /// Run only this slice of the scripts (`--shard K/N`).
    pub shard: Option<testrun::Shard>,
    /// Also write an HTML report into this folder.
    pub report: Option<PathBuf>,
    /// Also write the grades to these files (`.csv`, `.json`).
    pub grades: Vec<PathBuf>,
    /// Run each workspace in child processes of this relief, within these limits.
    pub isolation: Option<Isolation>,
    /// Isolated workspaces run this many side by side.
    pub jobs: usize,
    /// This process is a grading run's child: one workspace, its steps as JSON lines on
    /// stdout (`relief test --child`, hidden).
    pub child: bool,
    /// Where failure images and F12 frames go, instead of `target/relief-test/`.
    pub out_dir: Option<PathBuf>,
    /// `--lab`: the lab whose reference grades every workspace; None: the lab each workspace
    /// is (its `lab.toml`; tp6 without one).
    pub lab: Option<std::sync::Arc<crate::lab::Lab>>,
}

impl TestOptions {
    /// How these options run under the limits given (docs/instructors.md, "Isolation and limits"):
    /// several workspaces, or any limit given, run in child processes of this executable,
    /// bounded by the limits given and the defaults for the others; one workspace with no
    /// limit, and a grading run's child itself, run in this process.
    /// A limit this platform cannot enforce is said on `err`.
    pub fn limited(mut self, limits: Limits, err: &mut dyn Write) -> Result<TestOptions, Failure> {
        self.jobs = limits.jobs.map_or_else(default_jobs, |n| n as usize);
        if (self.roots.len() > 1 || limits.given()) && !self.child {
            let exe =
                std::env::current_exe().map_err(|e| io("cannot find relief's executable", e))?;
            self.isolation = Some(Isolation::within(exe, &limits));
            if limits.memory_mb.is_some() && cfg!(windows) {
                let _ = writeln!(
                    err,
                    "relief: --memory is not enforced on Windows (--timeout is)"
                );
            }
        }
        Ok(self)
    }
}

/// A workspace's short name: its folder's name (for output lines, files and the report).
fn name_of(root: &Path) -> String {
    root.canonicalize()
        .ok()
        .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| crate::paths::shown(root))
}

pub fn test(
    options: &TestOptions,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), Failure> {
    let first = options
        .roots
        .first()
        .ok_or_else(|| usage("test: no workspace"))?;
    let paths = test_paths(options, first)?;
    if options.child {
        let scripts = testrun::collect(&paths)?;
        testrun::isolate::serve(&scripts, &workspace_options(options, first, ""), out, err);
        return Ok(());
    }
    check_grades_paths(&options.grades)?;
    let scripts = pick_scripts(options, &paths, out)?;
    let names: Vec<String> = options.roots.iter().map(|r| name_of(r)).collect();
    let reports = run_workspaces(options, &scripts, &names, out, err)?;
    let graded = write_junit(options, names, reports)?;
    let grades = testrun::grades::grade(&graded);
    report_grades(options, &graded, &grades, out)?;
    let all = testrun::Report {
        cases: graded.into_iter().flat_map(|(_, r)| r.cases).collect(),
        ..testrun::Report::default()
    };
    let _ = writeln!(out, "{}", all.summary());
    if all.failed() > 0 || !grades.conflicts.is_empty() {
        return Err(failed(""));
    }
    Ok(())
}

/// The scripts or folders given, else the first workspace's tests/scenes.
fn test_paths(options: &TestOptions, first: &Path) -> Result<Vec<PathBuf>, Failure> {
    if !options.paths.is_empty() {
        return Ok(options.paths.clone());
    }
    let default = first.join("tests").join("scenes");
    if !default.is_dir() {
        return Err(usage(format!(
            "test: give test scripts or folders (there is no {})",
            default.display()
        )));
    }
    Ok(vec![default])
}

/// The runner's options for one workspace.
fn workspace_options(options: &TestOptions, root: &Path, name: &str) -> testrun::Options {
    let mut opts = testrun::Options {
        bless: options.bless,
        ..testrun::Options::new(root)
    };
    if let Some(dir) = &options.out_dir {
        opts.out_dir = dir.clone();
    }
    if let Some(lab) = &options.lab {
        opts.lab = Some(lab.clone());
    }
    if options.roots.len() > 1 {
        // Each workspace's failure images apart from the others'.
        opts.out_dir = opts.out_dir.join(name);
    }
    opts
}

/// Bad --grades files fail before anything runs.
fn check_grades_paths(grades: &[PathBuf]) -> Result<(), Failure> {
    for path in grades {
        testrun::grades::Format::of(path)?;
        let missing = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty() && !p.is_dir());
        if let Some(parent) = missing {
            return Err(usage(format!(
                "--grades {}: no such folder {}",
                crate::paths::shown(path),
                crate::paths::shown(parent)
            )));
        }
    }
    Ok(())
}

/// The scripts under `paths`, only the shard's when one is given.
fn pick_scripts(
    options: &TestOptions,
    paths: &[PathBuf],
    out: &mut dyn Write,
) -> Result<Vec<PathBuf>, Failure> {
    let mut scripts = testrun::collect(paths)?;
    if let Some(shard) = options.shard {
        let all = scripts.len();
        scripts = shard.pick(&scripts);
        let _ = writeln!(out, "shard {shard}: {} of {all} script(s)", scripts.len());
    }
    Ok(scripts)
}

/// Each workspace's report, isolated or in this process, printing lines as cases finish.
fn run_workspaces(
    options: &TestOptions,
    scripts: &[PathBuf],
    names: &[String],
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Vec<Report>, Failure> {
    let grading = options.roots.len() > 1;
    let workspaces: Vec<testrun::Options> = (options.roots.iter().zip(names))
        .map(|(root, name)| workspace_options(options, root, name))
        .collect();
    let header = |i: usize| {
        if grading {
            format!("workspace {}", crate::paths::shown(&options.roots[i]))
        } else {
            String::new()
        }
    };
    if let Some(iso) = &options.isolation {
        return Ok(isolated(
            iso,
            scripts,
            &workspaces,
            options.jobs,
            &header,
            out,
        ));
    }
    let mut reports = Vec::new();
    for (i, opts) in workspaces.iter().enumerate() {
        print(out, &[header(i)]);
        let report = testrun::run_traced(scripts, opts, &mut |step| match step {
            Step::Done(case) => print(out, &lines(case)),
            Step::Warning(line) => print(err, &[line.to_string()]),
            _ => {}
        });
        reports.push(report?);
    }
    Ok(reports)
}

/// Names each report, marks it with the shard, and writes its JUnit XML when asked.
fn write_junit(
    options: &TestOptions,
    names: Vec<String>,
    reports: Vec<Report>,
) -> Result<Vec<(String, Report)>, Failure> {
    let grading = options.roots.len() > 1;
    let mut graded = Vec::new();
    for (name, report) in names.into_iter().zip(reports) {
        let report = testrun::Report {
            shard: options.shard,
            ..report
        };
        if let Some(path) = &options.junit {
            let path = if grading {
                testrun::suffixed(path, &name)
            } else {
                path.clone()
            };
            std::fs::write(&path, testrun::junit(&report))
                .map_err(|e| io(format!("--junit {}", path.display()), e))?;
        }
        graded.push((name, report));
    }
    Ok(graded)
}

/// The HTML report, the conflicts and points, the --grades files and the step summary.
fn report_grades(
    options: &TestOptions,
    graded: &[(String, Report)],
    grades: &testrun::grades::Grades,
    out: &mut dyn Write,
) -> Result<(), Failure> {
    if let Some(dir) = &options.report {
        match graded {
            [(_, one)] => testrun::write_report(dir, one),
            many => testrun::write_grades(dir, many, grades),
        }?;
    }
    for conflict in &grades.conflicts {
        let _ = writeln!(out, "{conflict}");
    }
    if !grades.requirements.is_empty() {
        for row in &grades.rows {
            let _ = writeln!(
                out,
                "points {}: {} of {}",
                row.workspace, row.total, grades.max
            );
        }
    }
    for path in &options.grades {
        testrun::grades::write(path, grades, options.roots.len() > 1)?;
    }
    step_summary(grades)
}

/// On GitHub Actions, the grades as Markdown in the job's step summary.
fn step_summary(grades: &testrun::grades::Grades) -> Result<(), Failure> {
    let Some(summary) =
        std::env::var_os("GITHUB_STEP_SUMMARY").filter(|_| !grades.requirements.is_empty())
    else {
        return Ok(());
    };
    let appended = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&summary)
        .and_then(|mut f| f.write_all(grades.markdown().as_bytes()));
    appended.map_err(|e| {
        io(
            format!("GITHUB_STEP_SUMMARY={}", Path::new(&summary).display()),
            e,
        )
    })
}

/// The workspaces in child processes, `jobs` at a time. Their lines come out in the order of
/// the workspaces, each workspace's as its cases finish while it is the first unfinished.
fn isolated(
    iso: &Isolation,
    scripts: &[PathBuf],
    workspaces: &[testrun::Options],
    jobs: usize,
    header: &dyn Fn(usize) -> String,
    out: &mut dyn Write,
) -> Vec<Report> {
    let n = workspaces.len();
    let (tx, rx) = mpsc::channel::<(usize, Option<Vec<String>>)>();
    let reports = std::thread::scope(|scope| {
        let tx = &tx;
        let runner = scope.spawn(move || {
            testrun::isolate::run_all(iso, scripts, workspaces, jobs, &|i, case| {
                let _ = tx.send((i, case.map(lines)));
            })
        });
        // Lines of the workspaces after the one being printed wait here.
        let mut waiting: Vec<Vec<String>> = vec![Vec::new(); n];
        let mut ended = vec![false; n];
        let mut current = 0;
        print(out, &[header(0)]);
        while current < n {
            let Ok((i, lines)) = rx.recv() else { break };
            match lines {
                Some(lines) if i == current => print(out, &lines),
                Some(lines) => waiting[i].extend(lines),
                None => ended[i] = true,
            }
            while current < n && ended[current] {
                current += 1;
                if current < n {
                    print(out, &[header(current)]);
                    print(out, &std::mem::take(&mut waiting[current]));
                }
            }
        }
        runner.join().ok()
    });
    let mut reports = reports.unwrap_or_default();
    reports.resize_with(n, Report::default);
    reports
}

fn print(out: &mut dyn Write, lines: &[String]) {
    for line in lines.iter().filter(|l| !l.is_empty()) {
        let _ = writeln!(out, "{line}");
    }
}

/// A finished script's lines: `ok …`, or `FAIL …` and its failures.
fn lines(case: &Case) -> Vec<String> {
    if case.failures.is_empty() {
        let blessed = if case.blessed > 0 {
            format!(", {} blessed", case.blessed)
        } else {
            String::new()
        };
        vec![format!(
            "ok   {} ({} screenshot(s){blessed}, {:.2} s)",
            case.file, case.screenshots, case.seconds
        )]
    } else {
        let mut lines = vec![format!("FAIL {}", case.file)];
        // A failure of several lines (every broken script of the workspace) keeps its indent.
        lines.extend(
            crate::testrun::shown(&case.failures)
                .iter()
                .map(|l| format!("     {l}")),
        );
        lines
    }
}
