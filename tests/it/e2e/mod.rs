//! End to end: the real `relief` window under Xvfb, driven by real X events (xdotool) and
//! checked on screenshots of it (ImageMagick's `import`).
//!
//! Each test starts its own Xvfb on a free display (:90 and up), a temp workspace made by
//! `relief init`, and `relief --root WS`. After every event it polls screenshots until the
//! frame has changed and then holds still, and asserts on the pixels: against a `relief shot`
//! of the same state (the window must show the very frame the headless path renders) and on
//! what the step means (wireframe lets the background through, bricks are red, anaglyph
//! separates the eyes by channel, the light goes where the cursor is, ...).
//!
//! Needs Xvfb, xdotool and ImageMagick (`apt-get install xvfb xdotool imagemagick`); without
//! them the tests fail with that line, they never skip. Every frame a test looked at is left
//! in `target/tmp/e2e/<test>/` (as PNG) to look at.
//!
//! This file holds the default scene's keys and mouse; the pixel checks, the live errors
//! and the timeline are its modules.

use crate::common::x11;
use crate::common::xvfb;

use image::RgbImage;
use std::process::Command;
use std::time::{Duration, Instant};
use x11::{differing, relief_bin, TempWorkspace, Window, STEP_TIMEOUT};
use xvfb::{require_tools, Xvfb};

mod builds;
mod live_errors;
mod pace;
mod pixels;
mod steps;
mod timeline;

use pixels::*;

const W: u32 = 900;
const H: u32 = 600;
/// The clear colour (0.2, 0.2, 0.2) in 8 bits.
const BG: [u8; 3] = [51, 51, 51];

/// Whether `line` is one of the window's frames (`relief::app::frame=trace`).
fn is_frame(line: &str) -> bool {
    line.contains("frame presented")
}

/// The frames relief logged in `lines`, each with the milliseconds since the frame before
/// it, as relief measured them (none for the window's first).
fn frames(lines: &[String]) -> Vec<Option<f64>> {
    lines
        .iter()
        .filter_map(|l| l.split_once("frame presented"))
        .map(|(_, rest)| {
            let rest = rest.trim();
            (!rest.is_empty()).then(|| {
                rest.strip_suffix(" ms after the last")
                    .and_then(|ms| ms.parse().ok())
                    .unwrap_or_else(|| panic!("a frame line with no time: {rest:?}"))
            })
        })
        .collect()
}

/// Whether `line` is one of the window's 100 ms wakes while a save builds
/// (`relief::app::reload=trace`).
fn is_build_tick(line: &str) -> bool {
    line.ends_with("build tick")
}

/// Waits (up to `timeout`) for the line in which relief says an F9 recording ended
/// (`relief: recorded N frames to DIR`), and returns N and the line.
fn recording_end(win: &Window, timeout: Duration) -> (usize, String) {
    let line = win.wait_stderr_within("the recording's end", timeout, |l| {
        l.contains("recorded ") && l.contains(" frames to")
    });
    let n = line
        .split_whitespace()
        .skip_while(|w| *w != "recorded")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("F9: no frame count in {line:?}"));
    (n, line)
}

