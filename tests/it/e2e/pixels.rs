//! What the e2e tests look for in a screenshot: the background, the grey surface, the
//! yellow light spheres, the caption box, the error panel, the anaglyph's channels.

use super::*;

/// A step "visibly changes" pixels: a channel changes by more than this (10%).
pub(crate) const CHANGE_LEVELS: u8 = 24;
/// A step "visibly changes" the frame: at least this many pixels (1%) change.
pub(crate) const CHANGED_PIXELS: usize = 5400;

pub(crate) fn is_bg(p: &[u8; 3]) -> bool {
    p.iter().zip(BG).all(|(a, b)| a.abs_diff(b) <= 2)
}

/// Grey, neither background nor saturated: the lit white material.
pub(crate) fn is_grey_surface(p: &[u8; 3]) -> bool {
    let (lo, hi) = (*p.iter().min().unwrap(), *p.iter().max().unwrap());
    hi - lo <= 6 && !is_bg(p) && hi < 250
}

/// The light spheres' (1, 1, 0.5), lit: red and green alike, blue clearly lower.
fn is_yellow(p: &[u8; 3]) -> bool {
    let [r, g, b] = *p;
    r > 110 && g > 110 && r.abs_diff(g) < 40 && (b as u16) + 40 < r.min(g) as u16
}

pub(crate) fn count(img: &RgbImage, rect: Rect, f: impl Fn(&[u8; 3]) -> bool) -> usize {
    rect.pixels()
        .filter(|&(x, y)| f(&img.get_pixel(x, y).0))
        .count()
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub(crate) x0: u32,
    pub(crate) y0: u32,
    pub(crate) x1: u32,
    pub(crate) y1: u32,
}

impl Rect {
    pub(crate) const FULL: Rect = Rect {
        x0: 0,
        y0: 0,
        x1: W,
        y1: H,
    };
    pub(crate) fn new(x0: u32, y0: u32, x1: u32, y1: u32) -> Rect {
        Rect { x0, y0, x1, y1 }
    }
    pub(crate) fn pixels(self) -> impl Iterator<Item = (u32, u32)> {
        (self.y0..self.y1).flat_map(move |y| (self.x0..self.x1).map(move |x| (x, y)))
    }
    pub(crate) fn area(self) -> usize {
        ((self.x1 - self.x0) * (self.y1 - self.y0)) as usize
    }
}

/// The bounding box of the pixels where `f` holds, if any.
pub(crate) fn bbox(rect: Rect, f: impl Fn(u32, u32) -> bool) -> Option<Rect> {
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
pub(crate) fn yellow_blobs(img: &RgbImage) -> Vec<(usize, f64, f64)> {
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
pub(crate) fn caption_box(img: &RgbImage) -> Option<(Rect, usize)> {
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
pub(crate) fn caption_shown(img: &RgbImage) -> bool {
    caption_box(img).is_some_and(|(b, bright)| is_caption_sized(b) && bright > 100)
}

/// Asserts that `img` shows a caption box with text, centred at the bottom; returns it.
pub(crate) fn assert_caption(img: &RgbImage, what: &str) -> Rect {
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
pub(crate) fn assert_error_panel(good: &RgbImage, broken: &RgbImage) -> Rect {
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
pub(crate) fn channel_centroid_x(img: &RgbImage, c: usize) -> f64 {
    let (mut n, mut sx) = (0f64, 0f64);
    for (x, _, p) in img.enumerate_pixels() {
        if p[c].abs_diff(BG[c]) > 8 {
            n += 1.0;
            sx += x as f64;
        }
    }
    sx / n.max(1.0)
}
