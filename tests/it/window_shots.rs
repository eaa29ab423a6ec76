//! The window's screenshots are `relief shot`'s frames: F12 and a timeline's `screenshot(name)`
//! in the real window (under an own Xvfb, keys through xdotool) write the PNG that `relief
//! shot SCRIPT --time T` renders for the same moment, captions included, within the goldens'
//! tolerance; and that PNG is what the window shows (README, "Keys and mouse": F12).
//!
//! The script's scene is static and its caption stays for 600 s, so any moment after 0.5 s
//! is the same frame: the test needs no timing.

use crate::common::x11;
use crate::common::xvfb;

use image::RgbaImage;
use relief::capture::golden;
use std::path::Path;
use x11::{TempWorkspace, Window};
use xvfb::{require_tools, Xvfb};

const SCRIPT: &str = "caption(\"F12 keeps the caption\", 600);\nwait(0.5);\nscreenshot(\"timeline\");\nwait(599.5);\n";

fn png(path: &Path) -> RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_rgba8()
}

/// Compares with the goldens' default tolerance; the numbers when they differ.
fn same(actual: &RgbaImage, expected: &RgbaImage) -> Result<String, String> {
    let tolerance = Default::default();
    let (c, _) = golden::compare(actual, expected, &tolerance).map_err(|e| e.to_string())?;
    if c.passes(&tolerance) {
        Ok(c.to_string())
    } else {
        Err(c.to_string())
    }
}

#[test]
fn f12_and_timeline_screenshots_in_the_window_equal_relief_shot_with_captions() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("shots");
    let script = ws.0.join("S.rhai");
    std::fs::write(&script, SCRIPT).unwrap();
    let mut win = Window::open_with(&x, &ws.0, "window-shots", &["S.rhai"]);
    let script = script.to_str().unwrap();
    let at_5 = win.shot("t5", &[script, "--time", "5"]);
    let at_half = win.shot("t0.5", &[script, "--time", "0.5"]);
    let plain = win.shot("plain", &[]);

    // The timeline's screenshot("timeline") fires at 0.5 s and is written to the workspace.
    win.wait_stderr("saving timeline.png", |l| {
        l.starts_with("relief: saved") && l.ends_with("timeline.png")
    });
    let shown = win.settle(None, "window");
    win.keys(&["F12"]);
    win.wait_stderr("saving relief-001.png", |l| {
        l.starts_with("relief: saved") && l.ends_with("relief-001.png")
    });

    let (at_5, at_half, plain) = (at_5.image(), at_half.image(), plain.image());
    let (at_5, at_half) = (
        image::DynamicImage::ImageRgb8(at_5).into_rgba8(),
        image::DynamicImage::ImageRgb8(at_half).into_rgba8(),
    );
    let plain = image::DynamicImage::ImageRgb8(plain).into_rgba8();
    // The comparison has teeth: the caption alone makes the shot differ from the plain one.
    let without = same(&at_5, &plain);
    assert!(
        without.is_err(),
        "the captioned shot differs from the caption-less default one: {without:?}"
    );

    let f12 = png(&ws.0.join("relief-001.png"));
    let timeline = png(&ws.0.join("timeline.png"));
    for (what, img) in [("F12", &f12), ("screenshot(\"timeline\")", &timeline)] {
        win.save(
            &image::DynamicImage::ImageRgba8(img.clone()).into_rgb8(),
            what,
        );
    }
    match same(&f12, &at_5) {
        Ok(c) => eprintln!("window-shots: F12 vs relief shot --time 5: {c}"),
        Err(c) => panic!(
            "F12's relief-001.png is not `relief shot S.rhai --time 5` (the caption?): {c}{}",
            win.stderr()
        ),
    }
    match same(&timeline, &at_half) {
        Ok(c) => eprintln!("window-shots: timeline.png vs relief shot --time 0.5: {c}"),
        Err(c) => panic!(
            "the window's timeline.png is not `relief shot S.rhai --time 0.5` (the caption?): {c}{}",
            win.stderr()
        ),
    }
    // And F12 wrote what the window shows, caption and all.
    let f12_rgb = image::DynamicImage::ImageRgba8(f12).into_rgb8();
    win.assert_same(&shown, &f12_rgb, "the window = its F12 PNG");

    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}
