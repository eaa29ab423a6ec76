//! Golden-image comparison with a tolerance (image-compare's per-channel RMS similarity).
//!
//! A comparison passes when the overall score is high enough *and* few pixels differ by more
//! than a per-pixel threshold, so neither a faint global drift nor a small missing object
//! slips through. A failure writes `<name>.actual.png` and `<name>.diff.png` and names them.

use image::{RgbImage, RgbaImage};
use std::path::{Path, PathBuf};

pub use crate::tolerance::Tolerance;

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Comparison {
    pub score: f64,
    pub bad_pixels: usize,
    pub total_pixels: usize,
}

impl Comparison {
    pub fn passes(&self, tol: &Tolerance) -> bool {
        self.score >= tol.min_score
            && (self.bad_pixels as f64) <= tol.max_bad_fraction * self.total_pixels as f64
    }
}

impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "score {:.5}, {} of {} pixels differ ({:.3}%)",
            self.score,
            self.bad_pixels,
            self.total_pixels,
            100.0 * self.bad_pixels as f64 / self.total_pixels.max(1) as f64
        )
    }
}

fn rgb(img: &RgbaImage) -> RgbImage {
    image::DynamicImage::ImageRgba8(img.clone()).into_rgb8()
}

/// Why two images could not be compared, or a golden check failed.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    #[error("size differs: actual {}x{}, golden {}x{}", actual.0, actual.1, golden.0, golden.1)]
    Size {
        actual: (u32, u32),
        golden: (u32, u32),
    },
    #[error(transparent)]
    Compare(#[from] image_compare::CompareError),
    #[error("{}: {source}", path.display())]
    Folder {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    // The image errors are boxed: unboxed, they make every GoldenError (and so every
    // comparison's result) larger than clippy allows on some targets.
    #[error("{}: cannot write golden: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: Box<image::ImageError>,
    },
    #[error("{}: cannot read golden ({source}); the actual image is {}; write it with --bless (RELIEF_BLESS=1 in cargo test)", golden.display(), actual.display())]
    Unreadable {
        golden: PathBuf,
        #[source]
        source: Box<image::ImageError>,
        actual: PathBuf,
    },
    #[error(transparent)]
    Differs(Box<Difference>),
}

/// A frame that is not its golden: the numbers (or why there are none), and where the actual
/// and diff images went.
#[derive(Debug, thiserror::Error)]
#[error("{name}: differs from {}: {mismatch}; see {} and {}", golden.display(), actual.display(), diff.display())]
pub struct Difference {
    pub name: String,
    pub golden: PathBuf,
    pub mismatch: Mismatch,
    pub actual: PathBuf,
    pub diff: PathBuf,
}

/// How a frame differs from its golden.
#[derive(Debug)]
pub enum Mismatch {
    /// Past the tolerance by these numbers.
    Numbers(Comparison),
    /// Not comparable (another size).
    Incomparable(Box<GoldenError>),
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Mismatch::Numbers(c) => c.fmt(f),
            Mismatch::Incomparable(e) => e.fmt(f),
        }
    }
}

/// Compares two images of the same size; returns the numbers and a diff image.
pub fn compare(
    actual: &RgbaImage,
    expected: &RgbaImage,
    tol: &Tolerance,
) -> Result<(Comparison, RgbImage), GoldenError> {
    if actual.dimensions() != expected.dimensions() {
        return Err(GoldenError::Size {
            actual: actual.dimensions(),
            golden: expected.dimensions(),
        });
    }
    let sim = image_compare::rgb_similarity_structure(
        &image_compare::Algorithm::RootMeanSquared,
        &rgb(actual),
        &rgb(expected),
    )?;
    let threshold = tol.pixel_threshold;
    let bad_pixels = actual
        .pixels()
        .zip(expected.pixels())
        .filter(|(a, b)| (0..3).any(|c| (a[c] as f32 - b[c] as f32).abs() / 255.0 > threshold))
        .count();
    let diff = sim.image.to_color_map().into_rgb8();
    let comparison = Comparison {
        score: sim.score,
        bad_pixels,
        total_pixels: (actual.width() * actual.height()) as usize,
    };
    Ok((comparison, diff))
}

/// Where failing comparisons leave their images by default.
pub fn failure_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target"))
        .join("relief-test")
}

/// `out_dir/<name><suffix>`, `name`'s `/`-separated parts (`<script>/<screenshot>`)
/// becoming path components, so the printed path has one kind of separator on Windows too
/// (`target\relief-test\e01_default\default.actual.png`).
pub fn failure_path(out_dir: &Path, name: &str, suffix: &str) -> PathBuf {
    let mut path = out_dir.to_path_buf();
    path.extend(format!("{name}{suffix}").split('/'));
    path
}

