//! Texture files: find them, decode them safely, and sample them on the CPU as GL does.
//!
//! Pure CPU code. Any image the `image` crate reads works (PNG, JPEG, BMP; grey, RGB, RGBA,
//! 8 or 16 bits). A bad file (missing, empty, truncated, not an image, too large) is an error
//! that names it; the caller skips it and keeps the others.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// Largest side accepted, in pixels; a larger image is refused before it is decoded.
pub const MAX_SIDE: u32 = 8192;

/// The nine default textures, embedded so an installed relief has them anywhere.
pub const EMBEDDED: &[(&str, &[u8])] = &[
    (
        "01-dome-small.png",
        include_bytes!("../textures/01-dome-small.png"),
    ),
    (
        "02-dome-medium.png",
        include_bytes!("../textures/02-dome-medium.png"),
    ),
    (
        "03-dome-large.png",
        include_bytes!("../textures/03-dome-large.png"),
    ),
    (
        "04-diamonds.png",
        include_bytes!("../textures/04-diamonds.png"),
    ),
    ("05-rock.png", include_bytes!("../textures/05-rock.png")),
    ("06-bricks.png", include_bytes!("../textures/06-bricks.png")),
    ("07-stones.png", include_bytes!("../textures/07-stones.png")),
    (
        "08-diamond-plate.png",
        include_bytes!("../textures/08-diamond-plate.png"),
    ),
    (
        "09-relief-color.png",
        include_bytes!("../textures/09-relief-color.png"),
    ),
];

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}: {reason}")]
pub struct TextureError {
    pub file: String,
    pub reason: String,
}

/// A decoded texture in GL's orientation: row 0 is the bottom (t = 0), RGBA, 16 bits.
#[derive(Clone, Debug)]
pub struct TextureImage {
    pub name: String,
    /// Hash of the file's bytes (reloads skip files whose bytes did not change).
    pub hash: u64,
    pub width: u32,
    pub height: u32,
    /// Shared: a clone (the renderer's copy until its lazy upload, the session's for
    /// `height()`) costs no copy of the texels.
    pub texels: Texels,
}

/// RGBA16 texels, bottom row first: decoded already, or (the embedded defaults, which are
/// known to decode) on first use, so a run that samples no texture never decodes one
/// (docs/performance.md).
#[derive(Clone, Debug)]
pub struct Texels(Arc<TexelCell>);

#[derive(Debug)]
struct TexelCell {
    /// Decoded, or the decode's error: set once, on first use.
    texels: OnceLock<Result<Vec<u16>, TextureError>>,
    /// The PNG to decode on first use.
    png: Option<&'static [u8]>,
}

impl Texels {
    pub fn new(texels: Vec<u16>) -> Texels {
        Texels(Arc::new(TexelCell {
            texels: OnceLock::from(Ok(texels)),
            png: None,
        }))
    }

    /// The texels, decoded now if this is their first use (an embedded default); a decode
    /// that fails is an error, the same on every call.
    pub fn get(&self) -> Result<&[u16], TextureError> {
        let decoded = self.0.texels.get_or_init(|| match self.0.png {
            Some(png) => load_bytes("<embedded>", png).and_then(|image| image.texels.into_vec()),
            None => Err(error("<texels>", "neither decoded nor a file to decode")),
        });
        decoded.as_deref().map_err(Clone::clone)
    }

    /// The texels, moved out when nothing else shares them (a fresh decode), else copied.
    fn into_vec(self) -> Result<Vec<u16>, TextureError> {
        match Arc::try_unwrap(self.0) {
            Ok(TexelCell { texels, png }) => match texels.into_inner() {
                Some(decoded) => decoded,
                None => Texels(Arc::new(TexelCell {
                    texels: OnceLock::new(),
                    png,
                }))
                .get()
                .map(<[u16]>::to_vec),
            },
            Err(shared) => Texels(shared).get().map(<[u16]>::to_vec),
        }
    }
}

fn error(file: &str, reason: impl ToString) -> TextureError {
    TextureError {
        file: file.to_string(),
        reason: reason.to_string(),
    }
}

fn limits() -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_SIDE);
    limits.max_image_height = Some(MAX_SIDE);
    limits.max_alloc = Some(1 << 30);
    limits
}

pub fn hash_bytes(bytes: &[u8]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    h.finish()
}

/// `head` is the file's first bytes: the format is judged by content, not by the extension,
/// so a text file named .png is "not an image" rather than a PNG decoding failure.
fn decode<R: std::io::BufRead + std::io::Seek>(
    name: &str,
    head: &[u8],
    reader: image::ImageReader<R>,
) -> Result<TextureImage, TextureError> {
    if image::guess_format(head).is_err() {
        return Err(error(
            name,
            "not an image that relief reads (PNG, JPEG or BMP)",
        ));
    }
    let mut reader = reader.with_guessed_format().map_err(|e| error(name, e))?;
    reader.limits(limits());
    let img = reader.decode().map_err(|e| match e {
        image::ImageError::Limits(_) => error(
            name,
            format!("too large: each side must be at most {MAX_SIDE} pixels"),
        ),
        other => error(name, format!("cannot decode: {other}")),
    })?;
    if img.width() == 0 || img.height() == 0 {
        return Err(error(name, "the image has no pixels"));
    }
    let mut rgba = img.into_rgba16();
    image::imageops::flip_vertical_in_place(&mut rgba);
    Ok(TextureImage {
        name: name.to_string(),
        hash: 0,
        width: rgba.width(),
        height: rgba.height(),
        texels: Texels::new(rgba.into_raw()),
    })
}

