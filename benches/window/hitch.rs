//! `cargo bench --bench window -- --hitch`: what a save costs the running window. `relief` on
//! the bench's Xvfb, in a fresh workspace (`relief init`), redraws the default scene without
//! pause (a timeline that only waits) while `shaders/surface.frag` is saved 12 times, 1.5 s
//! apart, each declaring a constant with a new value so Mesa's disk cache has never seen the
//! source. Printed: the median swap-to-swap frame, the longest frame near each save, and
//! their ratio to the median (1 would be a save the window does not feel).

use super::rig::{frames_between, init, quit, relief_in, Saves};
use super::xvfb::Xvfb;
use super::{find_window, median};
use std::time::{Duration, Instant};

const SAVES: usize = 12;
const APART: Duration = Duration::from_millis(1500);
/// Start-up's own work (the fixed-flags variant after 30 frames, first-use decoding) is done
/// before the first save.
const SETTLE: Duration = Duration::from_millis(5000);

pub fn run(x: &Xvfb) {
    let root = std::env::temp_dir().join(format!("relief-hitch-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    init(&["init"], &root);
    let mut saves = Saves::of(&root);
    let dump = root.join("hud");
    let started = Instant::now();
    let mut child = relief_in(x, &root, &dump, true);
    let id = find_window(&x.display, "^relief", &mut child);
    std::thread::sleep(SETTLE);
    let from = started.elapsed();
    let mut saved = Vec::new();
    for _ in 0..SAVES {
        saved.push(saves.save().duration_since(started));
        std::thread::sleep(APART);
    }
    let until = started.elapsed();
    quit(x, &id, &mut child);
    let all = frames_between(&dump, from, until);
    assert!(all.len() >= 100, "only {} frames", all.len());
    let mid = median(&all.iter().map(|(_, f)| *f).collect::<Vec<_>>());
    // The longest frame within a save's span (the save until the next one).
    let mut worst = Vec::new();
    for (i, &at) in saved.iter().enumerate() {
        let end = saved.get(i + 1).copied().unwrap_or(until);
        let longest = all
            .iter()
            .filter(|(t, _)| *t >= at && *t < end)
            .map(|(_, f)| *f)
            .fold(0.0, f64::max);
        worst.push(longest);
    }
    let _ = std::fs::remove_dir_all(&root);
    let list: Vec<String> = worst.iter().map(|w| format!("{w:.0}")).collect();
    println!("save hitch, default scene, 900x600 window on Xvfb, GALLIUM_HUD frametime:");
    println!(
        "  median frame {mid:.2} ms; longest frame per save (ms): {}",
        list.join(" ")
    );
    println!(
        "  longest / median: median over saves {:.1}, worst {:.1}",
        median(&worst) / mid,
        worst.iter().cloned().fold(0.0, f64::max) / mid
    );
}
