//! `cargo bench --bench window --features bench -- --hitch`: what a save costs the running window, with the
//! save building in the background (the default), on the window's thread
//! (`RELIEF_BUILD=inline`, the path before background builds), and in the background with
//! the window's frames unpaced (`RELIEF_PACE=off`: drawn as fast as the driver allows rather
//! than once per display refresh), in runs alternated in one bench. `relief` on the bench's
//! Xvfb, in a fresh workspace (`relief init`), redraws the default scene without pause (a
//! timeline that only waits) while `shaders/surface.frag` is saved 13 times per run, 1.5 s
//! apart, each with a constant of a new value (Mesa's disk cache has never seen the source)
//! and the surface's tint turned on or off.
//!
//! The first two paths also run at rest (no timeline), where only save → picture is
//! measured, once with new sources and once with two sources saved in turn (the disk cache
//! warm). Printed per path: the median swap-to-swap frame (GALLIUM_HUD), the longest frame
//! within a second of each save divided by that median, the same for seconds with no save in
//! them (each redrawing run goes on as long again without saves), the first over the second
//! (1: a save the window does not feel), the cores the whole process keeps busy in the
//! seconds with no save (its CPU time from /proc over the wall time), and save → new picture:
//! from the rename to the first time one pixel of the surface, read from the X server every
//! millisecond or so, shows the new tint. `-- --hitch --redrawing` runs only the redrawing
//! paths, `-- --hitch --rest` only those at rest.
//!
//! With `--anchor DIR` too, each round also runs the course's C++ program redrawing its
//! start-up frame (the default scene's state, unpaced) for as long as a redrawing run, with
//! no save: the same statistic over its seconds is the floor an unpaced GL program has on
//! this machine.

use super::rig::{busy_cores, frames_between, init, quit, relief_env};
use super::xvfb::Xvfb;
use super::{find_window, median, start, Program, STATES};
use std::path::Path;
use std::time::{Duration, Instant};
use x11rb::connection::Connection;
use x11rb::protocol::xproto::{ConnectionExt, ImageFormat};

const SAVES: usize = 13;
const APART: Duration = Duration::from_millis(1500);
const ROUNDS: usize = 2;
/// Start-up's own work (the baked variant after 30 frames, first-use decoding) is done
/// before the first save.
const SETTLE: Duration = Duration::from_millis(5000);
/// Inside the default scene's surface in a 900×600 window.
const PROBE: (i16, i16) = (450, 450);

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    Redrawing,
    Rest,
    Repeated,
}

#[derive(Default)]
struct Figures {
    median_frames: Vec<f64>,
    ratios: Vec<f64>,
    /// The same statistic for windows of a second with no save in them, in the same runs:
    /// the frame times' own spread, which a save's hitch is set against.
    quiet: Vec<f64>,
    latencies: Vec<f64>,
    missed: usize,
    /// Seconds with no frame in the dump, left out.
    lost: usize,
    /// Cores kept busy by the whole process in the span with no save (CPU time over wall
    /// time, from /proc).
    cores: Vec<f64>,
}

/// One path a save can take: how relief is started, and for which modes.
struct Route {
    name: &'static str,
    env: &'static [(&'static str, &'static str)],
    /// Only for a window redrawing without pause (pacing changes nothing at rest).
    redrawing_only: bool,
}

const ROUTES: [Route; 3] = [
    Route {
        name: "background (default)",
        env: &[],
        redrawing_only: false,
    },
    Route {
        name: "window's thread (RELIEF_BUILD=inline)",
        env: &[("RELIEF_BUILD", "inline")],
        redrawing_only: false,
    },
    Route {
        name: "background, frames unpaced (RELIEF_PACE=off)",
        env: &[("RELIEF_PACE", "off")],
        redrawing_only: true,
    },
];
/// The unpaced route, which the course's program (unpaced too) is set against.
const UNPACED: usize = 2;

