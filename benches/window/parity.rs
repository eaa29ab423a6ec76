//! relief against the course's C++ program (`-- --anchor DIR`), on the same static frame.
//!
//! The machine's speed drifts by a fifth from one second to the next (it is shared), more
//! than the difference to measure, so the two programs do not run one after the other: both
//! run at once, each on an Xvfb of its own (900×600, so that neither window is covered), and
//! take turns of [`TURN`]: the one whose turn it is runs, the other is stopped (SIGSTOP, all
//! its threads), so each turn has both cores to itself. [`ROUNDS`] rounds of one turn each,
//! which goes first alternating, and two pairs per state with the Xvfbs swapped. A frame
//! counts for its turn if it ended inside the turn and took less than half of one (the
//! frame that spans a stop is the stop). Each round's ratio is the median frame of relief's
//! turn over the anchor's, the two a few hundred milliseconds apart; the result is the
//! median of the rounds' ratios, with their quartiles. A screenshot of each program per
//! state shows that both drew the same state.

use super::xvfb::Xvfb;
use super::{differing, mean, median, screenshot, start, Program, Running, STATES};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const TURN: Duration = Duration::from_millis(250);
const ROUNDS: usize = 20;
/// Frames of the first second after the state is reached are dropped (shader JIT, the
/// baked variant going live, first allocations).
const SETTLE: Duration = Duration::from_millis(1500);

/// SIGSTOP or SIGCONT to a process, by kill(1): the bench needs no unsafe code.
fn signal(r: &Running, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &r.child.id().to_string()])
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "kill {sig} failed");
}

/// One turn: whose it was, and when it began and ended.
struct Turn {
    program: Program,
    from: Instant,
    to: Instant,
}

/// The median frame of each turn of `r`, in order; `turns` are that program's own.
fn turn_medians(frames: &[(Duration, f64)], started: Instant, turns: &[&Turn]) -> Vec<f64> {
    turns
        .iter()
        .map(|t| {
            let (from, to) = (t.from - started, t.to - started);
            let inside: Vec<f64> = frames
                .iter()
                .filter(|(end, ms)| {
                    *end > from && *end <= to && *ms < TURN.as_secs_f64() * 1e3 / 2.0
                })
                .map(|(_, ms)| *ms)
                .collect();
            assert!(
                inside.len() >= 5,
                "only {} frames in a turn of {:?}",
                inside.len(),
                TURN
            );
            median(&inside)
        })
        .collect()
}

/// One pair: relief on `xr`, the anchor on `xa`, in `state`; the two programs' frames of
/// every turn, and each round's ratio.
fn pair(
    xr: &Xvfb,
    xa: &Xvfb,
    n: usize,
    pair: usize,
    anchor: &Path,
    shots: &Path,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let state = &STATES[n];
    let relief = start(
        xr,
        Program::Relief,
        state,
        None,
        &format!("parity{n}-{pair}-relief"),
    );
    let theirs = start(
        xa,
        Program::Anchor,
        state,
        Some(anchor),
        &format!("parity{n}-{pair}-anchor"),
    );
    std::thread::sleep(SETTLE);
    screenshot(
        &xr.display,
        &relief.id,
        &shots.join(format!("state{n}-relief-{pair}.png")),
    );
    screenshot(
        &xa.display,
        &theirs.id,
        &shots.join(format!("state{n}-anchor-{pair}.png")),
    );
    let mut turns = Vec::new();
    for round in 0..ROUNDS {
        let order = if round % 2 == 0 {
            [Program::Relief, Program::Anchor]
        } else {
            [Program::Anchor, Program::Relief]
        };
        for p in order {
            let (go, wait) = match p {
                Program::Relief => (&relief, &theirs),
                Program::Anchor => (&theirs, &relief),
            };
            signal(wait, "-STOP");
            signal(go, "-CONT");
            let from = Instant::now();
            std::thread::sleep(TURN);
            turns.push(Turn {
                program: p,
                from,
                to: Instant::now(),
            });
        }
    }
    signal(&relief, "-CONT");
    signal(&theirs, "-CONT");
    let until = turns.last().unwrap().to;
    let mut medians = [Vec::new(), Vec::new()];
    for (i, (r, x)) in [(relief, xr), (theirs, xa)].into_iter().enumerate() {
        let started = r.started;
        let program = [Program::Relief, Program::Anchor][i];
        let frames = r.finish(x, Duration::ZERO, until - started);
        let own: Vec<&Turn> = turns.iter().filter(|t| t.program == program).collect();
        medians[i] = turn_medians(&frames, started, &own);
    }
    let [ours, anchors] = medians;
    let ratios = ours.iter().zip(&anchors).map(|(a, b)| a / b).collect();
    (ours, anchors, ratios)
}

/// The first and third quartiles.
fn quartiles(v: &[f64]) -> (f64, f64) {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    (v[v.len() / 4], v[3 * v.len() / 4])
}

pub fn run(x: &Xvfb, anchor: &Path, shots: &Path) {
    let other = Xvfb::start_screen("900x600");
    let mut lines = Vec::new();
    for (n, state) in STATES.iter().enumerate() {
        let (mut ours, mut theirs, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for p in 0..2 {
            let (xr, xa) = if p == 0 { (x, &other) } else { (&other, x) };
            let (o, t, r) = pair(xr, xa, n, p, anchor, shots);
            eprintln!(
                "  {:<30} pair {p}: relief {:.2} ms, anchor {:.2} ms (turn medians' medians), rounds' ratio {:.3}",
                state.name,
                median(&o),
                median(&t),
                median(&r)
            );
            ours.extend(o);
            theirs.extend(t);
            ratios.extend(r);
        }
        let (q1, q3) = quartiles(&ratios);
        let same = differing(
            &shots.join(format!("state{n}-relief-0.png")),
            &shots.join(format!("state{n}-anchor-0.png")),
        );
        lines.push(format!(
            "{:<30} relief {:6.2} ms/frame, anchor {:6.2} (medians of {} turns each, {:.2} / {:.2} mean) | \
             ratio relief/anchor {:.3} (the rounds' median; quartiles {:.3}-{:.3}) | screenshots differ in {:.1}% of pixels",
            state.name,
            median(&ours),
            median(&theirs),
            ours.len(),
            mean(&ours),
            mean(&theirs),
            median(&ratios),
            q1,
            q3,
            same * 100.0
        ));
    }
    println!(
        "window frame time against the course's program, 900x600 on two Xvfbs, GALLIUM_HUD frametime; \
         turns of {} ms, {ROUNDS} rounds x 2 pairs per state:",
        TURN.as_millis()
    );
    for l in lines {
        println!("{l}");
    }
    println!("screenshots: {}", shots.display());
}
