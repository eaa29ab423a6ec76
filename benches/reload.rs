//! Reload latency: from a shader file written to the first frame drawn with the new program.
//!
//! `cargo bench --bench reload`. A temp workspace, the real notify watcher, the real
//! renderer, headless at 900×600 on the default scene. Each of the saves changes the
//! surface shader (a real recompile); saves are 250 ms apart so each is a lone save, not a
//! burst. Prints the median and p95 of the watcher delay (write → batch delivered, debounce
//! included), compile + link, the first frame (draw + finish, driver JIT included), and the
//! total.

use relief::capture::Offscreen;
use relief::gpu::{Framebuffer, PixelFormat, Target};
use relief::live::Live;
use relief::render::Output;
use relief::scene::{Command, Scene};
use relief::workspace::Workspace;
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn stats(name: &str, mut v: Vec<f64>) {
    v.sort_by(f64::total_cmp);
    let median = v[v.len() / 2];
    let p95 = v[((v.len() as f64 * 0.95).ceil() as usize).min(v.len()) - 1];
    println!("{name:<34} median {median:6.1} ms   p95 {p95:6.1} ms");
}

fn main() {
    let saves: usize = std::env::var("RELIEF_BENCH_SAVES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(25);
    let dir = std::env::temp_dir().join(format!("relief-bench-reload-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    Workspace::init(&dir, false).expect("temp workspace");
    let mut ws = Workspace::open(&dir).unwrap();
    ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (mut off, _) = Offscreen::new(&ws, &[]).unwrap_or_else(|e| panic!("no headless GL: {e}"));
    let mut live = Live::new(&ws, &off.renderer);
    let (tx, rx) = mpsc::channel();
    let _watcher = live
        .watch(move |b| {
            let _ = tx.send((b, Instant::now()));
        })
        .expect("watcher");
    let mut scene = Scene::default();
    scene.apply(Command::Resize {
        width: 900,
        height: 600,
    });
    let fb = Framebuffer::new(off.gpu(), 900, 600, PixelFormat::Rgba8).unwrap();
    off.renderer
        .draw(off.gpu(), &scene, &Target::Offscreen(&fb), Output::Color);
    off.gpu().finish();

    // RELIEF_BENCH_EDIT=tese edits the evaluation stage instead of the fragment stage.
    let edit_tese = std::env::var("RELIEF_BENCH_EDIT").is_ok_and(|v| v == "tese");
    let frag = dir.join(if edit_tese {
        "shaders/surface.tese"
    } else {
        "shaders/surface.frag"
    });
    let original = std::fs::read_to_string(&frag).unwrap();
    let (mut watch, mut compile, mut frame, mut total) = (vec![], vec![], vec![], vec![]);
    for i in 0..saves {
        std::thread::sleep(Duration::from_millis(250));
        // A real edit: the diffuse colour changes, so the program must be rebuilt.
        let k = 0.5 + i as f32 / 100.0;
        let edited = if edit_tese {
            original.replace(
                "vNormal = surfaceNormal(xy);",
                &format!("vNormal = surfaceNormal(xy) * {k:.3};"),
            )
        } else {
            original.replace(
                "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);",
                &format!(
                    "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse * {k:.3}), 1.0);"
                ),
            )
        };
        assert_ne!(edited, original, "the edit applies");
        std::fs::write(&frag, &edited).unwrap();
        let written = Instant::now();
        let (batch, delivered) = rx
            .recv_timeout(Duration::from_secs(5))
            .expect("the watcher saw the save");
        let outcome = live.on_batch(&batch, &off.headless.gpu, &mut off.renderer, &mut ws);
        let compiled = Instant::now();
        assert!(
            matches!(
                outcome.shaders,
                Some(relief::render::Refresh::Rebuilt { .. })
            ),
            "{outcome:?}"
        );
        off.renderer
            .draw(off.gpu(), &scene, &Target::Offscreen(&fb), Output::Color);
        off.gpu().finish();
        let drawn = Instant::now();
        let ms = |a: Instant, b: Instant| b.duration_since(a).as_secs_f64() * 1e3;
        watch.push(ms(written, delivered));
        compile.push(ms(delivered, compiled));
        frame.push(ms(compiled, drawn));
        total.push(ms(written, drawn));
    }
    // A render-only reference: the same frame with no reload in between.
    let mut steady = vec![];
    for _ in 0..10 {
        let t = Instant::now();
        off.renderer
            .draw(off.gpu(), &scene, &Target::Offscreen(&fb), Output::Color);
        off.gpu().finish();
        steady.push(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "reload latency over {saves} saves, 900x600, default scene, {} (GALLIVM_PERF={})",
        off.gpu().info(),
        std::env::var("GALLIVM_PERF").unwrap_or_default()
    );
    stats("watcher (write -> batch delivered)", watch);
    stats("compile + link", compile);
    stats("first frame (draw + JIT + finish)", frame);
    stats("total (write -> frame drawn)", total);
    stats("for reference: a steady frame", steady);
    let _ = std::fs::remove_dir_all(&dir);
}
