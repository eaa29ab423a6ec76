//! Record throughput against a render-only loop over the same frames, in the same run.
//!
//! Run with `cargo bench --bench record`. Both play demos/bench.rhai's timeline (a camera
//! path around the default scene, a tween, a caption) at 1280×720 and 30 fps. Render-only
//! draws each frame with its caption and waits for the GPU; record adds readback through the
//! pixel-pack ring and PNG encoding + writing on the writer thread. Three rounds each,
//! alternating; prints the best frames/s of each and their ratio.

use relief::capture::record::{self, Sink, Writer};
use relief::gpu::{Framebuffer, PixelFormat, Target};
use relief::script::player::Player;
use relief::session::record::Take;
use relief::session::{Canvas, Session};
use relief::workspace::Workspace;
use std::path::PathBuf;
use std::time::Instant;

const SIZE: (u32, u32) = (1280, 720);
const FPS: f64 = 30.0;

fn main() {
    let seconds: f64 = std::env::var("RELIEF_BENCH_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3.0);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut ws = Workspace::open(&root)
        .expect("workspace")
        .with_script(Some(root.join("demos/bench.rhai")));
    let set = ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (images, _) = ws.load_textures();
    let (canvas, _) =
        Canvas::headless(&ws, images).unwrap_or_else(|e| panic!("no headless GL: {e}"));
    let frames = record::frame_count(seconds, FPS);
    let scene0 = set.scene(SIZE.0, SIZE.1, canvas.textures.len());

    // The session's own drawing (scene + captions) into one target, without readback.
    let render_only = |canvas: &mut Canvas| {
        let fb = Framebuffer::new(&canvas.gpu, SIZE.0, SIZE.1, PixelFormat::Rgba8).unwrap();
        let (mut scene, mut player) = (scene0.clone(), Player::new(&set));
        let t = Instant::now();
        for i in 0..frames {
            player.advance_to(&set, &mut scene, i as f64 / FPS, None);
            canvas
                .draw(&scene, &player.captions(), &Target::Offscreen(&fb))
                .unwrap();
            canvas.gpu.finish();
        }
        frames as f64 / t.elapsed().as_secs_f64()
    };
    let out = std::env::temp_dir().join(format!("relief-bench-record-{}", std::process::id()));
    let recorded = |canvas: Canvas| -> (f64, Canvas) {
        let _ = std::fs::remove_dir_all(&out);
        let take = Take {
            fps: FPS,
            frames: Some(frames),
            stills: out.clone(),
        };
        let mut session = Session::new(set.clone(), scene0.clone()).with_canvas(canvas);
        let writer = Writer::new(Sink::Pngs(out.clone()), SIZE.0, SIZE.1, FPS).unwrap();
        let t = Instant::now();
        let n = session
            .record(&take, writer, &mut |_, _| {}, &mut |c| panic!("{c:?}"))
            .unwrap();
        assert_eq!(n.frames, frames);
        let rate = frames as f64 / t.elapsed().as_secs_f64();
        (rate, session.into_canvas().unwrap())
    };
    // Warm up (shader JIT, first allocations).
    let mut canvas = canvas;
    render_only(&mut canvas);
    let (mut r, mut w) = (Vec::new(), Vec::new());
    for round in 0..3 {
        if round % 2 == 0 {
            r.push(render_only(&mut canvas));
            let (rate, c) = recorded(canvas);
            w.push(rate);
            canvas = c;
        } else {
            let (rate, c) = recorded(canvas);
            w.push(rate);
            canvas = c;
            r.push(render_only(&mut canvas));
        }
    }
    let best = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    let bytes: u64 = std::fs::read_dir(&out)
        .map(|d| {
            d.filter_map(|e| e.ok()?.metadata().ok())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0);
    let _ = std::fs::remove_dir_all(&out);
    let (r, w) = (best(&r), best(&w));
    println!(
        "{frames} frames at {}x{}, {FPS} fps timeline (demos/bench.rhai)",
        SIZE.0, SIZE.1
    );
    println!("render-only (draw + caption + glFinish): {r:.1} frames/s");
    println!(
        "record (+ PBO readback, PNG encode and write): {w:.1} frames/s, {:.0} KiB/frame",
        bytes as f64 / frames as f64 / 1024.0
    );
    println!("ratio record/render-only: {:.3} (goal >= 0.9)", w / r);
}
