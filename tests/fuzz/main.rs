//! Fuzzing, with proptest and a fixed seed (CI sees the same cases every run): the Rhai → GLSL
//! translator (`Script::load`/`ScriptSet::load`: compile, sandboxed run, translation) and the
//! shader preprocessor (includes, defines, the driver-log parser and its line map).
//!
//! Properties, for every case: no panic; bounded work, counted rather than timed (no Rhai
//! call of a loaded script used more than [`MAX_OPERATIONS`], no surface's GLSL with its
//! calls inlined over [`MAX_INLINED_BYTES`], measured on the text too, no assembled shader
//! over [`shader_pp::MAX_LINES`] lines), with a watchdog that aborts the run as a hang,
//! naming the case, if one has not returned after [`HANG`]; an error is one
//! line that starts with `file:line:col: error: ` (scripts) or `file:line: ` (includes); a
//! script that loads translates to GLSL the driver compiles; an assembled shader maps every
//! line back to the line it came from. Valid scripts still load, and reformatting them
//! (blanks, comments) changes neither their GLSL nor their values.
//!
//! `cargo test --test fuzz -- --nocapture` prints each property's case count and time.
//! This file holds the runner; the inputs and the properties are its modules, and so is the
//! timeline fuzzer (timeline.rs).
//!
//! A binary of its own, not a module of tests/it/: its watchdogs end the whole process on a
//! hang (`abort`, and `exit` for the timelines), which would take every test running beside
//! them down unreported, and a hang's bound is meant for the fuzz cases' own work, not for
//! theirs slowed by the GL suites on the same cores.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use relief::gpu::headless::Headless;
use relief::gpu::program::StageSource;
use relief::gpu::{Program, Stage};
use relief::script::translate::MAX_INLINED_BYTES;
use relief::script::{Script, ScriptError, ScriptSet, MAX_OPERATIONS};
use relief::shader_pp::{self, Assembled, Columns, Loader, PpError};
use std::collections::HashMap;
use std::fmt::Debug;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

mod boundary;
mod grammar;
mod preprocessor;
mod script_props;
mod timeline;
mod typed;

use grammar::*;
use typed::*;

/// A case still running after this is a hang: the watchdog aborts the whole run. Generous
/// (the slowest case takes well under a second): it is there for hangs, not for speed, which
/// the properties bound by counting work instead.
const HANG: Duration = Duration::from_secs(60);

const SURFACES: &str = include_str!("../../scripts/surfaces.rhai");
const CORPUS: &str = include_str!("../scripts/corpus.rhai");

// ---------------------------------------------------------------------------------------
// The runner: a fixed ChaCha seed per property, no failure files, a watchdog for hangs.

/// The case being run, for the watchdog: (started, property, description).
type Current = Arc<Mutex<Option<(Instant, String)>>>;

fn watchdog(name: &'static str, current: Current, done: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        while !done.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(200));
            if let Ok(c) = current.lock() {
                if let Some((t, case)) = c.as_ref() {
                    if t.elapsed() > HANG {
                        eprintln!(
                            "fuzz: {name}: a case has run for {:?}, a hang; its input:\n{case}",
                            t.elapsed()
                        );
                        std::process::abort();
                    }
                }
            }
        }
    });
}

/// Runs `f` on a thread with the stack of a main thread (8 MiB), where relief loads scripts
/// and shaders, rather than a test thread's 2 MiB: the deepest inputs the sandbox admits
/// fit the former (and are fuzzed), not always the latter in a debug build.
fn on_main_sized_stack(f: impl FnOnce() + Send) {
    std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .stack_size(8 << 20)
            .spawn_scoped(scope, f)
            .unwrap();
        if let Err(panic) = worker.join() {
            std::panic::resume_unwind(panic);
        }
    });
}

/// Runs `cases` cases of `strategy` through `test`, deterministically.
fn fuzz<S>(
    name: &'static str,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S: Strategy,
    S::Value: Debug,
{
    let mut seed = *b"relief fuzz: same cases each run";
    for (i, b) in name.bytes().enumerate() {
        seed[i % 32] = seed[i % 32].wrapping_mul(31).wrapping_add(b);
    }
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 512,
        max_shrink_time: 60_000,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed));
    let current: Current = Arc::default();
    let done = Arc::new(AtomicBool::new(false));
    watchdog(name, current.clone(), done.clone());
    let ran = AtomicUsize::new(0);
    let slowest = Mutex::new(Duration::ZERO);
    let started = Instant::now();
    let result = runner.run(&strategy, |value| {
        let mut case = format!("{value:?}");
        if case.len() > 4000 {
            let mut end = 4000;
            while !case.is_char_boundary(end) {
                end -= 1;
            }
            case.truncate(end);
            case.push('…');
        }
        if let Ok(mut c) = current.lock() {
            *c = Some((Instant::now(), case));
        }
        let t = Instant::now();
        let outcome = test(value);
        let took = t.elapsed();
        ran.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut s) = slowest.lock() {
            *s = (*s).max(took);
        }
        outcome
    });
    done.store(true, Ordering::Relaxed);
    eprintln!(
        "fuzz: {name}: {} cases in {:.2} s (slowest {:.1} ms)",
        ran.load(Ordering::Relaxed),
        started.elapsed().as_secs_f64(),
        slowest.lock().map(|s| s.as_secs_f64() * 1e3).unwrap_or(0.0)
    );
    if let Err(e) = result {
        panic!("fuzz: {name}: {e}");
    }
}
