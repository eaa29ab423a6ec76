//! Soak: 1,000 reload cycles in one process, through the real notify watcher, [`Live`] and the
//! real renderer, as the window runs them. Shader saves alternate good and broken (compile,
//! preprocessor and link errors in turn); every 10th cycle saves a script instead (good and
//! broken in turn) and every 50th a texture. Asserted:
//!
//! - every good save goes live: the frame shows that save's own colour (each good save paints
//!   a distinct one), the live program is the file's content and no error shows;
//! - every broken save reports its error at the right place and the last good frame stays;
//! - no GL object leaks: relief's counters of programs, shaders and textures, and the driver's
//!   own answer (`glIsProgram`/`glIsShader`/`glIsTexture` over every name relief was given),
//!   are the same at the end as after the first build (and the counters after every cycle);
//! - resident memory at the end is within 10% of what it was after a warm-up of 100 cycles,
//!   and the Rust heap (counted by this test's allocator: relief, Rhai, notify, not the
//!   driver) within 64 KiB of it.
//!
//! Each save comes as soon as the last one is handled, which the window's debounce takes for
//! a rapid-fire series (a script saving in a loop) and holds 40 ms to coalesce. Here every
//! save is to be handled alone, so the watcher runs without that rule
//! ([`Debounce::NO_RAPID_FIRE`]). The rule has its own test in src/watch.rs, and the
//! reload tests run with it.
//!
//! `cargo test --test soak -- --nocapture` prints the timings, memory and object counts.
//! `RELIEF_SOAK_CYCLES=N` runs another number of cycles (for a quick look; CI runs 1,000).
//! This file holds the test; what each cycle saves, the rig and the memory counters are its
//! modules.

#[path = "../common/mod.rs"]
mod common;
mod harness;
mod memory;
mod saves;

use harness::*;
use memory::*;
use relief::capture::Offscreen;
use relief::gpu::{program, texture};
use relief::live::{Live, Outcome};
use relief::paths::shown;
use relief::render::{Kind, Refresh, Sources};
use relief::scene::Scene;
use relief::watch::{Batch, Debounce, Watcher};
use relief::workspace::Workspace;
use saves::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::mpsc;
use std::time::{Duration, Instant};

const CYCLES: usize = 1000;
/// The cycle after which resident memory is taken as the warm reference.
const WARM_UP: usize = 100;
/// A frame this small is enough for one pixel and keeps each cycle's draw cheap.
const SIZE: u32 = 64;
/// The surface pixel checked (the default camera looks at the saddle there).
const PIXEL: (u32, u32) = (32, 48);
/// How much the Rust heap may grow between the warm-up and the end (it holds the scene, the
/// scripts and the watcher's state, which do not grow with the number of reloads).
const HEAP_GROWTH_KIB: isize = 64;
/// How long one save may take to be delivered and handled before the test fails.
const TIMEOUT: Duration = Duration::from_secs(10);

fn rebuilt(o: &Outcome) -> bool {
    matches!(o.shaders, Some(Refresh::Rebuilt { .. }))
}

fn percentile(sorted: &[Duration], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i].as_secs_f64() * 1e3
}

