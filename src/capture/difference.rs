//! The reference view's difference image (key r, `relief shot --view difference`): per pixel,
//! the largest channel difference between your frame and the reference's, on the heat ramp
//! of the tessellation view (dark: equal; bright: [`DIFFERENCE_FULL`] levels of 255 or more).

use crate::scene::compare::{Differs, DIFFERENCE_COUNTED, DIFFERENCE_FULL};
use crate::scene::tess::heat_rgb8;
use image::{Rgba, RgbaImage};

/// The heat image of `yours` against `reference` (same size), and its figures.
pub fn difference(yours: &RgbaImage, reference: &RgbaImage) -> (RgbaImage, Differs) {
    let (w, h) = yours.dimensions();
    debug_assert_eq!((w, h), reference.dimensions());
    // The 256 possible differences, coloured once.
    let ramp: Vec<Rgba<u8>> = (0..=255u32)
        .map(|d| {
            let [r, g, b] = heat_rgb8(d as f32 / DIFFERENCE_FULL as f32);
            Rgba([r, g, b, 255])
        })
        .collect();
    let mut counted = 0usize;
    let mut largest = 0u8;
    let pixels = yours.pixels().zip(reference.pixels()).map(|(a, b)| {
        let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
        counted += (d > DIFFERENCE_COUNTED) as usize;
        largest = largest.max(d);
        ramp[d as usize]
    });
    let mut out = RgbaImage::new(w, h);
    for (o, p) in out.pixels_mut().zip(pixels) {
        *o = p;
    }
    let total = (w as usize * h as usize).max(1);
    let differs = Differs {
        fraction: counted as f64 / total as f64,
        largest,
    };
    (out, differs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::tess::heat_color;

    #[test]
    fn equal_pixels_are_dark_and_far_ones_bright() {
        let a = RgbaImage::from_pixel(4, 1, Rgba([100, 100, 100, 255]));
        let mut b = a.clone();
        b.put_pixel(1, 0, Rgba([100, 110, 100, 255])); // 10 levels: counted
        b.put_pixel(2, 0, Rgba([0, 100, 100, 255])); // 100 levels: the bright end
        b.put_pixel(3, 0, Rgba([100, 100, 105, 255])); // 5 levels: below the count
        let (img, d) = difference(&a, &b);
        let dark = heat_color(0.0).map(|c| (c * 255.0).round() as u8);
        let bright = heat_color(1.0).map(|c| (c * 255.0).round() as u8);
        assert_eq!(img.get_pixel(0, 0).0[..3], dark);
        assert_eq!(img.get_pixel(2, 0).0[..3], bright);
        assert_ne!(img.get_pixel(1, 0), img.get_pixel(3, 0));
        assert_eq!(d.largest, 100);
        assert_eq!(d.fraction, 0.5);
    }
}
