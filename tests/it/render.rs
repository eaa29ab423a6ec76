//! Headless render tests (no display, no GPU needed: Mesa llvmpipe through EGL).
//!
//! Goldens catch what a picture shows; the numeric tests read the float32 outputs. The exact
//! surface outputs (`SurfacePosition`, `SurfaceNormal`) check every covered pixel against the
//! CPU evaluation of the function (the translator); the drawn outputs (`Position`, `Normal`)
//! check the tessellated, clipped geometry against it under the chord bound of the level.

use crate::common;

use common::*;
use glam::Vec3;
use relief::render::Output;
use relief::scene::camera::{self, Eye};
use relief::scene::functions;

/// The analytic normal of z = k·F(x, y) in the lab's convention (docs/cli.md, --aov; z
/// component −1).
fn analytic_normal(index: usize, k: f64, x: f32, y: f32) -> [f64; 3] {
    let (gx, gy) = functions::gradient(index, x, y);
    let n = [k * gx, k * gy, -1.0];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    [n[0] / len, n[1] / len, n[2] / len]
}

fn angle_deg(a: [f64; 3], b: [f32; 3]) -> f64 {
    let lb = (b.iter().map(|c| (*c as f64).powi(2)).sum::<f64>()).sqrt();
    let dot: f64 = (0..3).map(|i| a[i] * b[i] as f64 / lb).sum();
    dot.clamp(-1.0, 1.0).acos().to_degrees()
}