/// Decodes one file.
pub fn load_file(path: &Path) -> Result<TextureImage, TextureError> {
    let name = crate::paths::shown(path);
    let meta = std::fs::metadata(path).map_err(|e| error(&name, e))?;
    if meta.len() == 0 {
        return Err(error(&name, "the file is empty"));
    }
    let bytes = std::fs::read(path).map_err(|e| error(&name, e))?;
    load_bytes(&name, &bytes)
}

/// Decodes an in-memory image (the embedded defaults).
pub fn load_bytes(name: &str, bytes: &[u8]) -> Result<TextureImage, TextureError> {
    let head = &bytes[..bytes.len().min(32)];
    decode(
        name,
        head,
        image::ImageReader::new(std::io::Cursor::new(bytes)),
    )
}

/// An embedded texture: its size from the PNG header, its texels decoded on first use.
fn embedded(name: &str, png: &'static [u8]) -> Result<TextureImage, TextureError> {
    let reader = image::ImageReader::new(std::io::Cursor::new(png))
        .with_guessed_format()
        .map_err(|e| error(name, e))?;
    let (width, height) = reader.into_dimensions().map_err(|e| error(name, e))?;
    Ok(TextureImage {
        name: name.to_string(),
        hash: 0,
        width,
        height,
        texels: Texels(Arc::new(TexelCell {
            texels: OnceLock::new(),
            png: Some(png),
        })),
    })
}

/// The files of a textures/ folder in cycle order (sorted names; hidden files skipped).
pub fn list_dir(dir: &Path) -> Result<Vec<PathBuf>, TextureError> {
    let shown = dir.display().to_string();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| error(&shown, e))?
        .filter_map(|entry| entry.ok())
        .filter(|entry| !entry.file_name().to_string_lossy().starts_with('.'))
        .map(|entry| entry.path())
        .filter(|p| !p.is_dir())
        .collect();
    files.sort();
    Ok(files)
}

/// Loads a folder (or the embedded defaults when `dir` is None): the good textures in order,
/// and one error per bad file.
pub fn load_all(dir: Option<&Path>) -> (Vec<TextureImage>, Vec<TextureError>) {
    let results: Vec<Result<TextureImage, TextureError>> = match dir {
        None => EMBEDDED
            .iter()
            .map(|(name, bytes)| embedded(&format!("<embedded>/textures/{name}"), bytes))
            .collect(),
        Some(dir) => match list_dir(dir) {
            Ok(files) => files
                .iter()
                .map(|f| match crate::confine::within(f, dir) {
                    true => load_file(f),
                    false => Err(error(
                        &crate::paths::shown(f),
                        "a link that leads outside textures/",
                    )),
                })
                .collect(),
            Err(e) => vec![Err(e)],
        },
    };
    let mut good = Vec::new();
    let mut bad = Vec::new();
    for r in results {
        match r {
            Ok(t) => good.push(t),
            Err(e) => bad.push(e),
        }
    }
    (good, bad)
}

impl TextureImage {
    /// The next mipmap level: each texel the mean of a 2×2 block (edges clamp for odd sizes).
    /// Done on the CPU because llvmpipe's glGenerateMipmap JIT-compiles a blit per format,
    /// a start-up cost per texture (docs/performance.md).
    pub fn half(&self) -> Result<TextureImage, TextureError> {
        let texels_in = self.texels.get()?;
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity((w * h * 4) as usize);
        for j in 0..h {
            for i in 0..w {
                let (i0, j0) = ((2 * i).min(self.width - 1), (2 * j).min(self.height - 1));
                let (i1, j1) = (
                    (2 * i + 1).min(self.width - 1),
                    (2 * j + 1).min(self.height - 1),
                );
                for c in 0..4 {
                    let at = |x: u32, y: u32| {
                        texels_in[4 * (y as usize * self.width as usize + x as usize) + c] as u32
                    };
                    let sum = at(i0, j0) + at(i1, j0) + at(i0, j1) + at(i1, j1);
                    texels.push(((sum + 2) / 4) as u16);
                }
            }
        }
        Ok(TextureImage {
            name: self.name.clone(),
            hash: self.hash,
            width: w,
            height: h,
            texels: Texels::new(texels),
        })
    }

    /// The texel at column i, row j (GL orientation), RGBA in [0, 1].
    pub fn texel(&self, i: u32, j: u32) -> Result<[f32; 4], TextureError> {
        let texels = self.texels.get()?;
        let k = 4 * (j as usize * self.width as usize + i as usize);
        Ok([0, 1, 2, 3].map(|c| texels[k + c] as f32 / 65535.0))
    }

