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

#[path = "common/x11.rs"]
mod x11;
#[path = "common/xvfb.rs"]
mod xvfb;

use image::RgbImage;
use std::process::Command;
use std::time::{Duration, Instant};
use x11::{differing, relief_bin, TempWorkspace, Window, STEP_TIMEOUT};
use xvfb::{require_tools, Xvfb};

const W: u32 = 900;
const H: u32 = 600;
/// The clear colour (0.2, 0.2, 0.2) in 8 bits.
const BG: [u8; 3] = [51, 51, 51];

// ---------------------------------------------------------------------------------------------
// Pixels

/// A step "visibly changes" pixels: a channel changes by more than this (10%).
const CHANGE_LEVELS: u8 = 24;
/// A step "visibly changes" the frame: at least this many pixels (1%) change.
const CHANGED_PIXELS: usize = 5400;

fn is_bg(p: &[u8; 3]) -> bool {
    p.iter().zip(BG).all(|(a, b)| a.abs_diff(b) <= 2)
}

/// Grey, neither background nor saturated: the lit white material.
fn is_grey_surface(p: &[u8; 3]) -> bool {
    let (lo, hi) = (*p.iter().min().unwrap(), *p.iter().max().unwrap());
    hi - lo <= 6 && !is_bg(p) && hi < 250
}

/// The light spheres' (1, 1, 0.5), lit: red and green alike, blue clearly lower.
fn is_yellow(p: &[u8; 3]) -> bool {
    let [r, g, b] = *p;
    r > 110 && g > 110 && r.abs_diff(g) < 40 && (b as u16) + 40 < r.min(g) as u16
}

fn count(img: &RgbImage, rect: Rect, f: impl Fn(&[u8; 3]) -> bool) -> usize {
    rect.pixels()
        .filter(|&(x, y)| f(&img.get_pixel(x, y).0))
        .count()
}

