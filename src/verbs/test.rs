//! `relief test`: runs test scripts through the [`crate::testrun`] runner, prints a line per
//! script and the summary, and writes JUnit XML and an HTML report when asked. Given several
//! workspaces (`--root A --root B`), it runs the same tests against each: the shaders,
//! scripts and textures come from the workspace, the goldens from beside the tests
//! (grading, README "Grading").

use super::{failed, usage, Failure};
use crate::testrun;
use std::io::Write;
use std::path::{Path, PathBuf};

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
}

/// A workspace's short name: its folder's name (for output lines, files and the report).
fn name_of(root: &Path) -> String {
    root.canonicalize()
        .ok()
        .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| crate::paths::shown(root))
}

pub fn test(options: &TestOptions, out: &mut dyn Write) -> Result<(), Failure> {
    let first = options
        .roots
        .first()
        .ok_or_else(|| usage("test: no workspace"))?;
    let paths = if options.paths.is_empty() {
        let default = first.join("tests").join("scenes");
        if !default.is_dir() {
            return Err(usage(format!(
                "test: give test scripts or folders (there is no {})",
                default.display()
            )));
        }
        vec![default]
    } else {
        options.paths.clone()
    };
    // Bad --grades files fail before anything runs.
    for path in &options.grades {
        testrun::grades::Format::of(path).map_err(usage)?;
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
    let mut scripts = testrun::collect(&paths).map_err(usage)?;
    if let Some(shard) = options.shard {
        let all = scripts.len();
        scripts = shard.pick(&scripts);
        let _ = writeln!(out, "shard {shard}: {} of {all} script(s)", scripts.len());
    }
    let grading = options.roots.len() > 1;
    let mut graded = Vec::new();
    for root in &options.roots {
        let name = name_of(root);
        if grading {
            let _ = writeln!(out, "workspace {}", crate::paths::shown(root));
        }
        let mut opts = testrun::Options {
            bless: options.bless,
            ..testrun::Options::new(root)
        };
        if grading {
            // Each workspace's failure images apart from the others'.
            opts.out_dir = opts.out_dir.join(&name);
        }
        let report = run(&scripts, &opts, out).map_err(usage)?;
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
                .map_err(|e| usage(format!("--junit {}: {e}", path.display())))?;
        }
        graded.push((name, report));
    }
    let grades = testrun::grades::grade(&graded);
    if let Some(dir) = &options.report {
        match graded.as_slice() {
            [(_, one)] => testrun::write_report(dir, one),
            many => testrun::write_grades(dir, many, &grades),
        }
        .map_err(usage)?;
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
        testrun::grades::write(path, &grades, grading).map_err(usage)?;
    }
    if let Some(summary) =
        std::env::var_os("GITHUB_STEP_SUMMARY").filter(|_| !grades.requirements.is_empty())
    {
        use std::io::Write as _;
        let appended = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&summary)
            .and_then(|mut f| f.write_all(grades.markdown().as_bytes()));
        appended.map_err(|e| {
            usage(format!(
                "GITHUB_STEP_SUMMARY={}: {e}",
                Path::new(&summary).display()
            ))
        })?;
    }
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

/// The scripts against one workspace, a line per script as it finishes.
fn run(
    scripts: &[PathBuf],
    opts: &testrun::Options,
    out: &mut dyn Write,
) -> Result<testrun::Report, String> {
    testrun::run(scripts, opts, &mut |case| {
        if case.failures.is_empty() {
            let blessed = if case.blessed > 0 {
                format!(", {} blessed", case.blessed)
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "ok   {} ({} screenshot(s){blessed}, {:.2} s)",
                case.file, case.screenshots, case.seconds
            );
        } else {
            let _ = writeln!(out, "FAIL {}", case.file);
            for f in &case.failures {
                let _ = writeln!(out, "     {f}");
            }
        }
    })
}
