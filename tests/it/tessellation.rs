//! Tessellation you can see (docs/tessellation.md): the heat view's colours against the CPU's
//! triangle areas, and adaptive and deviation levels over a grid of patches without a crack at
//! the seams, with a control that breaks the shared-edge rule and must show cracks.

use crate::common;

use common::*;
use glam::{Mat4, Vec2, Vec3, Vec4};
use image::Rgba32FImage;
use relief::render::Output;
use relief::scene::camera::{self, Eye};
use relief::scene::{tess, Scene, Stereo};
use relief::shader_pp::{Loader, PpError};
use relief::workspace::Workspace;

/// `p` in the logical pixels of a viewport of `size`, as the rasteriser places it.
fn to_pixels(view_proj: Mat4, size: Vec2, p: Vec3) -> Vec2 {
    let clip = view_proj * Vec4::from((p, 1.0));
    (Vec2::new(clip.x, clip.y) / clip.w * 0.5 + 0.5) * size
}

fn area(a: Vec2, b: Vec2, c: Vec2) -> f32 {
    let (u, v) = (b - a, c - a);
    0.5 * (u.x * v.y - u.y * v.x).abs()
}

/// The heat colour of a triangle of `area` px², as the 8-bit image stores it.
fn expected_rgb(area: f32) -> [f32; 3] {
    tess::heat_color(tess::heat_t(area)).map(|c| (c * 255.0).round())
}

/// The heat view at fixed levels on the flat square: each triangle is half of a grid cell of
/// side 4/(N·L). A pixel well inside a cell (away from its edges and both diagonals) lies in
/// one triangle of either diagonal the tessellator may choose; its colour must be the ramp's
/// colour of that triangle's area on screen, computed here from the cell's corners and the
/// camera, within one 8-bit step per channel (the ramp is linear between its stops, and the
/// area varies by far less than a step across a triangle).
fn check_heat(o: &relief::capture::Offscreen, s: &Scene, level: u32) -> usize {
    let img = color(o, s);
    let pos = floats(o, s, Output::Position);
    let (w, h) = s.viewport;
    let cells = (s.patches * level) as f32;
    let side = 4.0 / cells;
    let view = s.view();
    let mut checked = 0;
    for (px, py, p) in pos.enumerate_pixels() {
        if p[3] == 0.0 {
            continue;
        }
        let (x, y) = (p[0], p[1]);
        let (fi, fj) = ((x + 2.0) / side, (y + 2.0) / side);
        let (i, j) = (fi.floor(), fj.floor());
        let (u, v) = (fi - i, fj - j);
        let m = 0.12;
        if u < m || u > 1.0 - m || v < m || v > 1.0 - m {
            continue;
        }
        if (u - v).abs() < m || (u + v - 1.0).abs() < m {
            continue;
        }
        // The eye that drew this pixel, its frustum (the full target's) and its viewport.
        let (eye, size) = match s.stereo {
            Stereo::Double if px < w / 2 => (Eye::Left, Vec2::new((w / 2) as f32, h as f32)),
            Stereo::Double => (Eye::Right, Vec2::new((w - w / 2) as f32, h as f32)),
            _ => (Eye::Mono, Vec2::new(w as f32, h as f32)),
        };
        let vp = camera::projection(w as f32, h as f32, eye) * view;
        let corner = |di: f32, dj: f32| {
            let world = Vec3::new(-2.0 + (i + di) * side, -2.0 + (j + dj) * side, 0.0);
            to_pixels(vp, size, world)
        };
        let (c0, c1, c2, c3) = (
            corner(0.0, 0.0),
            corner(1.0, 0.0),
            corner(1.0, 1.0),
            corner(0.0, 1.0),
        );
        // Diagonal c0-c2, or diagonal c1-c3.
        let a = if u > v {
            area(c0, c1, c2)
        } else {
            area(c0, c2, c3)
        };
        let b = if u + v < 1.0 {
            area(c0, c1, c3)
        } else {
            area(c1, c2, c3)
        };
        let got = img.get_pixel(px, py);
        if got.0[..3].iter().all(|&c| c >= 250) {
            continue; // an edge of the white box, drawn in front of the surface
        }
        let matches = |want: [f32; 3]| (0..3).all(|k| (got[k] as f32 - want[k]).abs() <= 1.0);
        assert!(
            matches(expected_rgb(a)) || matches(expected_rgb(b)),
            "{:?} pixel ({px}, {py}) at ({x:.3}, {y:.3}): colour {:?}, expected {:?} ({a:.2} px²) \
             or {:?} ({b:.2} px²)",
            s.stereo,
            &got.0[..3],
            expected_rgb(a),
            expected_rgb(b)
        );
        checked += 1;
    }
    checked
}

#[test]
fn heat_colours_are_the_cpu_areas_of_the_drawn_triangles() {
    let o = offscreen();
    for (sets, level) in [
        (
            vec!["function=flat", "view=heat", "axes=false", "camera_phi=40"],
            6,
        ),
        (
            vec![
                "function=flat",
                "view=heat",
                "axes=false",
                "camera_phi=60",
                "patches=3",
            ],
            4,
        ),
        (
            vec![
                "function=flat",
                "view=heat",
                "axes=false",
                "camera_dist=5",
                "camera_theta=30",
            ],
            12,
        ),
        (
            vec!["function=flat", "view=heat", "axes=false", "stereo=double"],
            8,
        ),
    ] {
        let level_sets = [format!("tess_inner={level}"), format!("tess_outer={level}")];
        let mut all: Vec<&str> = sets.clone();
        all.extend(level_sets.iter().map(String::as_str));
        let mut s = scene(600, 400, "", &all);
        // The light spheres out of sight, so only the surface and the box's white lines show.
        s.lights = [Vec3::new(0.0, 0.0, 500.0); 2];
        let checked = check_heat(&o, &s, level);
        assert!(checked > 5000, "{sets:?}: only {checked} pixels checked");
    }
}