#[test]
fn a_thousand_reloads_leak_nothing_and_every_good_save_goes_live() {
    let cycles: usize = std::env::var("RELIEF_SOAK_CYCLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CYCLES);
    let started = Instant::now();
    let mut h = Harness::new(cycles);
    let frag_path = h.dir.join("shaders/surface.frag");
    let script_path = h.dir.join("scripts/zsoak.rhai");
    let texture_path = h.dir.join("textures/01-dome-small.png");
    let texture_count = h.o.renderer.texture_count();

    let start = h.objects();
    eprintln!("soak: objects after the first build: {start:?}");
    assert_eq!(
        (start.programs, start.shaders),
        (Kind::WINDOW.len(), 0),
        "one program per kind the window draws with, no shader left behind"
    );
    assert_eq!(
        (
            start.driver_programs,
            start.driver_shaders,
            start.driver_textures
        ),
        (start.programs, start.shaders, start.textures),
        "the driver agrees with relief's counters"
    );

    let mut last_good = [10, 20, 30];
    let mut live_hash = h.o.renderer.program_hash(Kind::Surface);
    let mut latencies: Vec<Duration> = Vec::with_capacity(cycles);
    let mut extra_batches = 0;
    let (mut good, mut broken, mut scripts, mut textures) = (0, 0, 0, 0);
    let mut warm_rss = None;
    // Whether the last script and texture saves were broken (with 1,000 cycles the last of
    // each is good; fewer may end on a broken one).
    let (mut script_broken, mut texture_broken) = (false, false);
    let warm_up = WARM_UP.min(cycles / 2);

    for cycle in 0..cycles {
        let saved = Instant::now();
        let batches;
        if cycle % 10 == 9 {
            // A script save: a good one changes the extra surface (a rebuild, same frame), a
            // broken one is reported and changes nothing.
            let k = cycle / 10;
            scripts += 1;
            script_broken = k % 2 == 0;
            if !script_broken {
                save(&h.dir, &script_path, good_script(k).as_bytes(), cycle);
                batches =
                    h.handle_until("the good script", |o, _| o.surfaces.is_some() && rebuilt(o));
                let names = h.ws.scripts().unwrap().names.clone();
                assert_eq!(names.last().map(String::as_str), Some("soak"), "{names:?}");
                assert!(h.live.status.script_errors.is_empty());
                let on_disk = h.surface_hash_on_disk();
                assert_ne!(
                    on_disk, live_hash,
                    "cycle {cycle}: the script changed the GLSL"
                );
                assert_eq!(h.o.renderer.program_hash(Kind::Surface), on_disk);
                live_hash = on_disk;
                latencies.push(saved.elapsed());
            } else {
                let (source, line, col, message) = broken_script(k);
                save(&h.dir, &script_path, source.as_bytes(), cycle);
                batches = h.handle_until("the script error", |o, live| {
                    o.surfaces.is_none() && !live.status.script_errors.is_empty()
                });
                let error = h.live.status.script_errors.join("\n");
                let at = format!("{}:{line}:", shown(&script_path));
                assert!(
                    error.starts_with(&at) && error.contains(message),
                    "cycle {cycle}: {at}…{message} in {error}"
                );
                if col > 0 {
                    assert!(error.starts_with(&format!("{at}{col}: error: ")), "{error}");
                }
                assert_eq!(h.o.renderer.program_hash(Kind::Surface), live_hash);
            }
        } else if cycle % 50 == 24 {
            // A texture save: a good one replaces the texture, a broken one keeps it.
            let k = cycle / 50;
            textures += 1;
            texture_broken = k % 2 == 0;
            if !texture_broken {
                save(&h.dir, &texture_path, &png(colour(cycle)), cycle);
                batches = h.handle_until("the new texture", |o, live| {
                    o.textures_changed && live.status.texture_errors.is_empty()
                });
            } else {
                save(&h.dir, &texture_path, b"\x89PNG but not really", cycle);
                batches = h.handle_until("the texture error", |_, live| {
                    !live.status.texture_errors.is_empty()
                });
                let errors = h.live.status.texture_errors.join("\n");
                assert!(
                    errors.contains("01-dome-small.png")
                        && errors.contains("previous version stays"),
                    "{errors}"
                );
            }
            assert_eq!(h.o.renderer.texture_count(), texture_count);
        } else if cycle % 2 == 0 {
            // A good shader save goes live, in its own colour.
            let c = colour(cycle);
            good += 1;
            save(&h.dir, &frag_path, frag(c).as_bytes(), cycle);
            batches = h.handle_until("the good shader", |o, _| rebuilt(o));
            let shown_pixel = h.pixel();
            latencies.push(saved.elapsed());
            assert_eq!(shown_pixel, c, "cycle {cycle}: the good save is on screen");
            assert!(
                h.live.status.shader_errors.is_empty(),
                "{:?}",
                h.live.status.shader_errors
            );
            live_hash = h.surface_hash_on_disk();
            assert_eq!(h.o.renderer.program_hash(Kind::Surface), live_hash);
            last_good = c;
        } else {
            // A broken shader save is reported where it is; the last good frame stays.
            let kind = [Broken::Compile, Broken::Include, Broken::Link][(cycle / 2) % 3];
            broken += 1;
            save(
                &h.dir,
                &frag_path,
                broken_frag(kind, colour(cycle)).as_bytes(),
                cycle,
            );
            batches = h.handle_until("the shader error", |o, _| {
                assert!(
                    !rebuilt(o),
                    "cycle {cycle}: the broken save ({kind:?}) built"
                );
                o.shaders_failed
            });
            let errors = h.live.status.shader_errors.join("\n");
            let file = shown(&frag_path);
            let expected = match kind {
                Broken::Compile => format!("{file}:5:22: error: `oops' undeclared"),
                Broken::Include => format!("{file}:2:1: error: cannot include \"soak_tnit.glsl\""),
                Broken::Link => "error: link: ".to_string(),
            };
            assert!(
                errors.contains(&expected),
                "cycle {cycle} ({kind:?}): {expected} in {errors}"
            );
            if let Broken::Link = kind {
                assert!(errors.contains("soakUndefined"), "{errors}");
            }
            assert_eq!(
                h.pixel(),
                last_good,
                "cycle {cycle}: the last good frame stays"
            );
            assert_eq!(h.o.renderer.program_hash(Kind::Surface), live_hash);
        }
        extra_batches += batches - 1;
        // Between builds relief owns exactly the live programs and no shader.
        let now = h.objects();
        assert_eq!(
            (now.programs, now.shaders, now.textures),
            (start.programs, start.shaders, start.textures),
            "cycle {cycle}: relief's GL object counters"
        );
        if cycle + 1 == warm_up {
            warm_rss = Some((rss_kib(), rust_heap_kib()));
        }
        if (cycle + 1) % 100 == 0 {
            eprintln!(
                "soak: {} cycles, {:.1} s, VmRSS {} KiB (Rust heap {} KiB), {now:?}",
                cycle + 1,
                started.elapsed().as_secs_f64(),
                rss_kib(),
                rust_heap_kib()
            );
            assert_eq!(now, start, "cycle {cycle}: GL objects (relief and driver)");
        }
    }

    // The last good saves are live, and only a broken last save is still reported.
    assert_eq!(h.pixel(), last_good);
    let status = &h.live.status;
    assert!(
        status.shader_errors.is_empty()
            && status.script_errors.is_empty() != script_broken
            && status.texture_errors.is_empty() != texture_broken,
        "{status:?}"
    );
    let end = h.objects();
    let (end_rss, end_heap) = (rss_kib(), rust_heap_kib());
    let (warm_rss, warm_heap) = warm_rss.expect("a warm-up");
    latencies.sort();
    eprintln!(
        "soak: {cycles} cycles ({good} good and {broken} broken shader saves, {scripts} script \
         saves, {textures} texture saves) in {:.1} s; {extra_batches} extra batches",
        started.elapsed().as_secs_f64()
    );
    eprintln!(
        "soak: good save -> live: median {:.1} ms, p95 {:.1} ms, max {:.1} ms",
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.95),
        percentile(&latencies, 1.0)
    );
    for (what, mut d) in [
        ("debounce (first event -> batch)", h.debounce.clone()),
        ("on_batch (read, compile, link, upload)", h.handle.clone()),
        ("frame (draw + readback)", h.frames.borrow().clone()),
    ] {
        d.sort();
        eprintln!(
            "soak:   {what}: median {:.1} ms, p95 {:.1} ms, total {:.1} s",
            percentile(&d, 0.5),
            percentile(&d, 0.95),
            d.iter().sum::<Duration>().as_secs_f64()
        );
    }
    eprintln!(
        "soak: VmRSS after {warm_up} cycles {warm_rss} KiB, at the end {end_rss} KiB ({:+.1}%); \
         of which the Rust heap {warm_heap} KiB, then {end_heap} KiB",
        (end_rss as f64 / warm_rss as f64 - 1.0) * 100.0
    );
    eprintln!("soak: objects at the start {start:?}");
    eprintln!("soak: objects at the end   {end:?}");
    assert_eq!(
        end, start,
        "GL objects leaked (relief's counters, then the driver's)"
    );
    assert!(
        end_rss as f64 <= 1.1 * warm_rss as f64,
        "resident memory grew from {warm_rss} KiB to {end_rss} KiB"
    );
    assert!(
        end_heap - warm_heap <= HEAP_GROWTH_KIB,
        "the Rust heap grew from {warm_heap} KiB to {end_heap} KiB"
    );
}
