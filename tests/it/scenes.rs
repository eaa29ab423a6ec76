//! The project's scene tests: tests/scenes/*.rhai, run through `relief test`'s runner (the
//! library behind the verb), in two shards side by side, each on a headless context. Each script covers a requirement
//! (E1–E12) or a row of the key table with goldens and numeric asserts (probe vs CPU).
//! `RELIEF_BLESS=1 cargo test --test it scenes::` writes missing or differing goldens.

use relief::testrun::{self, Options, Shard};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The scripts are run in this many shards side by side, each on a context of its own, as
/// `relief test --shard K/N` runs them on a CI matrix (a script is mostly shader compiles
/// and draws that keep one core busy).
const SHARDS: usize = 2;

#[test]
fn every_scene_script_passes() {
    let scripts = testrun::collect(&[repo().join("tests/scenes")]).unwrap();
    assert!(scripts.len() >= 25, "only {} scene scripts", scripts.len());
    let options = Options {
        bless: std::env::var("RELIEF_BLESS").is_ok_and(|v| v == "1"),
        ..Options::new(repo())
    };
    let reports: Vec<testrun::Report> = std::thread::scope(|scope| {
        let shards: Vec<_> = (1..=SHARDS)
            .map(|index| {
                let part = Shard {
                    index,
                    count: SHARDS,
                }
                .pick(&scripts);
                let options = &options;
                scope.spawn(move || testrun::run(&part, options, &mut print).unwrap())
            })
            .collect();
        shards.into_iter().map(|s| s.join().unwrap()).collect()
    });
    let cases: Vec<&testrun::Case> = reports.iter().flat_map(|r| &r.cases).collect();
    assert_eq!(cases.len(), scripts.len(), "every script ran once");
    let failures: Vec<String> = cases
        .iter()
        .flat_map(|c| c.failures.iter().map(move |f| format!("{}: {f}", c.file)))
        .collect();
    assert!(
        failures.is_empty(),
        "{}\n{}",
        reports
            .iter()
            .map(|r| r.summary())
            .collect::<Vec<_>>()
            .join("\n"),
        failures.join("\n")
    );
    let shots: usize = cases.iter().map(|c| c.screenshots).sum();
    assert!(shots >= 40, "only {shots} screenshots compared");
}

fn print(case: &testrun::Case) {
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