/// Uncovered pixels at patch seams: background between two covered neighbours (left and
/// right, or above and below) that lie on the surface next to each other, on two sides of a
/// seam of the `patches` × `patches` grid, away from the square's rim. A notch where the
/// silhouette runs between pixel centres has its two neighbours in the same patch, and where
/// the surface folds behind itself they are far apart on it; neither counts.
fn cracks(pos: &Rgba32FImage, patches: u32) -> Vec<(u32, u32)> {
    let size = 4.0 / patches as f32;
    let patch = |p: Vec3| (((p.x + 2.0) / size).floor(), ((p.y + 2.0) / size).floor());
    let (w, h) = pos.dimensions();
    let covered = |x: u32, y: u32| {
        let p = pos.get_pixel(x, y);
        (p[3] > 0.0).then(|| Vec3::new(p[0], p[1], p[2]))
    };
    let inside = |p: Vec3| p.x.abs() < 1.95 && p.y.abs() < 1.95;
    let mut out = Vec::new();
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            if covered(x, y).is_some() {
                continue;
            }
            for (a, b) in [
                (covered(x - 1, y), covered(x + 1, y)),
                (covered(x, y - 1), covered(x, y + 1)),
            ] {
                if let (Some(a), Some(b)) = (a, b) {
                    if inside(a) && inside(b) && a.distance(b) < 0.25 && patch(a) != patch(b) {
                        out.push((x, y));
                        break;
                    }
                }
            }
        }
    }
    out
}

/// The views the crack test looks from: distances, heights and sides.
const VIEWS: [[&str; 3]; 5] = [
    ["camera_dist=5", "camera_phi=40", "camera_theta=0"],
    ["camera_dist=8", "camera_phi=65", "camera_theta=30"],
    ["camera_dist=14", "camera_phi=80", "camera_theta=-50"],
    ["camera_dist=3.5", "camera_phi=30", "camera_theta=120"],
    ["camera_dist=16", "camera_phi=55", "camera_theta=200"],
];

/// The sombrero on 8×8 patches from `view`, in the mode that `knob` (tess_pixels=P or
/// tess_deviation=D) belongs to.
fn adaptive_scene(view: &[&str], knob: &str) -> Scene {
    let mode = if knob.starts_with("tess_deviation") {
        "tess_mode=deviation"
    } else {
        "tess_mode=adaptive"
    };
    let mut sets = vec![
        "function=sombrero",
        "z_scale=1",
        "patches=8",
        mode,
        "axes=false",
        knob,
    ];
    sets.extend_from_slice(view);
    scene(600, 400, "", &sets)
}

/// The repo's shaders with one text replaced in one file (the control below).
struct Mutated {
    ws: Workspace,
    file: &'static str,
    from: &'static str,
    to: &'static str,
}

impl Loader for Mutated {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        let (text, shown) = self.ws.load(name)?;
        if name != self.file {
            return Ok((text, shown));
        }
        assert_eq!(
            text.matches(self.from).count(),
            1,
            "{name} holds {:?}",
            self.from
        );
        Ok((text.replacen(self.from, self.to, 1), shown))
    }
}

#[test]
fn adaptive_and_deviation_patches_leave_no_crack_at_the_seams() {
    let mut o = offscreen();
    let mut total = 0usize;
    for view in VIEWS {
        for pixels in [
            "tess_pixels=8",
            "tess_pixels=32",
            "tess_deviation=0.25",
            "tess_deviation=2",
        ] {
            let s = adaptive_scene(&view, pixels);
            let pos = floats(&o, &s, Output::Position);
            let covered = pos.pixels().filter(|p| p[3] > 0.0).count();
            assert!(covered > 2000, "{view:?} {pixels}: only {covered} pixels");
            let found = cracks(&pos, s.patches);
            for &(x, y) in found.iter().take(3) {
                let around: Vec<[f32; 4]> = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                    .iter()
                    .map(|&(a, b)| pos.get_pixel(a, b).0)
                    .collect();
                eprintln!("crack at ({x}, {y}): neighbours {around:?}");
            }
            assert!(
                found.is_empty(),
                "{view:?} {pixels}: {} uncovered pixels inside the surface, first at {:?}",
                found.len(),
                &found[..found.len().min(5)]
            );
            total += covered;
        }
    }
    assert!(total > 100_000);

    // The control: one patch's right edge one level finer than its neighbour's left edge (the
    // same edge) must leave cracks, or the check above could not see any.
    let mut ws = Workspace::open(env!("CARGO_MANIFEST_DIR")).unwrap();
    ws.load_scripts().unwrap();
    let mutated = Mutated {
        ws,
        file: "surface.tesc",
        from: "float right = tcsEdge[2];",
        to: "float right = tcsEdge[2] + 1.0;",
    };
    o.builder
        .refresh(&o.headless.gpu, &mut o.renderer, &mutated, false)
        .expect("the control's shaders build");
    let broken: usize = VIEWS
        .iter()
        .map(|view| {
            let s = adaptive_scene(view, "tess_pixels=32");
            cracks(&floats(&o, &s, Output::Position), s.patches).len()
        })
        .sum();
    assert!(
        broken > 0,
        "levels that disagree at a seam left no crack: the check is blind"
    );
    eprintln!("control: {broken} crack pixels with mismatched edge levels");
}