#[derive(Clone, Copy, Debug)]
struct Rect {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl Rect {
    const FULL: Rect = Rect {
        x0: 0,
        y0: 0,
        x1: W,
        y1: H,
    };
    fn new(x0: u32, y0: u32, x1: u32, y1: u32) -> Rect {
        Rect { x0, y0, x1, y1 }
    }
    fn pixels(self) -> impl Iterator<Item = (u32, u32)> {
        (self.y0..self.y1).flat_map(move |y| (self.x0..self.x1).map(move |x| (x, y)))
    }
    fn area(self) -> usize {
        ((self.x1 - self.x0) * (self.y1 - self.y0)) as usize
    }
}

/// The bounding box of the pixels where `f` holds, if any.
fn bbox(rect: Rect, f: impl Fn(u32, u32) -> bool) -> Option<Rect> {
    let mut b: Option<Rect> = None;
    for (x, y) in rect.pixels().filter(|&(x, y)| f(x, y)) {
        let r = b.get_or_insert(Rect::new(x, y, x + 1, y + 1));
        r.x0 = r.x0.min(x);
        r.y0 = r.y0.min(y);
        r.x1 = r.x1.max(x + 1);
        r.y1 = r.y1.max(y + 1);
    }
    b
}

/// Connected blobs (4-neighbour) of yellow pixels of at least 40 px: (area, centroid x, y),
/// left to right.
fn yellow_blobs(img: &RgbImage) -> Vec<(usize, f64, f64)> {
    let (w, h) = img.dimensions();
    let mut seen = vec![false; (w * h) as usize];
    let mut blobs = Vec::new();
    for (x, y) in Rect::FULL.pixels() {
        let i = (y * w + x) as usize;
        if seen[i] || !is_yellow(&img.get_pixel(x, y).0) {
            continue;
        }
        seen[i] = true;
        let mut stack = vec![(x, y)];
        let (mut n, mut sx, mut sy) = (0usize, 0f64, 0f64);
        while let Some((x, y)) = stack.pop() {
            n += 1;
            sx += x as f64;
            sy += y as f64;
            let neighbours = [
                (x.wrapping_sub(1), y),
                (x + 1, y),
                (x, y.wrapping_sub(1)),
                (x, y + 1),
            ];
            for (nx, ny) in neighbours {
                if nx < w && ny < h {
                    let j = (ny * w + nx) as usize;
                    if !seen[j] && is_yellow(&img.get_pixel(nx, ny).0) {
                        seen[j] = true;
                        stack.push((nx, ny));
                    }
                }
            }
        }
        if n >= 40 {
            blobs.push((n, sx / n as f64, sy / n as f64));
        }
    }
    blobs.sort_by(|a, b| a.1.total_cmp(&b.1));
    blobs
}

/// A caption: a near-black box (the translucent black fill over background or surface) in
/// the bottom centre, holding bright text. Returns the box and its bright pixels; none when
/// no row there is mostly box. Rows and columns are found by majority, so a few dark
/// surface pixels do not stretch the box.
fn caption_box(img: &RgbImage) -> Option<(Rect, usize)> {
    let region = Rect::new(150, 450, W - 150, H);
    let dark = |x: u32, y: u32| {
        let p = img.get_pixel(x, y).0;
        p.iter().all(|&c| c < 35) && p.iter().max().unwrap() - p.iter().min().unwrap() <= 6
    };
    let rows: Vec<u32> = (region.y0..region.y1)
        .filter(|&y| (region.x0..region.x1).filter(|&x| dark(x, y)).count() > 120)
        .collect();
    let (y0, y1) = (*rows.first()?, *rows.last()? + 1);
    let cols: Vec<u32> = (region.x0..region.x1)
        .filter(|&x| (y0..y1).filter(|&y| dark(x, y)).count() * 3 > (y1 - y0) as usize)
        .collect();
    let b = Rect::new(*cols.first()?, y0, *cols.last()? + 1, y1);
    let bright = count(img, b, |p| p.iter().all(|&c| c > 200));
    Some((b, bright))
}

/// Centred, caption-sized and at the bottom.
fn is_caption_sized(b: Rect) -> bool {
    let (w, h) = (b.x1 - b.x0, b.y1 - b.y0);
    let centre = (b.x0 + b.x1) as f64 / 2.0;
    (centre - W as f64 / 2.0).abs() < 20.0
        && (150..500).contains(&w)
        && (20..70).contains(&h)
        && b.y1 > H - 40
}

/// A caption shows (not, say, a window still black before its first frame).
fn caption_shown(img: &RgbImage) -> bool {
    caption_box(img).is_some_and(|(b, bright)| is_caption_sized(b) && bright > 100)
}

/// Asserts that `img` shows a caption box with text, centred at the bottom; returns it.
fn assert_caption(img: &RgbImage, what: &str) -> Rect {
    let Some((b, bright)) = caption_box(img) else {
        panic!("{what}: no caption box in the bottom centre");
    };
    eprintln!("e2e: {what}: caption box {b:?}, {bright} bright px");
    assert!(
        is_caption_sized(b),
        "{what}: the caption box is centred at the bottom and caption-sized: {b:?}"
    );
    assert!(
        bright > 100,
        "{what}: the caption box holds bright text: {bright} px in {b:?}"
    );
    b
}

/// Asserts that `broken` is `good` with the error panel over it: every changed pixel is in a
/// small dark box at the bottom left, with red text, and the surface still shows above it.
fn assert_error_panel(good: &RgbImage, broken: &RgbImage) -> Rect {
    // The panel is the box around every pixel that changed: anchored bottom left and small,
    // so the rest of the last good frame is untouched.
    let panel = bbox(Rect::FULL, |x, y| {
        (0..3).any(|c| broken.get_pixel(x, y)[c].abs_diff(good.get_pixel(x, y)[c]) > CHANGE_LEVELS)
    })
    .expect("the frame changed");
    assert!(
        panel.x0 < 20 && panel.y1 > H - 20 && panel.x1 - panel.x0 > 200 && panel.y1 - panel.y0 > 20,
        "the error panel sits at the bottom left: {panel:?}"
    );
    assert!(
        panel.area() < Rect::FULL.area() / 3,
        "the error panel leaves most of the frame: {panel:?}"
    );
    let above_panel = Rect::new(0, 0, W, panel.y0);
    let surface = count(broken, above_panel, is_grey_surface);
    assert!(
        surface > 50_000,
        "the surface is still rendered: {surface} px"
    );
    let dark = count(broken, panel, |p| p.iter().all(|&c| c < 40));
    assert!(
        dark > panel.area() / 2,
        "the panel is dark: {dark} of {} px",
        panel.area()
    );
    let red_text = count(broken, panel, |p| {
        p[0] > 120 && p[0] as i32 - p[1] as i32 > 40 && p[0] as i32 - p[2] as i32 > 40
    });
    assert!(red_text > 100, "the panel shows red text: {red_text} px");
    eprintln!(
        "e2e: panel {panel:?}: {dark} dark px, {red_text} red px, {surface} surface px above"
    );
    panel
}

/// Mean x of the pixels whose channel `c` is off the background's.
fn channel_centroid_x(img: &RgbImage, c: usize) -> f64 {
    let (mut n, mut sx) = (0f64, 0f64);
    for (x, _, p) in img.enumerate_pixels() {
        if p[c].abs_diff(BG[c]) > 8 {
            n += 1.0;
            sx += x as f64;
        }
    }
    sx / n.max(1.0)
}

// ---------------------------------------------------------------------------------------------
// The tests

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

/// A shader saved with an error shows the error panel over the last good frame; the fixed
/// save restores the frame. Escape quits.
#[test]
fn a_broken_shader_shows_the_error_panel_over_the_last_good_frame() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("overlay");
    let mut win = Window::open(&x, &ws.0, "overlay");
    let good = win.settle(None, "good");
    assert_eq!(good.dimensions(), (W, H));
    assert_eq!(win.title(), "relief");

