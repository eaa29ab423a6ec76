//! Timeline fuzzing: grammar-built timeline scripts (waits, at, tweens, camera paths,
//! captions, screenshots, closures that schedule closures, extreme numbers) played through
//! `relief record` (a few frames) and `relief test`, in process, with fixed seeds.
//!
//! Every case must: not panic; end (the work is bounded by the timeline's one-hour limit,
//! the 10,000 events per instant and the operation limit; a 120 s watchdog only catches a
//! hang); report each problem as one line naming the script; and give the same frames and
//! the same test lines when played twice.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use relief::verbs::{self, RecordOptions, SceneOptions, TestOptions};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

fn time() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("0.05".to_string()),
        Just("0.1".to_string()),
        Just("0.25".to_string()),
        Just("1e-20".to_string()),
        Just("1e-9".to_string()),
        Just("2".to_string()),
        Just("3599.9".to_string()),
        Just("3600".to_string()),
        Just("3601".to_string()),
        Just("1e300".to_string()),
        Just("-1".to_string()),
        Just("(0.0 / 0.0)".to_string()),
        (0u32..40).prop_map(|n| format!("{}", n as f64 / 20.0)),
    ]
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("1".to_string()),
        Just("-1.5".to_string()),
        Just("2.5".to_string()),
        Just("1e30".to_string()),
        Just("-1e300".to_string()),
        Just("(1.0 / 0.0)".to_string()),
        (-20i32..20).prop_map(|n| format!("{}", n as f64 / 4.0)),
    ]
}

fn key() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "f", "g", "s", "t", "c", "x", "i", "k", "PLUS", "SPACE",
    ])
    .prop_map(|k| format!("\"{k}\""))
}

fn easing() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "",
        ", \"linear\"",
        ", \"ease_in_out\"",
        ", \"wobbly\"",
    ])
    .prop_map(str::to_string)
}

/// A call that works both at the top level and inside a closure.
fn call() -> impl Strategy<Value = String> {
    prop_oneof![
        key().prop_map(|k| format!("press({k});")),
        (0u32..9).prop_map(|f| format!("set(\"function\", {f});")),
        value().prop_map(|v| format!("set(\"z_scale\", {v});")),
        (value(), time(), easing())
            .prop_map(|(v, t, e)| format!("tween(\"z_scale\", {v}, {t}{e});")),
        time().prop_map(|t| format!("caption(\"fuzz\", {t});")),
        (0u32..4).prop_map(|n| format!("screenshot(\"s{n}\");")),
        (value(), value(), value())
            .prop_map(|(a, b, c)| format!("camera({a}, 40 + {b}, 10 + {c});")),
    ]
}

/// A closure body: calls, asserts, probes, and closures that schedule closures.
fn body(depth: u32) -> BoxedStrategy<String> {
    let leaf = prop_oneof![
        call(),
        value().prop_map(|v| format!("assert(get(\"z_scale\") > {v}, \"z over {v}\");")),
        Just("let p = probe(32, 24); assert(!p.hit || p.z <= 2.0001, \"clipped\");".to_string()),
    ];
    if depth == 0 {
        return prop::collection::vec(leaf, 0..4)
            .prop_map(|v| v.join(" "))
            .boxed();
    }
    let nested = (time(), body(depth - 1)).prop_map(|(t, b)| format!("at({t}, || {{ {b} }});"));
    prop::collection::vec(prop_oneof![3 => leaf, 1 => nested], 0..4)
        .prop_map(|v| v.join(" "))
        .boxed()
}

fn camera_path() -> impl Strategy<Value = String> {
    prop::collection::vec((time(), value()), 1..4).prop_map(|keys| {
        let keys: Vec<String> = keys
            .iter()
            .map(|(t, th)| format!("#{{t: {t}, theta: {th}, phi: 60, dist: 9}}"))
            .collect();
        format!("camera_path([{}]);", keys.join(", "))
    })
}

fn timeline_script() -> impl Strategy<Value = String> {
    let stmt = prop_oneof![
        3 => call(),
        3 => time().prop_map(|t| format!("wait({t});")),
        3 => (time(), body(2)).prop_map(|(t, b)| format!("at({t}, || {{ {b} }});")),
        1 => camera_path(),
    ];
    prop::collection::vec(stmt, 1..8).prop_map(|v| format!("size(64, 48);\n{}\n", v.join("\n")))
}

