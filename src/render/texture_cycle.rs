//! The renderer's textures: the cycle the scene's 1-based indices pick from, checked against
//! the driver before they are given ([`fitting`]) and uploaded on the first frame that
//! samples them. A reload decodes the workspace's changed files once (`textures::reread`)
//! and gives the renderer the new cycle.
//!
//! The upload waits for a frame that samples the texture because most frames sample none:
//! the default scene draws without textures, and uploading the nine defaults (every mipmap
//! level made on the CPU) would be a large part of `relief shot`'s start-up
//! (docs/performance.md).

use super::Renderer;
use crate::gpu::texture::{Texture, UploadError};
use crate::gpu::Gpu;
use crate::textures::TextureImage;
use std::cell::OnceCell;

/// A texture of the cycle: the decoded file, checked against the driver's limits, and its GL
/// texture once a frame has sampled it.
pub(super) struct LiveTexture {
    pub name: String,
    pub hash: u64,
    /// The texels to upload (shared with the session's CPU copy, see [`TextureImage`]).
    image: TextureImage,
    gpu: Gpu,
    /// None inside: the upload failed (logged; the frame draws as without the texture).
    texture: OnceCell<Option<Texture>>,
}

impl LiveTexture {
    /// Uploads nothing yet.
    fn new(gpu: &Gpu, image: &TextureImage) -> LiveTexture {
        LiveTexture {
            name: image.name.clone(),
            hash: image.hash,
            image: image.clone(),
            gpu: gpu.clone(),
            texture: OnceCell::new(),
        }
    }

    /// The GL texture, uploaded now if this is the first frame that samples it.
    fn texture(&self) -> Option<&Texture> {
        self.texture
            .get_or_init(|| match Texture::new(&self.gpu, &self.image) {
                Ok(t) => Some(t),
                Err(e) => {
                    log::warn!("{e}");
                    None
                }
            })
            .as_ref()
    }
}

/// The images of `images` that the driver can hold (their size), in order, and one error
/// line per image it refuses (too large): what a renderer's texture cycle, a session's CPU
/// copies and the scene's texture count are all made from.
pub fn fitting(gpu: &Gpu, images: Vec<TextureImage>) -> (Vec<TextureImage>, Vec<UploadError>) {
    let mut errors = Vec::new();
    let fit = images
        .into_iter()
        .filter(|image| match Texture::fits(gpu, image) {
            Ok(()) => true,
            Err(e) => {
                errors.push(e);
                false
            }
        })
        .collect();
    (fit, errors)
}

impl Renderer {
    /// Sets the texture cycle (1-based in the scene) to `images`, which [`fitting`] has
    /// checked; each texture is uploaded on the first frame that samples it, and one whose
    /// file did not change (same name and bytes) keeps its upload.
    pub fn set_textures(&mut self, gpu: &Gpu, images: &[TextureImage]) {
        let mut old: std::collections::HashMap<(String, u64), LiveTexture> = self
            .textures
            .drain(..)
            .map(|t| ((t.name.clone(), t.hash), t))
            .collect();
        self.textures = images
            .iter()
            .map(|image| {
                old.remove(&(image.name.clone(), image.hash))
                    .unwrap_or_else(|| LiveTexture::new(gpu, image))
            })
            .collect();
    }

    /// How many textures the cycle has.
    pub fn texture_count(&self) -> usize {
        self.textures.len()
    }

    /// The images of the cycle, in order (what a reload compares the files with).
    pub fn images(&self) -> Vec<TextureImage> {
        self.textures.iter().map(|t| t.image.clone()).collect()
    }

    /// The texture files in cycle order (for the HUD).
    pub fn texture_names(&self) -> Vec<String> {
        self.textures.iter().map(|t| t.name.clone()).collect()
    }

    /// The texture for a 1-based scene index, if it exists.
    pub(super) fn texture(&self, index: usize) -> Option<&Texture> {
        index
            .checked_sub(1)
            .and_then(|i| self.textures.get(i))
            .and_then(LiveTexture::texture)
    }
}
