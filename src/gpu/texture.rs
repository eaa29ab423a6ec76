//! 2D textures: RGBA16 upload with mipmaps, clamp-to-edge, bound to a unit for drawing.

use super::{Context, Gpu};
use crate::textures::TextureImage;
use glow::HasContext;
use std::rc::Rc;
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

/// Textures alive right now (leak checks).
pub static LIVE_TEXTURES: AtomicUsize = AtomicUsize::new(0);
/// The highest texture name the driver has given relief (bounds [`driver_count`]).
static HIGHEST_NAME: AtomicU32 = AtomicU32::new(0);

/// How many texture objects the driver itself says exist among the names it has ever given
/// relief (`glIsTexture` over 1..=highest): a check of [`LIVE_TEXTURES`] that does not trust
/// it; for leak tests.
#[doc(hidden)]
pub fn driver_count(gpu: &Gpu) -> usize {
    let highest = HIGHEST_NAME.load(Ordering::Relaxed);
    (1..=highest)
        .filter_map(std::num::NonZeroU32::new)
        // SAFETY: a pure query; any name is a valid argument.
        .filter(|&name| unsafe { gpu.gl.is_texture(glow::NativeTexture(name)) })
        .count()
}

/// Why a texture or a mesh could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UploadError {
    /// The driver refused to make an object (glow's own wording).
    #[error("{0}")]
    Driver(String),
    #[error("{name}: larger than this driver's {max} pixels a side")]
    TooLarge { name: String, max: u32 },
    /// The image's texels (or a mipmap level's) could not be had.
    #[error(transparent)]
    Texels(#[from] crate::textures::TextureError),
}

impl From<String> for UploadError {
    fn from(driver: String) -> UploadError {
        UploadError::Driver(driver)
    }
}

// The texture cycle (render/texture_cycle.rs) still reports a refused texture as its line
// of text.
impl From<UploadError> for String {
    fn from(e: UploadError) -> String {
        e.to_string()
    }
}

pub struct Texture {
    gl: Rc<Context>,
    raw: glow::Texture,
}

impl Texture {
    /// Whether the driver takes `image` (its size), without uploading anything: the
    /// renderer checks this when it is given a texture and uploads on first use.
    pub fn fits(gpu: &Gpu, image: &TextureImage) -> Result<(), UploadError> {
        // SAFETY: a plain query.
        let max = unsafe { gpu.gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE) }.max(0) as u32;
        if image.width > max || image.height > max {
            return Err(UploadError::TooLarge {
                name: image.name.clone(),
                max,
            });
        }
        Ok(())
    }

    pub fn new(gpu: &Gpu, image: &TextureImage) -> Result<Texture, UploadError> {
        Texture::fits(gpu, image)?;
        // Every mipmap level, made on the CPU (see TextureImage::half) before any GL object
        // exists, so that texels that cannot be had leave nothing behind.
        let mut levels = vec![std::borrow::Cow::Borrowed(image)];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.half()?;
            levels.push(std::borrow::Cow::Owned(next));
        }
        let texels = levels
            .iter()
            .map(|l| l.texels.get())
            .collect::<Result<Vec<&[u16]>, _>>()?;
        let gl = gpu.gl.clone();
        // SAFETY: uploading exactly width*height RGBA16 texels into a texture we own.
        unsafe {
            // The renderer uploads a texture on the first frame that samples it, after it may
            // have bound another one to the active unit: the upload leaves that binding alone.
            let bound = gl.get_parameter_texture(glow::TEXTURE_BINDING_2D);
            let raw = gl.create_texture()?;
            HIGHEST_NAME.fetch_max(raw.0.get(), Ordering::Relaxed);
            gl.bind_texture(glow::TEXTURE_2D, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 2);
            for (level, (l, texels)) in levels.iter().zip(&texels).enumerate() {
                gl.tex_image_2d(
                    glow::TEXTURE_2D,
                    level as i32,
                    glow::RGBA16 as i32,
                    l.width as i32,
                    l.height as i32,
                    0,
                    glow::RGBA,
                    glow::UNSIGNED_SHORT,
                    glow::PixelUnpackData::Slice(Some(bytemuck::cast_slice::<u16, u8>(texels))),
                );
            }
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MIN_FILTER,
                glow::LINEAR_MIPMAP_LINEAR as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MAG_FILTER,
                glow::LINEAR as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_WRAP_S,
                glow::CLAMP_TO_EDGE as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_WRAP_T,
                glow::CLAMP_TO_EDGE as i32,
            );
            gl.bind_texture(glow::TEXTURE_2D, bound);
            LIVE_TEXTURES.fetch_add(1, Ordering::Relaxed);
            Ok(Texture { gl, raw })
        }
    }

    /// A 1x1 texture with nearest filtering and no mipmaps, for the units whose sampler a
    /// frame does not use (the shaders sample them whatever their flags say). Left with a
    /// real texture bound, llvmpipe runs its whole mipmapped sampling path (derivatives,
    /// level of detail) for a value the shader throws away, a cost on every frame.
    pub fn placeholder(gpu: &Gpu) -> Result<Texture, UploadError> {
        let gl = gpu.gl.clone();
        // SAFETY: uploading one RGBA8 texel into a texture we own.
        unsafe {
            let raw = gl.create_texture()?;
            HIGHEST_NAME.fetch_max(raw.0.get(), Ordering::Relaxed);
            gl.bind_texture(glow::TEXTURE_2D, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::RGBA8 as i32,
                1,
                1,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(&[0, 0, 0, 255])),
            );
            for (name, value) in [
                (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
                (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
                (glow::TEXTURE_MAX_LEVEL, 0),
            ] {
                gl.tex_parameter_i32(glow::TEXTURE_2D, name, value as i32);
            }
            gl.bind_texture(glow::TEXTURE_2D, None);
            LIVE_TEXTURES.fetch_add(1, Ordering::Relaxed);
            Ok(Texture { gl, raw })
        }
    }

    /// Binds to texture unit `unit` (0-based).
    pub fn bind(&self, unit: u32) {
        // SAFETY: binding our own texture.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0 + unit);
            self.gl.bind_texture(glow::TEXTURE_2D, Some(self.raw));
        }
    }
}

impl Drop for Texture {
    fn drop(&mut self) {
        LIVE_TEXTURES.fetch_sub(1, Ordering::Relaxed);
        // SAFETY: deleting our own texture while the context is current.
        unsafe { self.gl.delete_texture(self.raw) }
    }
}
