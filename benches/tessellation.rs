//! Fixed against adaptive tessellation at equal worst geometric error, near and far:
//! `cargo bench --bench tessellation`. docs/performance.md.
//!
//! The error is measured on what was drawn: every covered pixel of the position output (the
//! evaluation stage's displaced points, interpolated over the rasterised triangles) against
//! the CPU surface at the same (x, y), in world units and as the distance between the two
//! points on screen in pixels. Fixed is one patch at level 64 (the lab's finest); adaptive and
//! deviation are 4×4 to 32×32 patches, each at the loosest tess_pixels or tess_deviation
//! whose worst on-screen error is no larger than fixed's, and the grid with the fewest
//! triangles is compared. All drawn side by side in one run, on one context.

use relief::capture::Offscreen;
use relief::render::Output;
use relief::scene::camera::{self, Eye};
use relief::scene::{functions, Command, Scene};
use relief::workspace::Workspace;
use std::time::Instant;

const SIZE: (u32, u32) = (900, 600);

struct Measure {
    primitives: u64,
    gpu_ms: f64,
    frame_ms: f64,
    err_world: f32,
    err_px: f32,
}

fn measure(o: &Offscreen, s: &Scene) -> Measure {
    let pos = o.floats(s, Output::Position).expect("position output");
    let vp = camera::projection(SIZE.0 as f32, SIZE.1 as f32, Eye::Mono) * s.view();
    let px = |p: glam::Vec3| {
        let c = vp * glam::Vec4::from((p, 1.0));
        glam::Vec2::new(c.x, c.y) / c.w * 0.5 * glam::Vec2::new(SIZE.0 as f32, SIZE.1 as f32)
    };
    let (mut err_world, mut err_px) = (0f32, 0f32);
    for p in pos.pixels().filter(|p| p[3] > 0.0) {
        let drawn = glam::Vec3::new(p[0], p[1], p[2]);
        let exact = glam::Vec3::new(p[0], p[1], s.z_scale * functions::eval(6, p[0], p[1]));
        err_world = err_world.max((drawn.z - exact.z).abs());
        err_px = err_px.max(px(drawn).distance(px(exact)));
    }
    o.renderer.enable_stats(o.gpu());
    let mut frames = Vec::new();
    let mut gpu = Vec::new();
    let mut primitives = 0;
    for _ in 0..7 {
        let t = Instant::now();
        o.color(s).expect("colour frame");
        frames.push(t.elapsed().as_secs_f64() * 1e3);
        if let Some(st) = o.renderer.wait_stats() {
            primitives = st.primitives;
            gpu.push(st.surface_ms);
        }
    }
    frames.sort_by(f64::total_cmp);
    gpu.sort_by(f64::total_cmp);
    Measure {
        primitives,
        gpu_ms: gpu.get(gpu.len() / 2).copied().unwrap_or(f64::NAN),
        frame_ms: frames[frames.len() / 2],
        err_world,
        err_px,
    }
}

fn scene(view: &[(&str, &str)], extra: &[(&str, &str)]) -> Scene {
    let mut s = Scene::default();
    s.apply(Command::Resize {
        width: SIZE.0,
        height: SIZE.1,
    });
    for (k, v) in view.iter().chain(extra) {
        s.set_str(k, v).expect("a valid property");
    }
    s
}

fn row(name: &str, m: &Measure) {
    println!(
        "  {name:<28} {:>7} triangles  worst error {:.4} world, {:.3} px  gpu {:.2} ms  frame {:.1} ms",
        m.primitives, m.err_world, m.err_px, m.gpu_ms, m.frame_ms
    );
}

fn main() {
    let mut ws = Workspace::open(env!("CARGO_MANIFEST_DIR")).expect("the repo is a workspace");
    ws.load_scripts().expect("scripts");
    let (o, _) = Offscreen::new(&ws, &[]).expect("a headless context");
    let base = [("function", "sombrero"), ("axes", "false")];
    for (label, view) in [
        ("near", [("camera_dist", "4.5"), ("camera_phi", "65")]),
        ("far", [("camera_dist", "16"), ("camera_phi", "55")]),
    ] {
        let view: Vec<(&str, &str)> = base.iter().chain(view.iter()).copied().collect();
        println!("{label} ({view:?}), {}x{}:", SIZE.0, SIZE.1);
        let fixed = measure(
            &o,
            &scene(&view, &[("tess_inner", "64"), ("tess_outer", "64")]),
        );
        row("fixed 64, 1 patch", &fixed);
        let modes: [(&str, &str, &[f32]); 2] = [
            (
                "adaptive",
                "tess_pixels",
                &[
                    48.0, 32.0, 24.0, 16.0, 12.0, 10.0, 8.0, 7.0, 6.0, 5.0, 4.5, 4.0, 3.5, 3.0,
                    2.5, 2.0, 1.5, 1.0,
                ],
            ),
            (
                "deviation",
                "tess_deviation",
                &[
                    2.0, 1.5, 1.0, 0.75, 0.6, 0.5, 0.4, 0.35, 0.3, 0.25, 0.22, 0.2, 0.18, 0.15,
                    0.12, 0.1, 0.08, 0.06, 0.05, 0.04, 0.03, 0.02, 0.01,
                ],
            ),
        ];
        for (mode, knob, values) in modes {
            // For each grid, the loosest knob value that meets fixed's worst error; the grid
            // that needs the fewest triangles is the comparison.
            let mut best: Option<(u32, f32, Measure)> = None;
            for n in [4u32, 8, 16, 32] {
                for &v in values {
                    let (value, patches) = (v.to_string(), n.to_string());
                    let sets = [
                        ("patches", patches.as_str()),
                        ("tess_mode", mode),
                        (knob, value.as_str()),
                    ];
                    let m = measure(&o, &scene(&view, &sets));
                    if m.err_px <= fixed.err_px {
                        row(&format!("{mode} {n}x{n}, {knob} {v}"), &m);
                        if best.as_ref().is_none_or(|b| m.primitives < b.2.primitives) {
                            best = Some((n, v, m));
                        }
                        break;
                    }
                }
            }
            match best {
                Some((n, v, m)) => println!(
                    "  {mode} / fixed at equal worst error: {:.2} of the triangles, {:.2} of the gpu time ({n}x{n} patches, {knob} {v})",
                    m.primitives as f64 / fixed.primitives as f64,
                    m.gpu_ms / fixed.gpu_ms
                ),
                None => println!("  {mode}: no {knob} in the list reaches fixed 64's worst error"),
            }
        }
    }
}
