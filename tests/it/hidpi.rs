//! HiDPI: a window at scale factor 2 (a Retina screen, 200 % Windows scaling) shows the
//! picture of a scale-1 window, only sharper. The real window runs under Xvfb with
//! `WINIT_X11_SCALE_FACTOR` forced to 1 and to 2 (the harness of tests/it/e2e/, in
//! tests/it/common/x11.rs and xvfb.rs); its 1800x1200 frames, averaged 2x2 down to 900x600, must match the
//! 900x600 ones after the same steps in logical pixels (a left-drag orbit, a right-click light
//! move, double stereo). A headless pair checks the renderer and the captions alone.
//!
//! The tolerance, from what a 2x2 mean of a picture sampled twice as densely can differ by:
//! - Away from edges the shading is smooth, so the mean of four samples ±¼ px around a pixel
//!   centre equals the centre sample to within the local curvature: a few levels at most.
//!   So outside the scale-1 frame's edges (a pixel whose 3x3 neighbourhood spans more than
//!   `EDGE_LEVELS`, dilated by one pixel), at most `INTERIOR_BAD` of the pixels may be off by
//!   more than `SAME_LEVELS`.
//! - On edges (silhouettes, the box's and axes' lines, which keep their device-pixel width,
//!   caption glyphs rasterised at twice the size) the mean is a coverage value and may differ
//!   by up to the full contrast: those pixels are not held to a level, only counted.
//!
//! A half-size surface (the projection counting device pixels) moves every silhouette by tens
//! of pixels: thousands of interior pixels change, far over the bound.

use crate::common;
use crate::common::x11;
use crate::common::xvfb;

use image::{Rgb, RgbImage};
use relief::caption::CaptionPainter;
use relief::capture::render_captioned;
use relief::scene::Command;
use x11::{TempWorkspace, Window, SAME_LEVELS};
use xvfb::{require_tools, Xvfb};

/// A pixel is on an edge when its 3x3 neighbourhood spans more than this in some channel (10%).
const EDGE_LEVELS: u8 = 24;
/// The fraction of non-edge pixels allowed off by more than `SAME_LEVELS` (0.1%: 540 px).
const INTERIOR_BAD: f64 = 0.001;
/// Logical size of the window.
const W: u32 = 900;
const H: u32 = 600;

/// The mean of each 2x2 block: the exact area average of a twice-as-dense frame. (The
/// `image` crate's Triangle resize at ½ is a 4-tap [1 3 3 1]/8 filter that also blurs over
/// the neighbours, which would double every edge difference.)
fn half(img: &RgbImage) -> RgbImage {
    let (w, h) = (img.width() / 2, img.height() / 2);
    RgbImage::from_fn(w, h, |x, y| {
        let mut sum = [0u32; 3];
        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let p = img.get_pixel(2 * x + dx, 2 * y + dy);
            for c in 0..3 {
                sum[c] += p[c] as u32;
            }
        }
        Rgb(sum.map(|s| ((s + 2) / 4) as u8))
    })
}

/// The scale-1 frame's edges (see the module's tolerance), dilated by one pixel.
fn edges(img: &RgbImage) -> Vec<bool> {
    let (w, h) = img.dimensions();
    let at = |x: i64, y: i64| {
        let (x, y) = (x.clamp(0, w as i64 - 1), y.clamp(0, h as i64 - 1));
        img.get_pixel(x as u32, y as u32)
    };
    let span = |x: i64, y: i64, r: i64| {
        (0..3).any(|c| {
            let (mut lo, mut hi) = (255u8, 0u8);
            for dy in -r..=r {
                for dx in -r..=r {
                    let v = at(x + dx, y + dy)[c];
                    (lo, hi) = (lo.min(v), hi.max(v));
                }
            }
            hi - lo > EDGE_LEVELS
        })
    };
    // A 5x5 span is the 3x3 edge test dilated by one pixel.
    (0..h as i64)
        .flat_map(|y| (0..w as i64).map(move |x| (x, y)))
        .map(|(x, y)| span(x, y, 2))
        .collect()
}

#[derive(Debug)]
struct Diff {
    edge_px: usize,
    interior_px: usize,
    /// Interior pixels off by more than `SAME_LEVELS`.
    interior_bad: usize,
    /// Edge pixels off by more than `SAME_LEVELS` (not bounded, reported).
    edge_bad: usize,
    /// The largest channel difference in the interior.
    interior_max: u8,
}

fn diff(scale1: &RgbImage, scale2: &RgbImage) -> (Diff, RgbImage) {
    let down = half(scale2);
    assert_eq!(down.dimensions(), scale1.dimensions(), "frame sizes");
    let edge = edges(scale1);
    let mut d = Diff {
        edge_px: 0,
        interior_px: 0,
        interior_bad: 0,
        edge_bad: 0,
        interior_max: 0,
    };
    for (i, (p, q)) in scale1.pixels().zip(down.pixels()).enumerate() {
        let off = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap();
        let bad = off > SAME_LEVELS;
        if edge[i] {
            d.edge_px += 1;
            d.edge_bad += bad as usize;
        } else {
            d.interior_px += 1;
            d.interior_bad += bad as usize;
            d.interior_max = d.interior_max.max(off);
        }
    }
    (d, down)
}

