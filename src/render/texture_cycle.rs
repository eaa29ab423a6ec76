//! The renderer's textures: the cycle the scene's 1-based indices pick from, checked when
//! given and uploaded on the first frame that samples them, refreshed from the workspace's
//! textures/ folder when a file changes (a file that no longer decodes keeps its last good
//! version).
//!
//! The upload waits for a frame that samples the texture because most frames sample none:
//! the default scene draws without textures, and uploading the nine defaults (every mipmap
//! level made on the CPU) would be a large part of `relief shot`'s start-up
//! (docs/performance.md).

use super::Renderer;
use crate::gpu::texture::Texture;
use crate::gpu::Gpu;
use crate::textures::{self, TextureImage};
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
    /// Checks `image` against the driver (its size); uploads nothing yet.
    fn new(gpu: &Gpu, image: &TextureImage) -> Result<LiveTexture, String> {
        Texture::fits(gpu, image)?;
        Ok(LiveTexture {
            name: image.name.clone(),
            hash: image.hash,
            image: image.clone(),
            gpu: gpu.clone(),
            texture: OnceCell::new(),
        })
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

impl Renderer {
    /// Sets the texture cycle (1-based in the scene); each texture is uploaded on the first
    /// frame that samples it. Returns one error line per texture the driver refuses (too
    /// large); those are left out and the others keep their order.
    pub fn set_textures(&mut self, gpu: &Gpu, images: &[TextureImage]) -> Vec<String> {
        let mut errors = Vec::new();
        let mut textures = Vec::new();
        for image in images {
            match LiveTexture::new(gpu, image) {
                Ok(texture) => textures.push(texture),
                Err(e) => errors.push(e),
            }
        }
        self.textures = textures;
        errors
    }

    /// Re-reads a textures/ folder: unchanged files keep their texture, changed ones are
    /// decoded and uploaded, and a file that fails keeps its previous texture. Returns
    /// whether the cycle changed and one line per problem.
    pub fn refresh_textures(&mut self, gpu: &Gpu, dir: &std::path::Path) -> (bool, Vec<String>) {
        let files = match textures::list_dir(dir) {
            Ok(f) => f,
            Err(e) => return (false, vec![e.to_string()]),
        };
        let mut old: std::collections::HashMap<String, LiveTexture> = self
            .textures
            .drain(..)
            .map(|t| (t.name.clone(), t))
            .collect();
        let (mut changed, mut errors, mut next) = (false, Vec::new(), Vec::new());
        for path in files {
            let name = crate::paths::shown(&path);
            let previous = old.remove(&name);
            let loaded = std::fs::read(&path)
                .map_err(|e| format!("{name}: {e}"))
                .and_then(|bytes| {
                    let hash = textures::hash_bytes(&bytes);
                    if previous.as_ref().is_some_and(|p| p.hash == hash) {
                        return Ok(None);
                    }
                    let mut image =
                        textures::load_bytes(&name, &bytes).map_err(|e| e.to_string())?;
                    image.hash = hash;
                    LiveTexture::new(gpu, &image).map(Some)
                });
            match (loaded, previous) {
                (Ok(None), Some(prev)) => next.push(prev),
                (Ok(Some(fresh)), _) => {
                    changed = true;
                    next.push(fresh);
                }
                (Err(e), Some(prev)) => {
                    errors.push(format!("{e} (the previous version stays)"));
                    next.push(prev);
                }
                (Err(e), None) => errors.push(format!("{e} (skipped)")),
                (Ok(None), None) => {}
            }
        }
        changed |= !old.is_empty();
        self.textures = next;
        (changed, errors)
    }

    pub fn texture_count(&self) -> usize {
        self.textures.len()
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