/// The default scene, keys f t c g s, an orbit drag, a right-click light move, and q.
#[test]
fn the_window_draws_the_scene_and_follows_keys_and_mouse() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("keys");
    let mut win = Window::open(&x, &ws.0, "keys");
    // Reference frames, rendered headless while the window starts.
    let shots = [
        ("default", vec![]),
        ("g", vec!["--keys", "g"]),
        ("anaglyph", vec!["--keys", "s"]),
        ("double", vec!["--keys", "s s"]),
        ("f", vec!["--keys", "f"]),
        ("f-t", vec!["--keys", "f t"]),
        ("f-t-c", vec!["--keys", "f t c"]),
        ("bricks", vec!["--keys", "f t c c c c c c"]),
        ("orbit", vec!["--set", "camera_theta=-120"]),
    ]
    .map(|(name, args)| (name, win.shot(name, &args)));
    let mut reference = std::collections::HashMap::new();
    for (name, shot) in shots {
        reference.insert(name, shot.image());
    }

    // --- the default scene
    let default = win.settle(None, "default");
    assert_eq!(default.dimensions(), (W, H), "the window is 900x600");
    for (x, y) in [(0, 0), (W - 1, 0), (0, H - 1), (W - 1, H - 1), (450, 40)] {
        assert!(
            is_bg(&default.get_pixel(x, y).0),
            "background (0.2, 0.2, 0.2) at ({x}, {y}): {:?}",
            default.get_pixel(x, y)
        );
    }
    let surface = count(&default, Rect::FULL, is_grey_surface);
    assert!(
        surface > 100_000,
        "the lit surface covers much of the frame: {surface} grey pixels"
    );
    let lums: Vec<u8> = default
        .pixels()
        .filter(|p| is_grey_surface(&p.0))
        .map(|p| p[0])
        .collect();
    let (dark, bright) = (lums.iter().min().unwrap(), lums.iter().max().unwrap());
    assert!(
        *dark < 100 && *bright > 220,
        "the surface is shaded, {dark}..{bright}"
    );
    // The white box: its top edge crosses the middle column near y = 90.
    assert!(
        (80..105).any(|y| default.get_pixel(450, y).0.iter().all(|&c| c > 200)),
        "the white box's top edge at x = 450"
    );
    let blue = count(&default, Rect::FULL, |p| {
        p[2] > 180 && p[0] < 80 && p[1] < 80
    });
    assert!(blue > 80, "the blue z axis: {blue} px");
    let lights = yellow_blobs(&default);
    eprintln!("e2e: default: {surface} grey px, shades {dark}..{bright}, blue {blue} px, lights {lights:?}");
    assert_eq!(lights.len(), 2, "two light spheres: {lights:?}");
    let (l, r) = (lights[0], lights[1]);
    assert!(
        (l.1 + r.1 - W as f64).abs() < 3.0 && (l.2 - r.2).abs() < 2.0 && r.1 - l.1 > 100.0,
        "the lights sit symmetrically above the surface: {lights:?}"
    );
    win.assert_same(&default, &reference["default"], "default = relief shot");
    assert!(
        (channel_centroid_x(&default, 0) - channel_centroid_x(&default, 1)).abs() < 0.5,
        "mono: red and green channels show the same picture"
    );

    // --- g: wireframe, the background shows between the lines
    win.keys(&["g"]);
    let wire = win.settle(Some(&default), "g-wireframe");
    // Where the default frame shows the lower surface, the wireframe mostly shows background.
    let lower: Vec<(u32, u32)> = Rect::new(200, 330, 700, H)
        .pixels()
        .filter(|&(x, y)| is_grey_surface(&default.get_pixel(x, y).0))
        .collect();
    let wire_bg = lower
        .iter()
        .filter(|&&(x, y)| is_bg(&wire.get_pixel(x, y).0))
        .count();
    eprintln!(
        "e2e: g: {wire_bg} of {} lower surface px are background",
        lower.len()
    );
    assert!(
        lower.len() > 50_000 && wire_bg > lower.len() * 3 / 10,
        "g: of the {} lower surface pixels, {wire_bg} show the background in wireframe",
        lower.len()
    );
    win.assert_same(&wire, &reference["g"], "g = relief shot --keys g");
    win.keys(&["g"]);
    let back = win.settle(Some(&wire), "g-filled-again");
    win.assert_same(&back, &default, "g twice = the default frame");

    // --- s: anaglyph, the eyes in separate channels
    win.keys(&["s"]);
    let anaglyph = win.settle(Some(&back), "s-anaglyph");
    let red_only = count(&anaglyph, Rect::FULL, |p| {
        p[0] as i32 - p[1].max(p[2]) as i32 > 60
    });
    let cyan_only = count(&anaglyph, Rect::FULL, |p| {
        p[1].min(p[2]) as i32 - p[0] as i32 > 60
    });
    assert!(
        red_only > 1000 && cyan_only > 1000,
        "anaglyph: red-only {red_only} px, cyan-only {cyan_only} px"
    );
    let shift = channel_centroid_x(&anaglyph, 0) - channel_centroid_x(&anaglyph, 1);
    eprintln!("e2e: anaglyph: red-only {red_only}, cyan-only {cyan_only}, shift {shift:.1} px");
    assert!(
        shift > 3.0,
        "anaglyph: the left eye (red) is shifted right of the right eye (green) by {shift:.1} px"
    );
    win.assert_same(&anaglyph, &reference["anaglyph"], "anaglyph = relief shot");

    // --- s: double, two squeezed halves
    win.keys(&["s"]);
    let double = win.settle(Some(&anaglyph), "s-double");
    let content = |img: &RgbImage, r: Rect| bbox(r, |x, y| !is_bg(&img.get_pixel(x, y).0));
    let mono_box = content(&default, Rect::FULL).unwrap();
    for (half, rect) in [
        ("left", Rect::new(0, 0, W / 2, H)),
        ("right", Rect::new(W / 2, 0, W, H)),
    ] {
        let grey = count(&double, rect, is_grey_surface);
        assert!(
            grey > 40_000,
            "double: the {half} half shows a surface ({grey} grey px)"
        );
        let b = content(&double, rect).unwrap();
        eprintln!("e2e: double {half}: {grey} grey px, content {b:?}, mono {mono_box:?}");
        let (w, mono_w) = ((b.x1 - b.x0) as f64, (mono_box.x1 - mono_box.x0) as f64);
        assert!(
            (w / mono_w - 0.5).abs() < 0.08,
            "double: the {half} half is squeezed to half width: {b:?} vs mono {mono_box:?}"
        );
        let centre = (b.x0 + b.x1) as f64 / 2.0 - rect.x0 as f64;
        assert!(
            (centre - W as f64 / 4.0).abs() < 25.0,
            "double: the {half} eye is centred in its half: {b:?}"
        );
        assert!(
            (b.y0 as i32 - mono_box.y0 as i32).abs() < 15
                && (b.y1 as i32 - mono_box.y1 as i32).abs() < 15,
            "double: the {half} eye keeps the full height: {b:?} vs mono {mono_box:?}"
        );
    }
    win.assert_same(&double, &reference["double"], "double = relief shot");

    // --- s: mono again
    win.keys(&["s"]);
    let mono = win.settle(Some(&double), "s-mono");
    win.assert_same(&mono, &default, "s three times = the default frame");

    // --- f: the next function
    win.keys(&["f"]);
    let f = win.settle(Some(&mono), "f-function-2");
    let changed = differing(&f, &default, CHANGE_LEVELS);
    assert!(changed > CHANGED_PIXELS, "f: {changed} px changed");
    win.assert_same(&f, &reference["f"], "f = relief shot --keys f");

    // --- t: texture displacement (the small dome, at most 0.1 high): the surface goes flat,
    // leaving the lower box empty
    win.keys(&["t"]);
    let t = win.settle(Some(&f), "t-texture-1");
    let changed = differing(&t, &f, CHANGE_LEVELS);
    assert!(changed > CHANGED_PIXELS, "t: {changed} px changed");
    let below = Rect::new(300, 370, 600, 420);
    let empty = count(&t, below, is_bg);
    eprintln!("e2e: t: {empty} of {} background below", below.area());
    assert!(
        empty > below.area() * 9 / 10,
        "t: the flat surface leaves the lower box empty ({empty} of {} background)",
        below.area()
    );
    win.assert_same(&t, &reference["f-t"], "f t = relief shot --keys 'f t'");

    // --- c: colour textures; the first (a grey dome) changes the shading, the sixth (bricks)
    // the hue
    let band = Rect::new(260, 285, 640, 335);
    let hue = |img: &RgbImage| {
        let (n, mut rb) = (band.area() as f64, 0f64);
        for (x, y) in band.pixels() {
            let p = img.get_pixel(x, y);
            rb += p[0] as f64 - p[2] as f64;
        }
        rb / n
    };
    assert!(
        hue(&t).abs() < 5.0,
        "t: the plain material is grey, R-B {:.1}",
        hue(&t)
    );
    win.keys(&["c"]);
    let c1 = win.settle(Some(&t), "c-colour-1");
    let changed = differing(&c1, &t, CHANGE_LEVELS);
    eprintln!("e2e: c: {changed} px changed; R-B t {:.1}", hue(&t));
    assert!(changed > 2000, "c: {changed} px changed");
    win.assert_same(
        &c1,
        &reference["f-t-c"],
        "f t c = relief shot --keys 'f t c'",
    );
    win.keys(&["c", "c", "c", "c", "c"]);
    let bricks = win.settle(Some(&c1), "c-colour-6-bricks");
    eprintln!("e2e: bricks: R-B {:.1}", hue(&bricks));
    assert!(
        hue(&bricks) > 40.0,
        "c: the bricks texture makes the surface red, R-B {:.1}",
        hue(&bricks)
    );
    win.assert_same(&bricks, &reference["bricks"], "bricks = relief shot");

    // --- 0 then f: back to function 1 without textures = the default frame
    win.keys(&["0", "f"]);
    let reset = win.settle(Some(&bricks), "0-f");
    win.assert_same(&reset, &default, "0 f = the default frame");

    // --- left drag: 90 px to the right turns the camera by theta -= 30 degrees
    win.pointer(450, 300);
    win.xdo(&["mousedown", "1"]);
    win.pointer(540, 300);
    win.xdo(&["mouseup", "1"]);
    let orbit = win.settle(Some(&reset), "drag-orbit");
    let changed = differing(&orbit, &default, CHANGE_LEVELS);
    assert!(changed > CHANGED_PIXELS, "drag: {changed} px changed");
    let moved = yellow_blobs(&orbit);
    eprintln!("e2e: drag: {changed} px changed, lights {lights:?} -> {moved:?}");
    assert!(
        moved.len() == 2 && moved[0].1 > lights[0].1 + 20.0 && moved[1].1 > lights[1].1 + 20.0,
        "drag: the scene turned, both lights moved right: {lights:?} -> {moved:?}"
    );
    win.assert_same(
        &orbit,
        &reference["orbit"],
        "drag = relief shot --set camera_theta=-120",
    );
    // and back
    win.xdo(&["mousedown", "1"]);
    win.pointer(450, 300);
    win.xdo(&["mouseup", "1"]);
    let unorbit = win.settle(Some(&orbit), "drag-back");
    win.assert_same(&unorbit, &default, "drag back = the default frame");

    // --- right button: the nearest light (the left one) jumps under the cursor
    let (tx, ty) = (420, 110);
    win.pointer(tx, ty);
    win.xdo(&["click", "3"]);
    let light = win.settle(Some(&unorbit), "right-click-light");
    let after = yellow_blobs(&light);
    eprintln!("e2e: right click at ({tx}, {ty}): lights {lights:?} -> {after:?}");
    assert_eq!(after.len(), 2, "still two lights: {after:?}");
    let picked = after
        .iter()
        .find(|b| (b.1 - tx as f64).abs() < 4.0 && (b.2 - ty as f64).abs() < 4.0);
    assert!(
        picked.is_some(),
        "right click: a light is centred under the cursor ({tx}, {ty}): {lights:?} -> {after:?}"
    );
    assert!(
        after
            .iter()
            .any(|b| (b.1 - lights[1].1).abs() < 1.0 && (b.2 - lights[1].2).abs() < 1.0),
        "right click: the other (right) light stays: {lights:?} -> {after:?}"
    );
    let away = Rect::new(0, 200, W, H);
    let changed = differing(&light, &default, CHANGE_LEVELS);
    let changed_below = away
        .pixels()
        .filter(|&(x, y)| {
            (0..3).any(|c| {
                light.get_pixel(x, y)[c].abs_diff(default.get_pixel(x, y)[c]) > CHANGE_LEVELS
            })
        })
        .count();
    assert!(
        changed > 300 && changed_below > 300,
        "right click: the light moved and so did its lighting ({changed} px changed, {changed_below} below y=200)"
    );

    // --- q quits with 0
    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}