/// Asserts the scale-2 frame is the scale-1 one, sharper; saves the pair on failure.
fn assert_same_picture(scale1: &RgbImage, scale2: &RgbImage, dir: &std::path::Path, what: &str) {
    let (d, down) = diff(scale1, scale2);
    eprintln!("hidpi: {what}: {d:?}");
    let allowed = (d.interior_px as f64 * INTERIOR_BAD) as usize;
    if d.interior_bad > allowed {
        std::fs::create_dir_all(dir).unwrap();
        let slug: String = what
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
            .collect();
        let (a, b) = (
            dir.join(format!("{slug}.scale1.png")),
            dir.join(format!("{slug}.scale2-halved.png")),
        );
        scale1.save(&a).unwrap();
        down.save(&b).unwrap();
        panic!(
            "{what}: {} of {} pixels away from edges differ by more than {SAME_LEVELS} levels \
             (allowed {allowed}): the scale-2 frame is not the scale-1 picture; see {} and {}",
            d.interior_bad,
            d.interior_px,
            a.display(),
            b.display()
        );
    }
}

fn out_dir(test: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("hidpi")
        .join(test)
}

#[test]
fn a_scale_2_frame_with_captions_is_the_scale_1_frame_sharper() {
    let o = common::offscreen();
    let gpu = o.gpu();
    let mut captions = CaptionPainter::new(gpu).unwrap();
    let lines = ["HiDPI: the same caption, sharper"];
    let dir = out_dir("headless");
    for stereo in ["mono", "double"] {
        let set = format!("stereo={stereo}");
        let one = common::scene(W, H, "", &[&set]);
        let mut two = common::scene(2 * W, 2 * H, "", &[&set]);
        two.apply(Command::Scale(2.0));
        let mut frame = |s| {
            let img = render_captioned(gpu, &o.renderer, s, &mut captions, &lines).unwrap();
            image::DynamicImage::ImageRgba8(img).into_rgb8()
        };
        let (a, b) = (frame(&one), frame(&two));
        assert_eq!(b.dimensions(), (2 * W, 2 * H));
        assert_same_picture(&a, &b, &dir, &format!("headless {stereo}"));
    }
}

/// A caption that stays for the whole test (the timeline is paused with SPACE at once).
const CAPTION: &str = "caption(\"HiDPI: the same caption, sharper\", 600);\n";

/// The window at `scale` through the same steps in logical pixels; the settled frames.
fn window_steps(scale: u32) -> (Vec<(&'static str, RgbImage)>, Option<RgbImage>) {
    // 1800x1200 must fit on the screen for `import` to capture all of it.
    let x = Xvfb::start_screen("1920x1280");
    let ws = TempWorkspace::init(&format!("hidpi-{scale}"));
    std::fs::write(ws.0.join("T.rhai"), CAPTION).unwrap();
    let test = format!("hidpi-scale{scale}");
    let factor = scale.to_string();
    let mut win = Window::open_env(
        &x,
        &ws.0,
        &test,
        &["T.rhai"],
        &[("WINIT_X11_SCALE_FACTOR", &factor)],
    );
    // At scale 1, the θ a 90 px drag must give, rendered headless.
    let script = ws.0.join("T.rhai").display().to_string();
    let shot = (scale == 1).then(|| win.shot("orbit", &[&script, "--set", "camera_theta=-120"]));
    let at = |x: u32, y: u32| ((x * scale) as i32, (y * scale) as i32);
    let mut frames = Vec::new();
    let start = win.settle(None, "start");
    assert_eq!(
        start.dimensions(),
        (W * scale, H * scale),
        "a {W}x{H} window at scale {scale} has {scale}x the device pixels"
    );
    // Pause the timeline so the frame holds still (the caption stays).
    win.keys(&["space"]);
    win.wait_stderr("timeline paused", |l| l.contains("timeline paused"));
    frames.push(("start", start));

    // A left drag of 90 logical px: θ −= 30°.
    let (x0, y0) = at(450, 300);
    let (x1, _) = at(540, 300);
    win.pointer(x0, y0);
    win.xdo(&["mousedown", "1"]);
    win.pointer(x1, y0);
    win.xdo(&["mouseup", "1"]);
    let orbit = win.settle(Some(&frames[0].1), "drag-orbit");
    frames.push(("left drag 90 logical px", orbit));

    // Right click: the nearest light goes under the cursor.
    let (cx, cy) = at(420, 110);
    win.pointer(cx, cy);
    win.xdo(&["click", "3"]);
    let light = win.settle(Some(&frames[1].1), "right-click");
    frames.push(("right click at (420, 110)", light));

    // Double stereo, and a right click in its right half.
    win.keys(&["s", "s"]);
    let double = win.settle(Some(&frames[2].1), "double");
    frames.push(("double stereo", double));
    let (cx, cy) = at(640, 130);
    win.pointer(cx, cy);
    win.xdo(&["click", "3"]);
    let right = win.settle(Some(&frames[3].1), "double-right-click");
    frames.push(("double stereo, right click at (640, 130)", right));

    let status = win.quit("q");
    assert!(status.success(), "q exits 0: {status}");
    (frames, shot.map(|s| s.image()))
}

#[test]
fn the_window_at_scale_2_shows_the_scale_1_picture_and_the_mouse_counts_logical_pixels() {
    require_tools();
    let (one, shot) = window_steps(1);
    let (two, _) = window_steps(2);
    let dir = out_dir("window");
    for ((what, a), (_, b)) in one.iter().zip(&two) {
        assert_same_picture(a, b, &dir, what);
    }
    // θ after the drag is the one a 90 px drag gives at scale 1 (−90 − 90/3).
    let shot = shot.expect("the scale-1 run renders the reference");
    assert_same_picture(
        &shot,
        &two[1].1,
        &dir,
        "scale-2 drag = shot camera_theta=-120",
    );
}
