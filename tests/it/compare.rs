//! Key r's views through `relief shot --view` (src/session/canvas.rs): the reference is the
//! built-in solution drawn from the same scene, whatever the workspace's shaders; the
//! difference is, outside its legend, the heat of the largest channel difference of the
//! two frames, recomputed here from `yours` and `reference` shots.

use crate::common;

use image::RgbaImage;
use relief::scene::compare::DIFFERENCE_FULL;
use relief::scene::tess::heat_color;
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::process::Command;

fn fresh(name: &str) -> PathBuf {
    common::fresh("compare", name)
}

/// `relief shot` of the function-2 scene at level 32 in `root`, with `args`.
fn shot(root: &Path, out: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(["shot", "--size", "450x300", "--keys", "f f"])
        .args(["--set", "tess_inner=32", "--set", "tess_outer=32"])
        .arg("--root")
        .arg(root)
        .arg("-o")
        .arg(out)
        .args(args)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .expect("run relief")
}

fn image(root: &Path, name: &str, args: &[&str]) -> RgbaImage {
    let out = root.join(format!("{name}.png"));
    let run = shot(root, &out, args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    image::open(&out).unwrap().into_rgba8()
}

/// The legend's box: the top centre, as `caption::legend` lays it out (generously: the
/// top rows, all across, since the box is about as wide as a 450-pixel frame).
fn in_legend(_x: u32, y: u32, _w: u32) -> bool {
    y < 90
}

#[test]
fn the_reference_is_the_built_in_solution_and_the_difference_its_heat() {
    let reference = fresh("reference");
    Workspace::init(&reference).unwrap();
    let starter = fresh("starter");
    crate::common::init_starter(&starter);

    let theirs = image(&reference, "yours", &[]);
    let mine = image(&starter, "yours", &[]);
    assert_ne!(
        mine, theirs,
        "the starter draws a flat square, the reference does not"
    );
    // The reference view, in the starter, is the reference workspace's own picture.
    assert_eq!(
        image(&starter, "reference", &["--view", "reference"]),
        theirs
    );
    assert_eq!(
        image(&reference, "reference", &["--set", "compare=reference"]),
        theirs
    );

    let heat = image(&starter, "difference", &["--view", "difference"]);
    let ramp =
        |d: u8| heat_color(d as f32 / DIFFERENCE_FULL as f32).map(|c| (c * 255.0).round() as u8);
    let (w, h) = heat.dimensions();
    let mut bright = 0;
    for y in 0..h {
        for x in 0..w {
            if in_legend(x, y, w) {
                continue;
            }
            let (a, b) = (mine.get_pixel(x, y), theirs.get_pixel(x, y));
            let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
            bright += (d >= DIFFERENCE_FULL) as usize;
            assert_eq!(
                heat.get_pixel(x, y).0[..3],
                ramp(d),
                "at ({x}, {y}), difference {d}"
            );
        }
    }
    assert!(
        bright > 1000,
        "the displaced surface differs: {bright} pixels at the bright end"
    );
    // The legend is drawn over the heat.
    let legend_pixels = (0..90)
        .flat_map(|y| (w / 2 - 150..w / 2 + 150).map(move |x| (x, y)))
        .filter(|&(x, y)| heat.get_pixel(x, y).0[..3] != ramp(0))
        .count();
    assert!(legend_pixels > 1000, "{legend_pixels} legend pixels");

    // In the reference, the difference is nothing at all.
    let none = image(&reference, "difference", &["--view", "difference"]);
    for (x, y, p) in none.enumerate_pixels() {
        if !in_legend(x, y, w) {
            assert_eq!(p.0[..3], ramp(0), "at ({x}, {y})");
        }
    }
}

#[test]
fn a_view_with_a_numeric_output_is_one_line_and_exit_2() {
    let dir = fresh("aov");
    Workspace::init(&dir).unwrap();
    let run = shot(
        &dir,
        &dir.join("p.exr"),
        &["--aov", "position", "--view", "difference"],
    );
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("--view difference") && err.contains("--aov"),
        "{err}"
    );
    let run = shot(&dir, &dir.join("x.png"), &["--set", "compare=theirs"]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(
        err.contains("compare") && err.contains("yours, reference or difference"),
        "{err}"
    );
}