pub fn run(x: &Xvfb, anchor: Option<&Path>) {
    // The window reads RELIEF_BUILD only in a build with the bench feature (the relief this
    // bench runs is built with the bench's own features).
    if !cfg!(feature = "bench") {
        eprintln!("--hitch compares with RELIEF_BUILD=inline: run it with --features bench");
        std::process::exit(2);
    }
    // Each path redrawing without pause; at rest (no timeline: the window draws when
    // something changes, as while a student edits); at rest with two sources saved in turn,
    // which Mesa's disk cache knows after the first two saves. `--redrawing`: only the runs
    // that redraw without pause (the hitch); `--rest`: only those at rest (save → picture).
    let only_redrawing = std::env::args().any(|a| a == "--redrawing");
    let only_rest = std::env::args().any(|a| a == "--rest");
    let modes = [Mode::Redrawing, Mode::Rest, Mode::Repeated];
    let mut figures: Vec<Vec<Figures>> = modes
        .iter()
        .map(|_| ROUTES.iter().map(|_| Figures::default()).collect())
        .collect();
    let mut course = Figures::default();
    for round in 0..ROUNDS {
        if let (Some(exe), false) = (anchor, only_rest) {
            anchor_quiet(x, exe, &mut course);
        }
        for (m, &mode) in modes.iter().enumerate() {
            if (only_redrawing && mode != Mode::Redrawing) || (only_rest && mode == Mode::Redrawing)
            {
                continue;
            }
            // The paths' order turns round from one round to the next.
            let mut order: Vec<usize> = (0..ROUTES.len()).collect();
            if round % 2 == 1 {
                order.reverse();
            }
            for p in order {
                if ROUTES[p].redrawing_only && mode != Mode::Redrawing {
                    continue;
                }
                one_run(x, ROUTES[p].env, mode, &mut figures[m][p]);
            }
        }
    }
    println!("save hitch and save → picture, default scene, 900x600 window on Xvfb, {ROUNDS} runs of {SAVES} saves per path, alternated:");
    if !course.quiet.is_empty() {
        println!(
            "  the course's program (--anchor), no save, unpaced: median frame {:.1} ms, {:.2} cores busy; longest frame within 1 s / median: median {:.2}, worst {:.1}; \
             relief's unpaced seconds with no save over it: {:.2}, a save over it: {:.2}",
            median(&course.median_frames),
            median(&course.cores),
            median(&course.quiet),
            course.quiet.iter().cloned().fold(0.0, f64::max),
            median(&figures[0][UNPACED].quiet) / median(&course.quiet),
            median(&figures[0][UNPACED].ratios) / median(&course.quiet),
        );
    }
    let labels = ["redrawing", "at rest", "at rest, repeated sources"];
    for (m, label) in labels.iter().enumerate() {
        for (path, p) in ROUTES.iter().zip(&figures[m]) {
            if p.latencies.len() + p.missed == 0 {
                continue;
            }
            let lat_max = p.latencies.iter().cloned().fold(0.0, f64::max);
            let frames = if modes[m] == Mode::Redrawing {
                format!(
                    "median frame {:.1} ms, {:.2} cores busy with no save; longest frame within 1 s of a save / median: median {:.2}, worst {:.1}; \
                     within 1 s with no save: median {:.2}; save / no save {:.2}; ",
                    median(&p.median_frames),
                    median(&p.cores),
                    median(&p.ratios),
                    p.ratios.iter().cloned().fold(0.0, f64::max),
                    median(&p.quiet),
                    median(&p.ratios) / median(&p.quiet),
                ) + &if p.lost > 0 {
                    format!("{} seconds with no frame in the dump left out; ", p.lost)
                } else {
                    String::new()
                }
            } else {
                String::new()
            };
            println!(
                "  {label}, {}: {frames}save → picture median {:.0} ms, max {:.0} ms ({} of {} saves seen)",
                path.name,
                median(&p.latencies),
                lat_max,
                p.latencies.len(),
                p.latencies.len() + p.missed,
            );
        }
    }
}

/// The course's program with no save, for as long as a redrawing run of relief: its median
/// frame and, for each second starting [`APART`] apart, the longest frame over that median.
fn anchor_quiet(x: &Xvfb, exe: &Path, out: &mut Figures) {
    let r = start(x, Program::Anchor, &STATES[0], Some(exe), "hitch-anchor");
    let from = r.ready + SETTLE;
    let span = APART * 2 * SAVES as u32;
    std::thread::sleep(SETTLE);
    out.cores.push(busy_cores(r.child.id(), span));
    let all = r.finish(x, from, from + span);
    assert!(
        all.len() >= 100,
        "only {} frames of the course's program",
        all.len()
    );
    let frames: Vec<f64> = all.iter().map(|(_, f)| *f).collect();
    let mid = median(&frames);
    out.median_frames.push(mid);
    let starts = (0..2 * SAVES as u32).map(|k| from + APART * k);
    seconds(&all, mid, starts, &mut out.quiet, &mut out.lost);
}

/// For each second from `starts`, its longest frame of `all` over `mid`, into `ratios`. A
/// second in which no frame of the dump falls (a context made later truncates it, see
/// `frames_ending`) is counted in `lost` and left out, rather than counted as a hitch of 0.
fn seconds(
    all: &[(Duration, f64)],
    mid: f64,
    starts: impl Iterator<Item = Duration>,
    ratios: &mut Vec<f64>,
    lost: &mut usize,
) {
    for from in starts {
        let worst = all
            .iter()
            .filter(|(t, _)| *t >= from && *t < from + Duration::from_secs(1))
            .map(|(_, f)| *f)
            .reduce(f64::max);
        match worst {
            Some(w) => ratios.push(w / mid),
            None => *lost += 1,
        }
    }
}

