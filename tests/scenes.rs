//! The project's scene tests: tests/scenes/*.rhai, run through `relief test`'s runner (the
//! library behind the verb), one headless context for all. Each script covers a requirement
//! (E1–E12) or a row of the key table with goldens and numeric asserts (probe vs CPU).
//! `RELIEF_BLESS=1 cargo test --test scenes` writes missing or differing goldens.

use relief::testrun::{self, Options};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_scene_script_passes() {
    let scripts = testrun::collect(&[repo().join("tests/scenes")]).unwrap();
    assert!(scripts.len() >= 25, "only {} scene scripts", scripts.len());
    let options = Options {
        root: repo(),
        bless: std::env::var("RELIEF_BLESS").is_ok_and(|v| v == "1"),
    };
    let report = testrun::run(&scripts, &options, &mut |case| {
        let status = if case.failures.is_empty() {
            "ok  "
        } else {
            "FAIL"
        };
        eprintln!(
            "{status} {} ({} screenshots, {:.2} s)",
            case.file, case.screenshots, case.seconds
        );
        for f in &case.failures {
            eprintln!("     {f}");
        }
    })
    .unwrap();
    let failures: Vec<String> = report
        .cases
        .iter()
        .flat_map(|c| c.failures.iter().map(move |f| format!("{}: {f}", c.file)))
        .collect();
    assert!(
        failures.is_empty(),
        "{}\n{}",
        report.summary(),
        failures.join("\n")
    );
    let shots: usize = report.cases.iter().map(|c| c.screenshots).sum();
    assert!(shots >= 40, "only {shots} screenshots compared");
}

/// `.ci/run` runs this suite a second time with `MESA_GL_VERSION_OVERRIDE=4.1FC`, where
/// every GL error after a pass (debug builds check) stands for a Mac failing. That run only
/// has teeth if Mesa honoured the override: the context must be 4.1 and forward-compatible.
#[test]
fn a_forward_compatible_override_gives_that_context() {
    let Some(asked) = std::env::var("MESA_GL_VERSION_OVERRIDE")
        .ok()
        .and_then(|v| v.strip_suffix("FC").map(str::to_string))
    else {
        return; // the ordinary run: nothing was overridden
    };
    let headless = relief::gpu::headless::Headless::new().expect("a headless context");
    let info = headless.gpu.info();
    assert!(
        info.forward_compatible && asked == format!("{}.{}", info.major, info.minor),
        "MESA_GL_VERSION_OVERRIDE={asked}FC was not honoured: {info}, forward-compatible: {}",
        info.forward_compatible
    );
}
