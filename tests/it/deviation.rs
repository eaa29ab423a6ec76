//! Deviation-mode tessellation (docs/tessellation.md): the triangles drawn
//! against a CPU model of the levels, and the mode's promise, fewer triangles than fixed 64
//! at the same worst error on screen, measured on the position output.

use crate::common;

use common::*;
use glam::{DMat4, DVec2, DVec4, Mat4, Vec3, Vec4};
use relief::render::Output;
use relief::scene::camera::{self, Eye};
use relief::scene::{functions, Scene};

/// Samples along an edge, as surface.tesc's EDGE_STEPS.
const EDGE_STEPS: usize = 8;

/// The level surface.tesc's deviationLevel gives the edge from world (x, y) `a` to `b`,
/// before rounding: here in f64, from the CPU's surface. The curve's clip-space second
/// differences, projected at their middle sample, give the largest on-screen second
/// difference d; a chord over 1/n of the edge leaves the curve by d / (8 s² n²) (s = 1/8),
/// so the level is the n at which that is tess_deviation.
fn deviation_level(s: &Scene, vp: DMat4, size: DVec2, a: DVec2, b: DVec2) -> f64 {
    let clip = |k: usize| {
        let p = a + (b - a) * (k as f64 / EDGE_STEPS as f64);
        let z = s.z_scale as f64 * functions::eval(s.function, p.x as f32, p.y as f32) as f64;
        vp * DVec4::new(p.x, p.y, z, 1.0)
    };
    let mut d = 0f64;
    for k in 1..EDGE_STEPS {
        let (p0, p1, p2) = (clip(k - 1), clip(k), clip(k + 1));
        let dd = p0 - 2.0 * p1 + p2;
        // As the shader: a sample behind the eye counts as just in front of it.
        let w = p1.w.max(1e-3);
        let diff =
            (dd.truncate().truncate() - p1.truncate().truncate() / w * dd.w) / w * 0.5 * size;
        d = d.max(diff.length());
    }
    let s2 = 1.0 / (EDGE_STEPS * EDGE_STEPS) as f64;
    (d / (8.0 * s2 * s.tess_deviation as f64)).sqrt()
}

/// The triangles the tessellator makes of one quad patch with outer levels (left, bottom,
/// right, top) and inner levels (along u, along v), at integer levels and equal spacing
/// (GLSL 4.1, 11.2.2.2): all ones give one quad, 2 triangles. Otherwise an inner level of 1
/// counts as 2; the inner grid has (A-2)(B-2) quads, and each outer edge's strip joins its
/// o segments to the inner ring's A-2 (or B-2): o + A-2 triangles.
fn quad_triangles(outer: [u32; 4], inner: [u32; 2]) -> u64 {
    if outer.iter().chain(&inner).all(|&l| l == 1) {
        return 2;
    }
    let (a, b) = (inner[0].max(2) as u64 - 2, inner[1].max(2) as u64 - 2);
    let sum: u64 = outer.iter().map(|&o| o as u64).sum();
    2 * a * b + sum + 2 * a + 2 * b
}

/// The triangles deviation mode should draw for `s`, from the CPU's levels (each inner level
/// the largest of its two edges and the patch's middle line that runs its way): the lowest
/// and highest counts, where a level within 1e-4 of a whole number may round either way on
/// the GPU's floats.
fn expected_triangles(s: &Scene) -> (u64, u64) {
    let (w, h) = s.viewport;
    let size = DVec2::new(w as f64, h as f64);
    let vp = (camera::projection(w as f32, h as f32, Eye::Mono) * s.view()).as_dmat4();
    let n = s.patches;
    let corner = |i: u32, j: u32| {
        DVec2::new(
            -2.0 + 4.0 * i as f64 / n as f64,
            -2.0 + 4.0 * j as f64 / n as f64,
        )
    };
    let round = |x: f64, slack: f64| ((x + slack).ceil()).clamp(1.0, 64.0) as u32;
    let (mut lo, mut hi) = (0, 0);
    for j in 0..n {
        for i in 0..n {
            let (c0, c1, c2, c3) = (
                corner(i, j),
                corner(i + 1, j),
                corner(i + 1, j + 1),
                corner(i, j + 1),
            );
            let levels = [
                deviation_level(s, vp, size, c0, c3), // left, u = 0
                deviation_level(s, vp, size, c0, c1), // bottom, v = 0
                deviation_level(s, vp, size, c1, c2), // right, u = 1
                deviation_level(s, vp, size, c3, c2), // top, v = 1
            ];
            // The middle lines v = ½ (along u) and u = ½ (along v), for the inner levels.
            let along_u = deviation_level(s, vp, size, (c0 + c3) / 2.0, (c1 + c2) / 2.0);
            let along_v = deviation_level(s, vp, size, (c0 + c1) / 2.0, (c3 + c2) / 2.0);
            for (slack, total) in [(-1e-4, &mut lo), (1e-4, &mut hi)] {
                let o = levels.map(|l| round(l, slack));
                let (mu, mv) = (round(along_u, slack), round(along_v, slack));
                *total += quad_triangles(o, [o[1].max(o[3]).max(mu), o[0].max(o[2]).max(mv)]);
            }
        }
    }
    (lo, hi)
}