fn one_run(x: &Xvfb, env: &[(&str, &str)], mode: Mode, out: &mut Figures) {
    let rest = mode != Mode::Redrawing;
    let root = std::env::temp_dir().join(format!("relief-hitch-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    init(&["init"], &root);
    let frag = root.join("shaders/surface.frag");
    let original = std::fs::read_to_string(&frag).unwrap();
    let dump = root.join("hud");
    let started = Instant::now();
    let mut child = relief_env(x, &root, &dump, !rest, env);
    let id = find_window(&x.display, "^relief", &mut child);
    let window: u32 = id.trim().parse().expect("a window id");
    let (conn, _) = x11rb::connect(Some(&x.display)).expect("connect to the bench's Xvfb");
    std::thread::sleep(SETTLE);
    let from = started.elapsed();
    let mut nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos() as u64;
    let mut saved = Vec::new();
    for n in 0..SAVES {
        let tinted = n % 2 == 0;
        nonce += 1;
        let constant = match mode {
            Mode::Repeated => n as u64 % 2,
            _ => nonce % 1_000_000,
        };
        let text = tint(&original, tinted, constant);
        let tmp = root.join("surface.frag.tmp");
        std::fs::write(&tmp, text).unwrap();
        let at = Instant::now();
        std::fs::rename(&tmp, &frag).unwrap();
        saved.push(at.duration_since(started));
        // Poll the pixel until it shows the new tint, or give up before the next save.
        let mut seen = None;
        while at.elapsed() < APART {
            if let Some(rgb) = pixel(&conn, window) {
                if is_tinted(rgb) == tinted {
                    seen = Some(at.elapsed());
                    break;
                }
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        match seen {
            Some(t) => out.latencies.push(t.as_secs_f64() * 1e3),
            None => out.missed += 1,
        }
        std::thread::sleep(APART.saturating_sub(at.elapsed()));
    }
    // As long again with no save: the seconds the saves' seconds are set against.
    let quiet_from = started.elapsed();
    if !rest {
        out.cores.push(busy_cores(child.id(), APART * SAVES as u32));
    }
    let until = started.elapsed();
    let last = quit(x, &id, &mut child).duration_since(started);
    if rest {
        let _ = std::fs::remove_dir_all(&root);
        return;
    }
    let all = frames_between(&dump, last, from, until);
    assert!(all.len() >= 100, "only {} frames", all.len());
    // The steady frames: those more than a second after every save.
    let steady: Vec<f64> = all
        .iter()
        .filter(|(t, _)| {
            !saved
                .iter()
                .any(|s| *t >= *s && *t < *s + Duration::from_secs(1))
        })
        .map(|(_, f)| *f)
        .collect();
    let mid = median(&steady);
    out.median_frames.push(mid);
    seconds(
        &all,
        mid,
        saved.iter().copied(),
        &mut out.ratios,
        &mut out.lost,
    );
    let quiet = (0..SAVES as u32).map(|k| quiet_from + APART * k);
    seconds(&all, mid, quiet, &mut out.quiet, &mut out.lost);
    let _ = std::fs::remove_dir_all(&root);
}

/// The reference fragment shader with a new constant, half red over the lit colour or not.
fn tint(original: &str, tinted: bool, nonce: u64) -> String {
    let last = original
        .rfind('}')
        .expect("surface.frag ends with main's brace");
    let amount = if tinted { "0.5" } else { "0.0" };
    let with_mix = format!(
        "{}    fragColor = mix(fragColor, vec4(1.0, 0.0, 0.0, 1.0), {amount} + reliefBenchNonce * 0.0);\n}}\n",
        &original[..last]
    );
    with_mix.replacen(
        "void main()",
        &format!("const float reliefBenchNonce = {nonce}.0;\nvoid main()"),
        1,
    )
}

fn is_tinted([r, g, _]: [u8; 3]) -> bool {
    r as i32 - g as i32 > 60
}

fn pixel(conn: &impl Connection, window: u32) -> Option<[u8; 3]> {
    let reply = conn
        .get_image(ImageFormat::Z_PIXMAP, window, PROBE.0, PROBE.1, 1, 1, !0)
        .ok()?
        .reply()
        .ok()?;
    // 24-bit TrueColor: blue, green, red, padding.
    let d = reply.data;
    (d.len() >= 3).then(|| [d[2], d[1], d[0]])
}