/// Every line of a failure names the script (`FILE:L:C: error: …` or `FILE: …`), or is
/// record's closing count of the event errors it printed as they fired.
fn check_lines(script: &str, text: &str) -> Result<(), TestCaseError> {
    for line in text.lines() {
        prop_assert!(
            line.starts_with(&format!("{script}:")) || line.starts_with("record: "),
            "a line that does not name {script}: {line:?}"
        );
    }
    Ok(())
}

/// The files a record wrote (frames and screenshots), by name, with their bytes.
fn frames(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.sort();
    files
        .iter()
        .filter_map(|f| {
            let name = f.file_name()?.to_string_lossy().into_owned();
            Some((name, std::fs::read(f).ok()?))
        })
        .collect()
}

fn play(dir: &Path, source: &str) -> Result<(), TestCaseError> {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    let script = dir.join("case.rhai");
    std::fs::write(&script, source).unwrap();
    let shown = relief::paths::shown(&script);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let record = |out: &str| {
        let result = verbs::record(
            &RecordOptions {
                root: root.clone(),
                script: script.clone(),
                output: dir.join(out),
                fps: 10.0,
                duration: Some(0.3),
                size: None,
                scene: SceneOptions::default(),
            },
            &mut std::io::stderr(),
        );
        (
            result.map_err(|f| (f.code(), f.to_string())),
            frames(&dir.join(out)),
        )
    };
    let (first, a) = record("a");
    let (second, b) = record("b");
    prop_assert_eq!(&first, &second, "two records of one script end alike");
    prop_assert!(a == b, "two records of one script give the same frames");
    if let Err((code, message)) = &first {
        prop_assert!(*code == 1 || *code == 2, "exit code {}", code);
        check_lines(&shown, message)?;
    } else {
        let count = a.iter().filter(|(n, _)| n.starts_with("frame_")).count();
        prop_assert_eq!(count, 4, "0.3 s at 10 fps, both ends: 4 frames");
    }
    let test = || {
        let mut out = Vec::new();
        let result = verbs::test(
            &TestOptions {
                roots: vec![root.clone()],
                paths: vec![script.clone()],
                bless: false,
                junit: None,
                shard: None,
                report: None,
                grades: Vec::new(),
                ..TestOptions::default()
            },
            &mut out,
            &mut std::io::stderr(),
        );
        let text = String::from_utf8_lossy(&out).into_owned();
        // Timings differ from run to run; nothing else may.
        let text: Vec<String> = text
            .lines()
            .map(|l| {
                l.split(", ")
                    .filter(|p| !p.ends_with(" s)"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect();
        (result.map_err(|f| f.code()), text)
    };
    let (r1, t1) = test();
    let (r2, t2) = test();
    prop_assert_eq!(&r1, &r2);
    prop_assert_eq!(&t1, &t2, "two test runs print the same lines");
    let last = t1.last().cloned().unwrap_or_default();
    prop_assert!(last.ends_with(" failed"), "the closing line: {:?}", t1);
    for detail in t1.iter().filter_map(|l| l.strip_prefix("     ")) {
        prop_assert!(!detail.trim().is_empty(), "an empty failure line");
    }
    Ok(())
}

#[test]
fn timelines_never_panic_hang_or_differ_between_runs() {
    let done = Arc::new(AtomicBool::new(false));
    let flag = done.clone();
    std::thread::spawn(move || {
        std::thread::sleep(Duration::from_secs(120));
        if !flag.load(Ordering::SeqCst) {
            eprintln!("fuzz_timeline: a case ran for 120 s: a hang");
            std::process::exit(101);
        }
    });
    let config = Config {
        cases: 48,
        failure_persistence: None,
        max_shrink_iters: 64,
        ..Config::default()
    };
    let seed = *b"relief timeline fuzz, fixed seed";
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed));
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-timeline");
    let result = runner.run(&timeline_script(), |source| play(&dir, &source));
    done.store(true, Ordering::SeqCst);
    if let Err(e) = result {
        panic!("{e}");
    }
}