#[test]
fn surface_positions_and_normals_match_the_cpu_functions() {
    let o = offscreen();
    for (index, k) in (0..functions::COUNT)
        .map(|i| (i, 1.0f32))
        .chain([(4, -1.5f32), (3, 0.5)])
    {
        // Seen from 40° off vertical, so the whole square covers a good part of the frame.
        let sets = [
            format!("function={index}"),
            format!("z_scale={k}"),
            "camera_phi=40".into(),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let s = scene(600, 400, "", &sets);
        let pos = floats(&o, &s, Output::SurfacePosition);
        let nor = floats(&o, &s, Output::SurfaceNormal);
        let (mut covered, mut worst_z, mut worst_angle) = (0usize, 0f32, 0f64);
        for (p, n) in pos.pixels().zip(nor.pixels()) {
            assert_eq!(
                p[3] > 0.0,
                n[3] > 0.0,
                "position and normal cover the same pixels"
            );
            if p[3] == 0.0 {
                assert_eq!((p[0], p[1], p[2]), (0.0, 0.0, 0.0), "background is cleared");
                continue;
            }
            covered += 1;
            let (x, y, z) = (p[0], p[1], p[2]);
            assert!(
                x.abs() <= 2.0 + 1e-4 && y.abs() <= 2.0 + 1e-4,
                "({x}, {y}) off the square"
            );
            let expected = k * functions::eval(index, x, y);
            worst_z = worst_z.max((z - expected).abs());
            worst_angle = worst_angle.max(angle_deg(
                analytic_normal(index, k as f64, x, y),
                [n[0], n[1], n[2]],
            ));
        }
        assert!(
            covered > 600 * 400 / 5,
            "f{index}: only {covered} covered pixels"
        );
        assert!(
            worst_z < 1e-3,
            "f{index} k={k}: |z - k*F(x,y)| reaches {worst_z}"
        );
        assert!(
            worst_angle < 2.0,
            "f{index} k={k}: normals off by up to {worst_angle} degrees"
        );
    }
}

/// M: the largest ‖H‖₂ of k·F over the square (Gershgorin: max(|fxx| + |fxy|, |fxy| + |fyy|)),
/// sampled by central second differences on a grid of step 1/64, raised by 25% for what the
/// sampling can miss.
fn hessian_bound(index: usize, k: f32) -> f64 {
    let f = |x: f64, y: f64| k as f64 * functions::eval(index, x as f32, y as f32) as f64;
    let d = 1.0 / 256.0;
    let mut m = 0f64;
    for i in 0..=256 {
        for j in 0..=256 {
            let (x, y) = (-2.0 + i as f64 / 64.0, -2.0 + j as f64 / 64.0);
            let c = f(x, y);
            let fxx = (f(x + d, y) - 2.0 * c + f(x - d, y)) / (d * d);
            let fyy = (f(x, y + d) - 2.0 * c + f(x, y - d)) / (d * d);
            let fxy = (f(x + d, y + d) - f(x + d, y - d) - f(x - d, y + d) + f(x - d, y - d))
                / (4.0 * d * d);
            m = m.max((fxx.abs() + fxy.abs()).max(fxy.abs() + fyy.abs()));
        }
    }
    1.25 * m
}

/// The chord bound at equal levels L: every drawn triangle is half a grid cell of side
/// h = 4/L, and the linear interpolant misses F by at most M·h²/4 (the derivation is in
/// tests/scenes/e03_heights.rhai); float32 adds 1e-4 at these heights.
fn chord_bound(index: usize, k: f32, level: u32) -> f64 {
    let h = 4.0 / level as f64;
    hessian_bound(index, k) * h * h / 4.0 + 1e-4
}

#[test]
fn every_drawn_pixel_is_within_the_chord_bound_of_its_level() {
    let o = offscreen();
    for (index, k, level) in [(6, 1.0f32, 64), (4, 1.0, 64), (2, -1.5, 40), (6, 1.0, 16)] {
        let sets = [
            format!("function={index}"),
            format!("z_scale={k}"),
            format!("tess_inner={level}"),
            format!("tess_outer={level}"),
            "camera_phi=40".into(),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let s = scene(600, 400, "", &sets);
        let pos = floats(&o, &s, Output::Position);
        let view_proj = camera::projection(600.0, 400.0, Eye::Mono) * s.camera.view();
        let bound = chord_bound(index, k, level);
        let (mut covered, mut worst, mut at) = (0usize, 0f64, (0, 0));
        for (px, py, p) in pos.enumerate_pixels() {
            if p[3] == 0.0 || p[2].abs() > 1.99 {
                continue;
            }
            covered += 1;
            // The position output is where the pixel's fragment is: projected with the
            // camera it lands on the pixel (the output and gl_Position are one point).
            let (x, y, _) = camera::project(view_proj, 600.0, 400.0, Vec3::new(p[0], p[1], p[2]))
                .expect("in front of the eye");
            let (dx, dy) = (x - (px as f32 + 0.5), y - (py as f32 + 0.5));
            assert!(
                dx.abs() < 0.6 && dy.abs() < 0.6,
                "f{index}: pixel ({px}, {py}) holds ({}, {}, {}), which projects to ({x}, {y})",
                p[0],
                p[1],
                p[2]
            );
            let e = (p[2] as f64 - k as f64 * functions::eval(index, p[0], p[1]) as f64).abs();
            if e > worst {
                (worst, at) = (e, (px, py));
            }
        }
        assert!(
            covered > 600 * 400 / 5,
            "f{index}: only {covered} covered pixels"
        );
        assert!(
            worst <= bound,
            "f{index} k={k} level {level}: pixel {at:?} is {worst:.5} off the surface, over the chord bound {bound:.5}"
        );
    }
    // At level 2 the sombrero is far from its surface: the level-64 bound fails by far.
    let pos = floats(
        &o,
        &scene(
            600,
            400,
            "",
            &[
                "function=6",
                "tess_inner=2",
                "tess_outer=2",
                "camera_phi=40",
            ],
        ),
        Output::Position,
    );
    let worst = pos
        .pixels()
        .filter(|p| p[3] > 0.0 && p[2].abs() < 1.99)
        .map(|p| (p[2] - functions::eval(6, p[0], p[1])).abs() as f64)
        .fold(0f64, f64::max);
    let tight = chord_bound(6, 1.0, 64);
    assert!(
        worst > 10.0 * tight,
        "level 2 is only {worst} off, tight bound {tight}"
    );
    assert!(
        worst <= chord_bound(6, 1.0, 2),
        "level 2 keeps to its own bound"
    );
}

/// E1, counted: in wireframe, every fragment of a grid line parallel to y has the x of its
/// column, so the distinct x values shared by many line fragments are the vertex columns.
fn vertex_columns(o: &relief::capture::Offscreen, level: u32) -> Vec<f32> {
    let sets = [
        format!("tess_inner={level}"),
        format!("tess_outer={level}"),
        "function=0".into(),
        "camera_phi=0.01".into(),
        "wireframe=true".into(),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let pos = floats(o, &scene(600, 600, "", &sets), Output::Position);
    let mut xs: Vec<f32> = pos.pixels().filter(|p| p[3] > 0.0).map(|p| p[0]).collect();
    xs.sort_by(f32::total_cmp);
    let mut columns: Vec<(f32, usize)> = Vec::new();
    for x in xs {
        match columns.last_mut() {
            Some((c, n)) if x - *c < 1e-5 => *n += 1,
            _ => columns.push((x, 1)),
        }
    }
    // A column line crosses the 400-px-wide square: far more than 40 fragments share its x;
    // diagonals and rows share an x by a few fragments at most.
    columns
        .into_iter()
        .filter(|(_, n)| *n > 40)
        .map(|(x, _)| x)
        .collect()
}

#[test]
fn the_vertex_columns_grow_with_the_tessellation_level() {
    let o = offscreen();
    for level in [2, 4, 8, 16] {
        let columns = vertex_columns(&o, level);
        let expected: Vec<f32> = (0..=level)
            .map(|i| -2.0 + 4.0 * i as f32 / level as f32)
            .collect();
        assert_eq!(
            columns.len(),
            expected.len(),
            "level {level}: vertex columns at {columns:?}, expected {expected:?}"
        );
        for (c, e) in columns.iter().zip(&expected) {
            assert!(
                (c - e).abs() < 1e-4,
                "level {level}: column {c}, expected {e}"
            );
        }
    }
}

#[test]
fn clipping_cuts_the_drawn_geometry_at_the_box() {
    let o = offscreen();
    for (index, k) in [(1, 5.0f32), (6, 3.0), (4, 8.0)] {
        let s = scene(
            600,
            400,
            "",
            &[&format!("function={index}"), &format!("z_scale={k}")],
        );
        let pos = floats(&o, &s, Output::Position);
        let covered: Vec<[f32; 3]> = pos
            .pixels()
            .filter(|p| p[3] > 0.0)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        assert!(covered.len() > 1000, "f{index}: something is drawn");
        // The clip planes cut the drawn triangles at |z| = 2 exactly (float32 aside)...
        let max = covered.iter().fold(0f32, |m, p| m.max(p[2].abs()));
        assert!(
            max <= 2.0 + 1e-4,
            "f{index} x{k}: a covered pixel has |z| = {max}"
        );
        // ... and what stays is the surface below the cut, present up to it.
        assert!(
            max > 1.9,
            "f{index} x{k}: the cut surface reaches the clip planes ({max})"
        );
        // No covered pixel shows a part of the surface above the box: where the surface is
        // higher than 2 + its chord bound, the drawn triangles were all cut away.
        let bound = chord_bound(index, k, 40);
        let above = covered
            .iter()
            .filter(|p| (k * functions::eval(index, p[0], p[1])).abs() as f64 > 2.0 + bound)
            .count();
        assert_eq!(
            above, 0,
            "f{index} x{k}: pixels of the surface beyond |z| = 2 + {bound}"
        );
    }
    // The colour image is cut by the clip planes too. From the side (eye at z = 0) the near
    // top edge of the box, z = 2 at depth 8, is 1000·2/8 = 250 px above the centre: nothing
    // may be drawn above it, though the unclipped saddle would rise to z = 10 there.
    let side = color(&o, &scene(900, 600, "x", &["z_scale=5", "camera_phi=90"]));
    let above = side
        .enumerate_pixels()
        .filter(|(_, y, p)| *y < 48 && !is_background(p))
        .count();
    assert_eq!(above, 0, "surface drawn above the clip plane");
    let unclipped_rows = side
        .enumerate_pixels()
        .filter(|(_, y, p)| *y < 60 && !is_background(p))
        .count();
    assert!(
        unclipped_rows > 0,
        "the box edge and the cut surface reach row 50"
    );
}

#[test]
fn wireframe_draws_lines_over_the_filled_area() {
    let o = offscreen();
    let filled = color(&o, &scene(900, 600, "x", &[]));
    let wire = color(&o, &scene(900, 600, "x g", &[]));
    let (mut surface, mut lit) = (0usize, 0usize);
    for (f, w) in filled.pixels().zip(wire.pixels()) {
        if !is_background(f) {
            surface += 1;
            lit += !is_background(w) as usize;
        }
    }
    let fraction = lit as f64 / surface as f64;
    assert!(
        fraction > 0.05 && fraction < 0.8,
        "wireframe covers {fraction:.2} of the filled area"
    );
    // Lines stay on the surface: a line pixel off the filled area touches its silhouette.
    let (w, h) = filled.dimensions();
    let near_filled = |x: u32, y: u32| {
        (x.saturating_sub(1)..=(x + 1).min(w - 1)).any(|i| {
            (y.saturating_sub(1)..=(y + 1).min(h - 1))
                .any(|j| !is_background(filled.get_pixel(i, j)))
        })
    };
    let stray = wire
        .enumerate_pixels()
        .filter(|(x, y, p)| {
            !is_background(p) && is_background(filled.get_pixel(*x, *y)) && !near_filled(*x, *y)
        })
        .count();
    assert_eq!(stray, 0, "wireframe pixels away from the surface");
}

/// The specular highlight: near-white pixels in the middle of the frame, away from the box
/// edges (which are white too).
fn highlight(img: &image::RgbaImage) -> Vec<bool> {
    img.enumerate_pixels()
        .map(|(x, y, p)| {
            (240..660).contains(&x) && (150..450).contains(&y) && p.0[..3].iter().all(|&c| c > 235)
        })
        .collect()
}

/// How much two highlights overlap: |A ∩ B| / |A ∪ B|.
fn overlap(a: &[bool], b: &[bool]) -> f64 {
    let both = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let either = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    both as f64 / either.max(1) as f64
}

#[test]
fn local_viewer_and_directional_lights_move_the_highlight() {
    let o = offscreen();
    let render = |keys: &str| {
        highlight(&color(
            &o,
            &scene(900, 600, keys, &["tess_inner=64", "tess_outer=64"]),
        ))
    };
    let base = render("x");
    let again = render("x");
    let local = render("x w");
    let directional = render("x p");
    for (name, h) in [
        ("base", &base),
        ("localviewer", &local),
        ("directional", &directional),
    ] {
        let n = h.iter().filter(|b| **b).count();
        assert!(n > 200, "{name}: a highlight exists ({n} pixels)");
    }
    assert_eq!(
        overlap(&base, &again),
        1.0,
        "the same scene renders the same highlight"
    );
    let l = overlap(&base, &local);
    let d = overlap(&base, &directional);
    assert!(
        l < 0.5,
        "localviewer leaves the highlight in place (overlap {l:.2})"
    );
    assert!(
        d < 0.5,
        "a directional light leaves the highlight in place (overlap {d:.2})"
    );
}

#[test]
fn keys_and_sets_render_the_same_scene() {
    // `--keys` and `--set` reach the same state, so they render the same frame.
    let o = offscreen();
    let by_keys = color(&o, &scene(300, 200, "f f g i i", &[]));
    let by_sets = color(
        &o,
        &scene(
            300,
            200,
            "",
            &["function=3", "wireframe=true", "tess_inner=42"],
        ),
    );
    assert_eq!(by_keys.as_raw(), by_sets.as_raw());
}

/// A program linked on first use (`render::programs::Linked`) whose sources do not compile:
/// its `get` is the compiler's diagnostic, the same on every call, never a panic.
#[test]
fn a_program_linked_on_first_use_that_fails_is_a_diagnostic() {
    use relief::render::programs::{Kind, Linked, Sources};
    let dir = fresh("render", "lazy-link");
    relief::workspace::Workspace::init(&dir).unwrap();
    let frag = dir.join("shaders/deco.frag");
    let text = std::fs::read_to_string(&frag).unwrap();
    std::fs::write(&frag, format!("{text}\nvoid broken() {{ oops; }}\n")).unwrap();
    let ws = relief::workspace::Workspace::open(&dir).unwrap();
    let headless = relief::gpu::headless::Headless::new().unwrap();
    let sources = Sources::assemble(&ws, Kind::Deco).unwrap();
    let linked = Linked::later(&headless.gpu, std::sync::Arc::new(sources));
    let first = linked.get().err().expect("a compile error").to_string();
    assert!(
        first.contains("deco.frag:") && first.contains("error"),
        "{first}"
    );
    assert_eq!(linked.get().err(), Some(first.as_str()));
}