    let frag = ws.0.join("shaders/surface.frag");
    let source = std::fs::read_to_string(&frag).unwrap();
    std::fs::write(&frag, format!("{source}\nthis is not GLSL\n")).unwrap();
    let broken = win.settle(Some(&good), "broken-shader");
    assert_error_panel(&good, &broken);
    let title = win.title();
    eprintln!("e2e: title {title:?}");
    assert!(
        title.starts_with("relief") && title.contains("surface.frag:") && title.contains("error"),
        "the title names the error: {title:?}"
    );

    std::fs::write(&frag, &source).unwrap();
    let fixed = win.settle(Some(&broken), "fixed-shader");
    win.assert_same(&fixed, &good, "the fixed save restores the frame");
    assert_eq!(win.title(), "relief", "the title is clean again");

    let status = win.quit("Escape");
    assert_eq!(status.code(), Some(0), "Escape: relief exits with 0");
}

/// A script saved with an error shows the error panel over the last good frame, on stderr and
/// in the title; the fixed save plus a new script restores the frame and puts the new surface
/// into the f cycle.
#[test]
fn a_broken_script_shows_the_error_panel_and_a_new_script_joins_the_f_cycle() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("script");
    let mut win = Window::open(&x, &ws.0, "script");
    let good = win.settle(None, "good");
    assert_eq!(good.dimensions(), (W, H));
    assert_eq!(win.title(), "relief");

    // --- an untranslatable surface: the scripts stay as they were
    let surfaces = ws.0.join("scripts/surfaces.rhai");
    let source = std::fs::read_to_string(&surfaces).unwrap();
    std::fs::write(
        &surfaces,
        format!("{source}\nsurface(\"bad\", |x, y| x.len());\n"),
    )
    .unwrap();
    let broken = win.settle(Some(&good), "broken-script");
    assert_error_panel(&good, &broken);
    let is_error = |l: &str| l.contains("surfaces.rhai:") && l.contains("can't be translated");
    let line = win.wait_stderr("naming the script error", is_error);
    assert!(
        line.contains("error") && line.contains("x.len()"),
        "stderr: the error names the expression: {line:?}"
    );
    let title = win.title();
    eprintln!("e2e: title {title:?}");
    assert!(
        title.starts_with("relief")
            && title.contains("surfaces.rhai:")
            && title.contains("can't be translated"),
        "the title names the script error: {title:?}"
    );

    // --- a new script first (the set still fails on surfaces.rhai), then the fix: the next
    // good load has the six course functions and then "extra". Not flat: function 0 is flat,
    // and 1 + 6 presses of f would wrap to it in a cycle without "extra".
    std::fs::write(
        ws.0.join("scripts/zz_extra.rhai"),
        "surface(\"extra\", |x, y| 0.5 * x);\n",
    )
    .unwrap();
    std::fs::write(&surfaces, &source).unwrap();
    let fixed = win.settle(Some(&broken), "fixed-script");
    // Reference frames of the new workspace, rendered while the window is checked.
    let extra_shot = win.shot("extra", &["--set", "function=extra"]);
    let flat_shot = win.shot("flat", &["--set", "function=0"]);
    win.assert_same(&fixed, &good, "the fixed save restores the frame");
    win.wait_stderr("saying all is good", |l| l.contains("all good again"));
    assert_eq!(win.title(), "relief", "the title is clean again");
    let stderr = std::fs::read_to_string(&win.stderr_path).unwrap();
    assert_eq!(
        stderr.lines().filter(|l| is_error(l)).count(),
        1,
        "stderr: the script error is printed once{}",
        win.stderr()
    );

    // --- f six times from function 1: the 7th surface, "extra"
    let (extra, flat) = (extra_shot.image(), flat_shot.image());
    let distinct = differing(&extra, &flat, CHANGE_LEVELS);
    assert!(
        distinct > CHANGED_PIXELS,
        "relief shot: extra is not the flat surface 0 ({distinct} px differ)"
    );
    win.keys(&["f", "f", "f", "f", "f", "f"]);
    let f6 = win.settle(Some(&fixed), "f6-extra");
    win.assert_same(&f6, &extra, "f x6 = relief shot --set function=extra");
    // and one more wraps to the flat surface 0: the cycle has eight entries now
    win.keys(&["f"]);
    let f7 = win.settle(Some(&f6), "f7-flat");
    win.assert_same(&f7, &flat, "f x7 = relief shot --set function=0");

    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}