#[test]
fn the_triangle_formula_gives_e1() {
    for l in 1..=64 {
        assert_eq!(
            quad_triangles([l; 4], [l; 2]),
            2 * (l as u64).pow(2),
            "level {l}"
        );
    }
}

fn deviation_scene(function: &str, view: &[&str], extra: &[&str]) -> Scene {
    let f = format!("function={function}");
    let mut sets = vec![f.as_str(), "tess_mode=deviation", "axes=false"];
    sets.extend_from_slice(view);
    sets.extend_from_slice(extra);
    scene(600, 400, "", &sets)
}

/// The primitives the GPU counted for one frame of `s`.
fn drawn_triangles(o: &relief::capture::Offscreen, s: &Scene) -> u64 {
    o.renderer.enable_stats(o.gpu());
    color(o, s);
    o.renderer
        .wait_stats()
        .expect("a primitives query")
        .primitives
}

#[test]
fn deviation_levels_are_the_cpu_levels() {
    let o = offscreen();
    let views: [&[&str]; 4] = [
        &["camera_dist=5", "camera_phi=40"],
        &["camera_dist=8", "camera_phi=65", "camera_theta=30"],
        &["camera_dist=3.5", "camera_phi=30", "camera_theta=120"],
        &["camera_dist=16", "camera_phi=55", "camera_theta=200"],
    ];
    let mut exact = 0;
    let mut cases = 0;
    for function in ["sombrero", "ripples", "saddle"] {
        for view in views {
            for extra in [
                &["patches=8"][..],
                &["patches=3", "tess_deviation=0.05"],
                &["patches=16", "tess_deviation=1.5", "z_scale=2"],
            ] {
                let s = deviation_scene(function, view, extra);
                let drawn = drawn_triangles(&o, &s);
                let (lo, hi) = expected_triangles(&s);
                assert!(
                    (lo..=hi).contains(&drawn),
                    "{function} {view:?} {extra:?}: drew {drawn} triangles, the CPU's levels give {lo}..={hi}"
                );
                exact += usize::from(lo == hi);
                cases += 1;
            }
        }
    }
    eprintln!("{exact} of {cases} cases without a level at a rounding edge");
    assert!(
        exact * 2 > cases,
        "only {exact} of {cases} cases were exact"
    );
}

/// The worst on-screen distance, over every covered pixel, between the drawn point and the
/// CPU surface's point at the same (x, y): the error the benchmark compares.
fn worst_error_px(o: &relief::capture::Offscreen, s: &Scene) -> f32 {
    let pos = floats(o, s, Output::Position);
    let (w, h) = s.viewport;
    let vp: Mat4 = camera::projection(w as f32, h as f32, Eye::Mono) * s.view();
    let px = |p: Vec3| {
        let c = vp * Vec4::from((p, 1.0));
        glam::Vec2::new(c.x, c.y) / c.w * 0.5 * glam::Vec2::new(w as f32, h as f32)
    };
    let mut worst = 0f32;
    for p in pos.pixels().filter(|p| p[3] > 0.0) {
        let drawn = Vec3::new(p[0], p[1], p[2]);
        let z = s.z_scale * functions::eval(s.function, p[0], p[1]);
        worst = worst.max(px(drawn).distance(px(Vec3::new(p[0], p[1], z))));
    }
    worst
}

#[test]
fn far_away_deviation_needs_half_the_triangles_of_fixed_64_for_its_error() {
    let o = offscreen();
    let view = ["camera_dist=16", "camera_phi=55"];
    let fixed = deviation_scene(
        "sombrero",
        &view,
        &["tess_mode=fixed", "tess_inner=64", "tess_outer=64"],
    );
    let fixed_err = worst_error_px(&o, &fixed);
    let fixed_n = drawn_triangles(&o, &fixed);
    assert_eq!(fixed_n, 2 * 64 * 64, "E1 at level 64");
    let dev = deviation_scene("sombrero", &view, &["patches=16", "tess_deviation=0.2"]);
    let dev_err = worst_error_px(&o, &dev);
    let dev_n = drawn_triangles(&o, &dev);
    eprintln!("fixed 64: {fixed_n} triangles, {fixed_err:.3} px; deviation 0.2 on 16×16: {dev_n}, {dev_err:.3} px");
    assert!(
        dev_err <= fixed_err,
        "deviation's worst error {dev_err} px is above fixed 64's {fixed_err} px"
    );
    assert!(
        2 * dev_n <= fixed_n,
        "deviation drew {dev_n} triangles, more than half of fixed 64's {fixed_n}"
    );
    // The knob is what it says on the edges; inside the triangles the error grows with the
    // surface's twist across the diagonals, which the edges cannot see: within 4 × here.
    assert!(dev_err <= 4.0 * dev.tess_deviation, "{dev_err} px");
}
