//! `cargo bench --bench window -- --checklist`: the live checklist (F2) in the real window,
//! on the lab's starter with all its checks and on the reference with the same checks. Each
//! is one run of `relief` on the bench's Xvfb, redrawing a static frame as fast as it can (a
//! timeline that only waits, the frames unpaced: `RELIEF_PACE=off`), the panel shown (F2)
//! from its first result on:
//! - idle: the window with the panel up to date and no run going;
//! - checking: saves of `shaders/surface.frag` back to back, each as soon as the checklist
//!   of the one before is up to date. Each save declares a constant with a new value, so
//!   Mesa's disk cache has never seen the source (a user's edit is new too): in the given
//!   code, which every requirement's text holds, or (a second starter run) inside E9's
//!   part, as a student's edits go, which only E9's text holds.
//!
//! The reference runs a third time with the window at rest (no timeline: it draws when
//! something changes), the usual state while a student edits.
//!
//! Printed: the latency of each save (the file written → relief logging the checklist up to
//! date), and the window's swap-to-swap median in both spans, with their ratio. Frame times
//! come from GALLIUM_HUD's dump, as in the rest of this bench.

use super::rig::{frames, init, quit, relief_env, Saves};
use super::xvfb::Xvfb;
use super::{find_window, median, xdotool};
use std::io::BufRead;
use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

const SAVES: usize = 6;
const IDLE: Duration = Duration::from_secs(6);
const SETTLE: Duration = Duration::from_millis(1500);

/// What one workspace measured.
struct Measured {
    opened: f64,
    latencies: Vec<f64>,
    idle_ms: f64,
    checking_ms: f64,
}

pub fn run(x: &Xvfb) {
    println!("live checklist, 12 checks, 900x600 window on Xvfb, GALLIUM_HUD frametime:");
    // (name, the starter, the window redrawing, saves inside E9's part)
    let runs = [
        ("starter", true, true, false),
        ("starter, saves in E9's part", true, true, true),
        ("reference", false, true, false),
        ("reference, window at rest", false, false, false),
    ];
    for (name, starter, redraw, part) in runs {
        let m = workspace(x, starter, redraw, part);
        let list: Vec<String> = m.latencies.iter().map(|s| format!("{s:.2}")).collect();
        println!(
            "  {name:<9} F2 -> first checklist {:.2} s; save -> up to date: median {:.2} s, max {:.2} s ({} saves: {})",
            m.opened,
            median(&m.latencies),
            m.latencies.iter().cloned().fold(0.0, f64::max),
            m.latencies.len(),
            list.join(" ")
        );
        if redraw {
            println!(
                "  {name:<9} window swap to swap (panel shown): idle {:.2} ms, while checking {:.2} ms, ratio {:.2}",
                m.idle_ms,
                m.checking_ms,
                m.checking_ms / m.idle_ms
            );
        }
    }
}

/// One workspace's run; `redraw`: a timeline keeps the window drawing (else it draws only
/// when something changes, as when a user edits with the scene at rest, and no frame time is
/// measured).
fn workspace(x: &Xvfb, starter: bool, redraw: bool, part: bool) -> Measured {
    let root = std::env::temp_dir().join(format!("relief-checklist-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    // The reference gets the lab's checks from a starter beside it.
    init(&["init", "--lab", "tp6"], &root.join("starter"));
    let ws = if starter {
        root.join("starter")
    } else {
        init(&["init"], &root.join("reference"));
        let from = root.join("starter/checks");
        copy_dir(&from, &root.join("reference/checks"));
        root.join("reference")
    };
    let mut saves = if part {
        Saves::in_part(&ws)
    } else {
        Saves::of(&ws)
    };
    let dump = root.join("hud");
    let started = Instant::now();
    let mut child = relief_env(x, &ws, &dump, redraw, &[("RELIEF_PACE", "off")]);
    // The checklist's log lines, as they come.
    let (tx, results) = mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            if line.contains("checklist:") {
                let _ = tx.send(Instant::now());
            }
        }
    });
    let wait = |what: &str| {
        results
            .recv_timeout(Duration::from_secs(120))
            .unwrap_or_else(|_| panic!("no checklist result in 120 s ({what})"))
    };
    let id = find_window(&x.display, "^relief", &mut child);
    std::thread::sleep(SETTLE);
    xdotool(&x.display, &["windowfocus", "--sync", &id]);
    let pressed = Instant::now();
    xdotool(&x.display, &["key", "F2"]);
    let opened = wait("F2").duration_since(pressed).as_secs_f64();
    std::thread::sleep(SETTLE);
    let idle_from = started.elapsed();
    std::thread::sleep(IDLE);
    let checking_from = started.elapsed();
    let mut latencies = Vec::new();
    for _ in 0..SAVES {
        let saved = saves.save();
        latencies.push(wait("a save").duration_since(saved).as_secs_f64());
    }
    let until = started.elapsed();
    let last = quit(x, &id, &mut child).duration_since(started);
    let (idle, checking) = match redraw {
        true => (
            frames(&dump, last, idle_from, checking_from),
            frames(&dump, last, checking_from, until),
        ),
        false => (vec![f64::NAN], vec![f64::NAN]),
    };
    assert!(idle.len() >= 20 || !redraw, "too few idle frames");
    assert!(
        checking.len() >= 20 || !redraw,
        "too few frames while checking"
    );
    let _ = std::fs::remove_dir_all(&root);
    Measured {
        opened,
        latencies,
        idle_ms: median(&idle),
        checking_ms: median(&checking),
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}
