//! `relief test`: runs test scripts through the [`crate::testrun`] runner, prints a line per
//! script and the summary, and writes JUnit XML when asked.

use super::{failed, usage, Failure};
use crate::testrun;
use std::io::Write;
use std::path::PathBuf;

pub struct TestOptions {
    /// The workspace folder.
    pub root: PathBuf,
    /// Test scripts or folders of them; none: the workspace's tests/scenes.
    pub paths: Vec<PathBuf>,
    /// Write missing or differing goldens instead of failing.
    pub bless: bool,
    /// Also write the results as JUnit XML to this file.
    pub junit: Option<PathBuf>,
    /// Run only this slice of the scripts (`--shard K/N`).
    pub shard: Option<testrun::Shard>,
    /// Also write an HTML report into this folder.
    pub report: Option<PathBuf>,
}

pub fn test(options: &TestOptions, out: &mut dyn Write) -> Result<(), Failure> {
    let root = &options.root;
    let paths = if options.paths.is_empty() {
        let default = root.join("tests").join("scenes");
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
    let mut scripts = testrun::collect(&paths).map_err(usage)?;
    if let Some(shard) = options.shard {
        let all = scripts.len();
        scripts = shard.pick(&scripts);
        let _ = writeln!(out, "shard {shard}: {} of {all} script(s)", scripts.len());
    }
    let opts = testrun::Options {
        bless: options.bless,
        ..testrun::Options::new(root)
    };
    let report = testrun::run(&scripts, &opts, &mut |case| {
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
    .map_err(usage)?;
    let report = testrun::Report {
        shard: options.shard,
        ..report
    };
    if let Some(dir) = &options.report {
        testrun::write_report(dir, &report).map_err(usage)?;
    }
    if let Some(path) = &options.junit {
        std::fs::write(path, testrun::junit(&report))
            .map_err(|e| usage(format!("--junit {}: {e}", path.display())))?;
    }
    let _ = writeln!(out, "{}", report.summary());
    if report.failed() > 0 {
        return Err(failed(""));
    }
    Ok(())
}
