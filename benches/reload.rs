//! Reload latency: from a shader file written to the first frame drawn with the new program,
//! set against the floor: the same edit compiled, linked and drawn by a bare-GL program.
//!
//! `cargo bench --bench reload --features bench`. A temp workspace, the real notify watcher,
//! the real renderer linking what the window links, headless at 900×600 on the default
//! scene. Each of the saves changes the surface shader (a real recompile) with a constant of
//! a new value in every run, so that Mesa's disk cache has never seen it; saves are 250 ms
//! apart so each is a lone save, not a burst. After each, the bare-GL baseline (`relief::gpu::bench::baseline`, the same assembled
//! sources) rebuilds its surface program from the same edit with another new constant and
//! draws its first frame: the least any program pays for that save on this driver.
//! Prints the median and p95 of the watcher delay (write → batch delivered, debounce
//! included), compile + link, the first frame (draw + finish, driver JIT included), the
//! total, the floor's two parts and total, and relief's reload (batch → frame) over the floor.
//! `RELIEF_BENCH_EDIT=tese` edits the evaluation stage instead; `RELIEF_BENCH_REPEAT=1` saves
//! the same sources in every run (the disk cache warm from the second run on).

#[path = "baseline/mod.rs"]
mod baseline;

use relief::capture::Offscreen;
use relief::gpu::bench::baseline::Baseline;
use relief::gpu::{Framebuffer, PixelFormat, Stage, Target};
use relief::live::Live;
use relief::render::{Kind, Output};
use relief::scene::{Command, Scene};
use relief::watch::Debounce;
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
    Workspace::init(&dir).expect("temp workspace");
    let mut ws = Workspace::open(&dir).unwrap();
    ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (mut off, _) = Offscreen::new(&ws, &[]).unwrap_or_else(|e| panic!("no headless GL: {e}"));
    // What the window links before a save goes live (the numeric outputs' variant, which
    // only probes use, links on first use), on the reload's own thread as the window's
    // `RELIEF_BUILD=inline` path does.
    let mut live = Live::new(&ws, &off.renderer).linking_now(&Kind::WINDOW);
    let (tx, rx) = mpsc::channel();
    let _watcher = live
        .watch(Debounce::EDITOR, move |b| {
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
    // The floor's program, built once from the workspace as it is (the same assembled files).
    let setup = baseline::setup(&ws, &scene).unwrap_or_else(|e| panic!("baseline: {e}"));
    let mut bare = Baseline::new(off.gpu(), &setup).unwrap_or_else(|e| panic!("baseline: {e}"));
    let stage = if edit_tese {
        Stage::TessEval
    } else {
        Stage::Fragment
    };
    // A constant no earlier run used: Mesa's disk cache must not know the edited source.
    // RELIEF_BENCH_REPEAT=1 saves the same sources every run instead (from the second run on,
    // the disk cache knows them all).
    let seed = if std::env::var_os("RELIEF_BENCH_REPEAT").is_some() {
        0.0
    } else {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() % 1_000_000) as f64
    };
    let (mut watch, mut compile, mut frame, mut total) = (vec![], vec![], vec![], vec![]);
    let (mut floor_compile, mut floor_frame, mut floor_total, mut ratio) =
        (vec![], vec![], vec![], vec![]);
    let ms = |a: Instant, b: Instant| b.duration_since(a).as_secs_f64() * 1e3;
    for i in 0..saves {
        std::thread::sleep(Duration::from_millis(250));
        let k = |j: usize| 0.5 + (seed + (2 * i + j) as f64) / 1_000_000.0;
        let edited = edit(&original, edit_tese, k(0));
        assert_ne!(edited, original, "the edit applies");
        std::fs::write(&frag, &edited).unwrap();
        let written = Instant::now();
        let (batch, delivered) = rx
            .recv_timeout(Duration::from_secs(5))
            .expect("the watcher saw the save");
        let outcome = live.on_batch(
            &batch,
            &off.headless.gpu,
            (&mut off.builder, &mut off.renderer),
            &mut ws,
        );
        let compiled = Instant::now();
        assert!(
            matches!(
                outcome.shaders,
                Some(relief::build::Refresh::Rebuilt { .. })
            ),
            "{outcome:?}"
        );
        off.renderer
            .draw(off.gpu(), &scene, &Target::Offscreen(&fb), Output::Color);
        off.gpu().finish();
        let drawn = Instant::now();
        watch.push(ms(written, delivered));
        compile.push(ms(delivered, compiled));
        frame.push(ms(compiled, drawn));
        total.push(ms(written, drawn));

        // The floor: the same edit, with its own new constant, in the bare program.
        let mut next = setup.clone();
        for (s, source) in &mut next.surface {
            if *s == stage {
                *source = edit(source, edit_tese, k(1));
            }
        }
        let start = Instant::now();
        bare.rebuild_surface(off.gpu(), &next)
            .unwrap_or_else(|e| panic!("baseline: {e}"));
        let linked = Instant::now();
        bare.draw(off.gpu(), &Target::Offscreen(&fb));
        off.gpu().finish();
        let bare_drawn = Instant::now();
        floor_compile.push(ms(start, linked));
        floor_frame.push(ms(linked, bare_drawn));
        floor_total.push(ms(start, bare_drawn));
        ratio.push(ms(delivered, drawn) / ms(start, bare_drawn));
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
    let sources = if seed == 0.0 {
        "the same sources every run"
    } else {
        "each a source the disk cache has not seen"
    };
    println!(
        "reload latency over {saves} saves, 900x600, default scene, {sources}, {}",
        off.gpu().info(),
    );
    stats("watcher (write -> batch delivered)", watch);
    stats("compile + link", compile);
    stats("first frame (draw + JIT + finish)", frame);
    stats("total (write -> frame drawn)", total);
    stats("floor: compile + link (bare GL)", floor_compile);
    stats("floor: first frame", floor_frame);
    stats("floor: total", floor_total);
    stats("for reference: a steady frame", steady);
    ratio.sort_by(f64::total_cmp);
    println!(
        "relief's reload (batch -> frame) over the floor: median {:.2}, p95 {:.2}",
        ratio[ratio.len() / 2],
        ratio[((ratio.len() as f64 * 0.95).ceil() as usize).min(ratio.len()) - 1]
    );
    bare.destroy(off.gpu());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `source` with a constant `k` of the fragment stage's diffuse term (or, for the evaluation
/// stage, its normal): a real edit, as a student's save is.
fn edit(source: &str, tese: bool, k: f64) -> String {
    if tese {
        source.replace(
            "vNormal = surfaceNormal(xy);",
            &format!("vNormal = surfaceNormal(xy) * {k:.7};"),
        )
    } else {
        source.replace(
            "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);",
            &format!(
                "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse * {k:.7}), 1.0);"
            ),
        )
    }
}