/// Compares `actual` with the golden PNG. With `bless`, a missing or differing golden is
/// (re)written instead. On failure the error says why and where in `out_dir` the images went.
pub fn compare_or_bless(
    actual: &RgbaImage,
    golden: &Path,
    name: &str,
    tol: &Tolerance,
    bless: bool,
    out_dir: &Path,
) -> Result<Comparison, GoldenError> {
    let folder = |path: &Path| {
        std::fs::create_dir_all(path).map_err(|source| GoldenError::Folder {
            path: path.to_path_buf(),
            source,
        })
    };
    let write_golden = || -> Result<Comparison, GoldenError> {
        if let Some(dir) = golden.parent() {
            folder(dir)?;
        }
        actual.save(golden).map_err(|source| GoldenError::Write {
            path: golden.to_path_buf(),
            source: Box::new(source),
        })?;
        Ok(Comparison {
            score: 1.0,
            bad_pixels: 0,
            total_pixels: (actual.width() * actual.height()) as usize,
        })
    };
    let expected = match image::open(golden) {
        Ok(img) => img.into_rgba8(),
        Err(_) if bless => return write_golden(),
        Err(source) => {
            let actual_path = failure_path(out_dir, name, ".actual.png");
            if let Some(parent) = actual_path.parent() {
                let _ = std::fs::create_dir_all(parent);
            }
            let _ = actual.save(&actual_path);
            return Err(GoldenError::Unreadable {
                golden: golden.to_path_buf(),
                source: Box::new(source),
                actual: actual_path,
            });
        }
    };
    let outcome = compare(actual, &expected, tol);
    if let Ok((c, _)) = &outcome {
        if c.passes(tol) {
            return Ok(c.clone());
        }
    }
    if bless {
        return write_golden();
    }
    let actual_path = failure_path(out_dir, name, ".actual.png");
    let diff_path = failure_path(out_dir, name, ".diff.png");
    if let Some(parent) = actual_path.parent() {
        folder(parent)?;
    }
    let _ = actual.save(&actual_path);
    let mismatch = match outcome {
        Ok((c, diff)) => {
            let _ = diff.save(&diff_path);
            Mismatch::Numbers(c)
        }
        Err(e) => Mismatch::Incomparable(Box::new(e)),
    };
    Err(GoldenError::Differs(Box::new(Difference {
        name: name.to_string(),
        golden: golden.to_path_buf(),
        mismatch,
        actual: actual_path,
        diff: diff_path,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, v: u8) -> RgbaImage {
        RgbaImage::from_pixel(w, h, image::Rgba([v, v, v, 255]))
    }

    #[test]
    fn identical_images_pass_and_a_small_object_fails() {
        let tol = Tolerance::default();
        let a = solid(100, 100, 50);
        let (c, _) = compare(&a, &a, &tol).unwrap();
        assert!(c.passes(&tol) && c.score == 1.0 && c.bad_pixels == 0);
        // A 10x10 white square: 1% of pixels, barely moves the RMS score, must still fail.
        let mut b = a.clone();
        for y in 0..10 {
            for x in 0..10 {
                b.put_pixel(x, y, image::Rgba([255, 255, 255, 255]));
            }
        }
        let (c, _) = compare(&b, &a, &tol).unwrap();
        assert_eq!(c.bad_pixels, 100);
        assert!(!c.passes(&tol), "{c}");
        // A faint drift of 2 levels everywhere passes.
        let (c, _) = compare(&solid(100, 100, 52), &a, &tol).unwrap();
        assert!(c.passes(&tol), "{c}");
        assert!(compare(&solid(10, 10, 0), &a, &tol).is_err());
    }

    #[test]
    fn a_failure_writes_and_names_actual_and_diff() {
        let dir = std::env::temp_dir().join(format!("relief-golden-{}", std::process::id()));
        let golden = dir.join("g.png");
        let tol = Tolerance::default();
        let out = failure_dir();
        compare_or_bless(&solid(8, 8, 0), &golden, "unit-g", &tol, true, &out).unwrap();
        assert!(compare_or_bless(&solid(8, 8, 0), &golden, "unit-g", &tol, false, &out).is_ok());
        let err = compare_or_bless(&solid(8, 8, 255), &golden, "unit-g", &tol, false, &out)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("unit-g.actual.png") && err.contains("unit-g.diff.png"),
            "{err}"
        );
        assert!(failure_dir().join("unit-g.diff.png").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
