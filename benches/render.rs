//! Frame cost of the renderer against a bare-GL baseline, and the wall time of `relief shot`.
//!
//! Run with `cargo bench --bench render --features bench` (the baseline is built only then).
//! Both loops draw the default scene at tessellation 64, off-screen at 900×600, with the same
//! shader files, in the same process, interleaved in rounds so that drift on a busy machine
//! hits both alike. Prints medians and their ratio.

mod baseline;

use relief::capture::Offscreen;
use relief::gpu::bench::baseline::Baseline;
use relief::gpu::{Framebuffer, PixelFormat, Target};
use relief::render::Output;
use relief::scene::{Command, Scene};
use relief::workspace::Workspace;
use std::time::{Duration, Instant};

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    let frames: usize = std::env::var("RELIEF_BENCH_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30);
    let root = env!("CARGO_MANIFEST_DIR");
    let mut ws = Workspace::open(root).expect("workspace");
    ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (off, _) = Offscreen::new(&ws, &[]).unwrap_or_else(|e| panic!("no headless GL: {e}"));
    let gpu = off.gpu();
    let mut scene = Scene::default();
    scene.apply(Command::Resize {
        width: 900,
        height: 600,
    });
    scene
        .configure(&["tess_inner=64".into(), "tess_outer=64".into()], "", None)
        .unwrap();
    let fb = Framebuffer::new(gpu, 900, 600, PixelFormat::Rgba8).unwrap();
    let target = Target::Offscreen(&fb);
    let setup = baseline::setup(&ws, &scene).unwrap_or_else(|e| panic!("baseline: {e}"));
    let baseline = Baseline::new(gpu, &setup).unwrap_or_else(|e| panic!("baseline: {e}"));

    // Warm up both paths (shader JIT, first-use allocations).
    for _ in 0..3 {
        off.renderer.draw(gpu, &scene, &target, Output::Color);
        baseline.draw(gpu, &target);
        gpu.finish();
    }
    let (mut ours, mut bare) = (Vec::new(), Vec::new());
    for round in 0..frames {
        // Alternate which goes first in each round.
        for which in [round % 2, 1 - round % 2] {
            let t = Instant::now();
            if which == 0 {
                off.renderer.draw(gpu, &scene, &target, Output::Color);
            } else {
                baseline.draw(gpu, &target);
            }
            gpu.finish();
            if which == 0 { &mut ours } else { &mut bare }.push(t.elapsed());
        }
    }
    // Both loops must draw the same picture, or the ratio means nothing.
    off.renderer.draw(gpu, &scene, &target, Output::Color);
    let a = fb.read_rgba8();
    baseline.draw(gpu, &target);
    let b = fb.read_rgba8();
    let differ = a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    println!("same image from both: {differ} pixels differ");
    // A baseline that draws something else prices nothing: stop rather than print a ratio.
    assert_eq!(
        differ, 0,
        "the baseline no longer draws the renderer's frame"
    );
    baseline.destroy(gpu);
    let (o, b) = (median(ours), median(bare));
    println!(
        "renderer, default scene, tess 64, 900x600: {:.2} ms/frame (median of {frames})",
        ms(o)
    );
    println!(
        "bare-GL baseline, same patch and shaders:  {:.2} ms/frame",
        ms(b)
    );
    println!(
        "ratio renderer/baseline: {:.3} (goal <= 1.05)",
        o.as_secs_f64() / b.as_secs_f64()
    );

    // `relief shot` from process start to PNG written, release binary.
    let exe = env!("CARGO_BIN_EXE_relief");
    let out = std::env::temp_dir().join(format!("relief-bench-{}.png", std::process::id()));
    let mut walls = Vec::new();
    for _ in 0..7 {
        let t = Instant::now();
        let status = std::process::Command::new(exe)
            .args(["shot", "-o"])
            .arg(&out)
            .current_dir(root)
            .status()
            .expect("run relief shot");
        walls.push(t.elapsed());
        assert!(status.success() && out.exists(), "relief shot failed");
    }
    let _ = std::fs::remove_file(&out);
    println!(
        "relief shot wall time (start to PNG written, 900x600): {:.0} ms (median of 7)",
        ms(median(walls))
    );
}