/// A timeline: a caption for 30 s and a camera path over the same 30 s.
const TIMELINE: &str = r#"caption("hello from the timeline", 30);
camera_path([#{t: 0, theta: -90, phi: 80, dist: 10}, #{t: 30, theta: 90, phi: 60, dist: 10}]);
wait(30);
"#;

/// The time in a `timeline paused at 2.11 s of 30.00 s` line.
fn timeline_time(line: &str) -> f64 {
    line.split_once(" at ")
        .and_then(|(_, rest)| rest.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no time in {line:?}"))
}

/// A script with a timeline plays in the window: its caption shows and the camera moves;
/// SPACE pauses and resumes it; F9 records the frames, caption included, to relief-rec-001/.
#[test]
fn a_timeline_script_plays_pauses_and_records_in_the_window() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("timeline");
    std::fs::write(ws.0.join("T.rhai"), TIMELINE).unwrap();
    let mut win = Window::open_with(&x, &ws.0, "timeline", &["T.rhai"]);
    let default_shot = win.shot("default", &[]);

    // --- the caption, over a frame that keeps changing (so no settling: it never holds still)
    let first = win.wait_for("caption", caption_shown);
    assert_eq!(first.dimensions(), (W, H), "the window is 900x600");
    assert_caption(&first, "the window");
    let default = default_shot.image();
    win.save(&default, "default-shot");
    assert!(
        caption_box(&default).is_none(),
        "the default frame (relief shot) has no caption box: {:?}",
        caption_box(&default)
    );
    std::thread::sleep(Duration::from_secs(1));
    let later = win.snap("playing-1s-later");
    let moved = differing(&later, &first, CHANGE_LEVELS);
    eprintln!("e2e: playing: {moved} px changed in 1 s");
    assert!(
        moved > CHANGED_PIXELS,
        "the camera path moves the frame: {moved} px changed in 1 s"
    );
    assert_caption(&later, "1 s later");

    // --- SPACE pauses the timeline: the frame holds still
    win.keys(&["space"]);
    let paused_line = win.wait_stderr("pausing", |l| l.contains("timeline paused at"));
    std::thread::sleep(Duration::from_millis(300));
    let paused = win.snap("paused");
    std::thread::sleep(Duration::from_secs(1));
    let still = win.snap("paused-1s-later");
    let drift = differing(&still, &paused, 0);
    assert_eq!(
        drift, 0,
        "paused: the frame holds still for 1 s ({drift} px changed)"
    );
    assert_caption(&still, "paused");

    // --- SPACE again: it plays on from where it paused
    win.keys(&["space"]);
    let resumed_line = win.wait_stderr("resuming", |l| l.contains("timeline resumed"));
    let (t_paused, t_resumed) = (timeline_time(&paused_line), timeline_time(&resumed_line));
    assert!(
        t_paused > 0.0 && t_resumed == t_paused,
        "the timeline resumes where it paused: {paused_line:?}, {resumed_line:?}"
    );
    std::thread::sleep(Duration::from_secs(1));
    let playing = win.snap("resumed-1s-later");
    let moved = differing(&playing, &still, CHANGE_LEVELS);
    eprintln!("e2e: resumed: {moved} px changed");
    assert!(
        moved > CHANGED_PIXELS,
        "resumed: the camera moves again: {moved} px changed in 1 s"
    );

    // --- F9 records the window's frames to relief-rec-001/, F9 again stops
    let dir = ws.0.join("relief-rec-001");
    win.keys(&["F9"]);
    let line = win.wait_stderr("starting to record", |l| l.contains("recording to"));
    assert!(
        line.contains("relief-rec-001"),
        "F9: relief records to relief-rec-001: {line:?}"
    );
    let start = Instant::now();
    while !dir.join("frame_00001.png").is_file() {
        assert!(
            start.elapsed() < STEP_TIMEOUT,
            "F9: no {} within {STEP_TIMEOUT:?}{}",
            dir.join("frame_00001.png").display(),
            win.stderr()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(1));
    win.keys(&["F9"]);
    let line = win.wait_stderr("stopping the recording", |l| {
        l.contains("recorded ") && l.contains(" frames to")
    });
    let n: usize = line
        .split_whitespace()
        .skip_while(|w| *w != "recorded")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("F9: no frame count in {line:?}"));
    assert!(n >= 2, "F9: at least two frames recorded: {line:?}");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let expected: Vec<String> = (0..n).map(|i| format!("frame_{i:05}.png")).collect();
    assert_eq!(
        files,
        expected,
        "F9: {} holds the {n} frames the line counts",
        dir.display()
    );
    let mut recorded = Vec::new();
    for name in [&expected[0], &expected[n - 1]] {
        let img = image::open(dir.join(name)).unwrap();
        assert_eq!((img.width(), img.height()), (W, H), "F9: {name} is 900x600");
        let img = img.into_rgb8();
        win.save(&img, &format!("recorded-{}", name.trim_end_matches(".png")));
        assert_caption(&img, &format!("recorded {name}"));
        recorded.push(img);
    }
    let moved = differing(&recorded[0], &recorded[1], CHANGE_LEVELS);
    eprintln!("e2e: recorded {n} frames; first to last: {moved} px changed");
    assert!(
        moved > CHANGED_PIXELS,
        "F9: the recording follows the moving camera: {moved} px changed from first to last frame"
    );

    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}

/// A workspace broken before the window opens: the window still opens, on the embedded
/// defaults under the error panel, and goes live on the first good save. The headless verbs
/// keep exit 2.
#[test]
fn a_workspace_broken_at_start_up_opens_the_window_and_goes_live_on_the_first_good_save() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("broken-start");
    let frag = ws.0.join("shaders/surface.frag");
    let surfaces = ws.0.join("scripts/surfaces.rhai");
    let (frag_src, script_src) = (
        std::fs::read_to_string(&frag).unwrap(),
        std::fs::read_to_string(&surfaces).unwrap(),
    );
    std::fs::write(&frag, format!("{frag_src}\nthis is not GLSL\n")).unwrap();
    std::fs::write(
        &surfaces,
        format!("{script_src}\nsurface(\"bad\", |x, y| x +* y);\n"),
    )
    .unwrap();
    // Headless: exit 2 with the first error, as CI wants.
    let o = Command::new(relief_bin())
        .args(["shot", "--root"])
        .arg(&ws.0)
        .args(["-o", "/dev/null"])
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );

    let mut win = Window::open(&x, &ws.0, "broken-start");
    let broken = win.settle(None, "broken-at-start");
    assert_eq!(broken.dimensions(), (W, H), "the window opened");
    let title = win.title();
    assert!(
        title.contains("error") && title.contains("surfaces.rhai:"),
        "title: {title:?}"
    );
    win.wait_stderr("the script error", |l| {
        l.contains("surfaces.rhai:") && l.contains("error")
    });
    win.wait_stderr("the shader error", |l| {
        l.contains("surface.frag:") && l.contains("error")
    });

    // The first good saves: the script, then a shader that tints the surface red.
    std::fs::write(&surfaces, &script_src).unwrap();
    let red = frag_src.replace(
        "fragColor = vec4(blinnPhong(",
        "fragColor = vec4(vec3(1.0, 0.3, 0.3) * blinnPhong(",
    );
    assert_ne!(red, frag_src, "the tint applies to surface.frag");
    std::fs::write(&frag, &red).unwrap();
    let live = win.settle(Some(&broken), "live");
    let expected = win.shot("live", &[]).image();
    win.assert_same(&live, &expected, "the workspace's own shader is live");
    win.wait_stderr("saying all is good", |l| l.contains("all good again"));
    assert_eq!(win.title(), "relief", "the title is clean again");
    let status = win.quit("q");
    assert_eq!(status.code(), Some(0));
}
