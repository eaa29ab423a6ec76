//! Headless render tests (no display, no GPU needed: Mesa llvmpipe through EGL).
//!
//! Goldens catch what a picture shows; the numeric tests read the float32 position and
//! normal outputs and compare every covered pixel with the CPU evaluation of the function.

mod common;

use common::*;
use relief::render::Output;
use relief::scene::functions;

/// The analytic normal of z = k·F(x, y) in the convention of SPEC §1 (z component −1).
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
fn positions_and_normals_match_the_cpu_functions() {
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
        let pos = floats(&o, &s, Output::Position);
        let nor = floats(&o, &s, Output::Normal);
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

#[test]
fn clipping_keeps_every_covered_pixel_inside_the_box() {
    let o = offscreen();
    for (index, k) in [(1, 5.0), (6, 3.0), (4, 8.0)] {
        let s = scene(
            600,
            400,
            "",
            &[&format!("function={index}"), &format!("z_scale={k}")],
        );
        let pos = floats(&o, &s, Output::Position);
        let zs: Vec<f32> = pos.pixels().filter(|p| p[3] > 0.0).map(|p| p[2]).collect();
        assert!(zs.len() > 1000, "f{index}: something is drawn");
        let max = zs.iter().fold(0f32, |m, z| m.max(z.abs()));
        assert!(max <= 2.0, "f{index} x{k}: a covered pixel has |z| = {max}");
        assert!(
            max > 1.9,
            "f{index} x{k}: the surface reaches the clip planes ({max})"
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