    /// Bilinear sample at texture coordinate (s, t) with clamp-to-edge, as `GL_LINEAR` does.
    pub fn sample(&self, s: f32, t: f32) -> Result<[f32; 4], TextureError> {
        let (w, h) = (self.width as f32, self.height as f32);
        let x = s * w - 0.5;
        let y = t * h - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let clamp = |v: f32, n: u32| (v as i64).clamp(0, n as i64 - 1) as u32;
        let (i0, i1) = (clamp(x0, self.width), clamp(x0 + 1.0, self.width));
        let (j0, j1) = (clamp(y0, self.height), clamp(y0 + 1.0, self.height));
        let (a, b, c, d) = (
            self.texel(i0, j0)?,
            self.texel(i1, j0)?,
            self.texel(i0, j1)?,
            self.texel(i1, j1)?,
        );
        Ok([0, 1, 2, 3].map(|k| {
            let bottom = a[k] + (b[k] - a[k]) * fx;
            let top = c[k] + (d[k] - c[k]) * fx;
            bottom + (top - bottom) * fy
        }))
    }

    /// The course's texture displacement at world (x, y): facteurZ·(r + g + b)/30.
    pub fn displacement(&self, z_scale: f32, x: f32, y: f32) -> Result<f32, TextureError> {
        let [r, g, b, _] = self.sample((x + 2.0) / 4.0, (y + 2.0) / 4.0)?;
        Ok(z_scale * (r + g + b) / 30.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> TextureImage {
        // 2x1: black on the left, white on the right.
        TextureImage {
            name: "t".into(),
            hash: 0,
            width: 2,
            height: 1,
            texels: Texels::new(vec![0, 0, 0, 65535, 65535, 65535, 65535, 65535]),
        }
    }

    #[test]
    fn bilinear_sampling_matches_gl_linear() {
        let t = tiny();
        assert_eq!(t.sample(0.25, 0.5).unwrap()[0], 0.0, "texel centre");
        assert_eq!(t.sample(0.75, 0.5).unwrap()[0], 1.0);
        assert!(
            (t.sample(0.5, 0.5).unwrap()[0] - 0.5).abs() < 1e-6,
            "half way"
        );
        assert_eq!(t.sample(0.0, 0.5).unwrap()[0], 0.0, "clamped at the edge");
        assert_eq!(t.sample(1.0, 0.5).unwrap()[0], 1.0);
        assert!(
            (t.displacement(1.0, 2.0, 0.0).unwrap() - 0.1).abs() < 1e-6,
            "white gives 3/30"
        );
    }

    #[test]
    fn half_averages_blocks_and_clamps_odd_edges() {
        let t = tiny().half().unwrap();
        assert_eq!((t.width, t.height), (1, 1));
        assert_eq!(
            t.texel(0, 0).unwrap()[0],
            32768.0 / 65535.0,
            "black and white average to grey"
        );
        let odd = TextureImage {
            name: "o".into(),
            hash: 0,
            width: 3,
            height: 1,
            texels: Texels::new(vec![0; 12]),
        }
        .half()
        .unwrap();
        assert_eq!((odd.width, odd.height), (1, 1));
    }

    #[test]
    fn texels_that_cannot_be_decoded_are_an_error_on_every_use() {
        let t = TextureImage {
            name: "bad".into(),
            hash: 0,
            width: 2,
            height: 2,
            texels: Texels(Arc::new(TexelCell {
                texels: OnceLock::new(),
                png: Some(b"not a png"),
            })),
        };
        let first = t.texels.get().unwrap_err();
        assert!(first.file == "<embedded>", "{first}");
        assert_eq!(t.texels.get().unwrap_err(), first);
        assert_eq!(t.sample(0.5, 0.5).unwrap_err(), first);
        assert_eq!(t.half().unwrap_err(), first);
    }

    #[test]
    fn the_embedded_textures_decode() {
        let (good, bad) = load_all(None);
        assert!(bad.is_empty(), "{bad:?}");
        assert_eq!(good.len(), 9);
        assert!(good.iter().all(|t| t.width >= 256 && t.height >= 256));
        // Decoded on first use: the same texels as decoding the file now.
        for (t, (_, png)) in good.iter().zip(EMBEDDED) {
            let now = load_bytes("now", png).unwrap();
            assert_eq!((t.width, t.height), (now.width, now.height));
            assert!(t.texels.get() == now.texels.get(), "{}", t.name);
        }
    }

    #[test]
    fn bad_bytes_are_errors_that_name_the_file() {
        let e = load_bytes("x.png", b"not an image at all").unwrap_err();
        assert_eq!(e.file, "x.png");
        assert!(e.reason.contains("not an image"), "{e}");
        let png = EMBEDDED[0].1;
        let e = load_bytes("cut.png", &png[..png.len() / 2]).unwrap_err();
        assert!(e.to_string().starts_with("cut.png: cannot decode"), "{e}");
    }
}
