//! The renderer's answers to a script's `probe(px, py)` and `height(x, y)`: world position,
//! normal, texture coordinates and colour read back from the numeric outputs, and the CPU evaluation of the same
//! surface, so scene tests can hold the GPU to the CPU.

use super::render_frame;
use crate::gpu::framebuffer::{Framebuffer, PixelFormat};
use crate::gpu::GpuError;
use crate::gpu::{Gpu, Target};
use crate::render::{Output, Renderer};
use crate::scene::Scene;
use crate::script::api::{Host, Probe};
use crate::script::bridge::HostError;
use crate::script::bridge::COUNTERS;
use crate::script::ScriptError;
use crate::script::ScriptSet;
use crate::textures::TextureError;
use crate::textures::TextureImage;

pub struct RenderHost<'a> {
    pub gpu: &'a Gpu,
    pub renderer: &'a Renderer,
    pub scripts: &'a ScriptSet,
    /// The decoded textures, in the renderer's order (for texture displacement).
    pub textures: &'a [TextureImage],
    /// The frames of the last two probed scenes, the newest first, left on the GPU: probing
    /// many pixels renders once and reads back only those pixels, and going back and forth
    /// between two states (a key pressed and pressed again) renders each once. Position,
    /// normal, surface position, surface normal and texture coordinates, then colour.
    cache: Vec<Probed>,
    /// What the closure has read from the GPU so far, folded ([`mixed`]): its probes and
    /// triangle counts. Two shaders that draw the same read the same.
    seen: u64,
}

/// `seed` with `bytes` folded in: a fingerprint of what a run read, in order. The same
/// build of relief gives the same value for the same reads in any process.
pub fn mixed(seed: u64, bytes: &[u8]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::hash::DefaultHasher::new();
    seed.hash(&mut h);
    bytes.hash(&mut h);
    h.finish()
}

type Probed = (Scene, [Framebuffer; 6]);

/// How many probed scenes [`RenderHost`] keeps.
const KEPT: usize = 2;

impl<'a> RenderHost<'a> {
    pub fn new(
        gpu: &'a Gpu,
        renderer: &'a Renderer,
        scripts: &'a ScriptSet,
        textures: &'a [TextureImage],
    ) -> RenderHost<'a> {
        RenderHost {
            gpu,
            renderer,
            scripts,
            textures,
            cache: Vec::new(),
            seen: 0,
        }
    }

    /// What the closure has read from the GPU through this host, folded.
    pub fn seen(&self) -> u64 {
        self.seen
    }

    fn frames(&mut self, scene: &Scene) -> Result<&Probed, HostCallError> {
        if let Some(at) = self.cache.iter().position(|(s, _)| s == scene) {
            let hit = self.cache.remove(at);
            self.cache.insert(0, hit);
        } else {
            let (w, h) = scene.viewport;
            let render = |output| -> Result<Framebuffer, HostCallError> {
                let format = match output {
                    Output::Color => PixelFormat::Rgba8,
                    _ => PixelFormat::Rgba32F,
                };
                let fb = Framebuffer::new(self.gpu, w, h, format)?;
                self.renderer
                    .draw(self.gpu, scene, &Target::Offscreen(&fb), output);
                Ok(fb)
            };
            let frames = [
                render(Output::Position)?,
                render(Output::Normal)?,
                render(Output::SurfacePosition)?,
                render(Output::SurfaceNormal)?,
                render(Output::TexCoord)?,
                render(Output::Color)?,
            ];
            self.cache.insert(0, (scene.clone(), frames));
            self.cache.truncate(KEPT);
        }
        self.cache.first().ok_or(HostCallError::NoFrame)
    }
}

/// Why the renderer could not answer a script's `probe`, `height`, `texel` or `get`.
#[derive(Debug, thiserror::Error)]
pub enum HostCallError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error("probe: no frame")]
    NoFrame,
    #[error("get(): the driver gave no counters for the frame")]
    NoCounters,
    /// (px, py) and the frame's logical size.
    #[error("probe({px}, {py}): outside the {w}x{h} frame")]
    Outside { px: f64, py: f64, w: f32, h: f32 },
    #[error("texel({0}, …): texture {0} is not loaded")]
    NoTexel(usize),
    #[error("height(): texture {0} is not loaded")]
    NoHeightTexture(usize),
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error(transparent)]
    Script(#[from] ScriptError),
}

impl Host for RenderHost<'_> {
    fn counters(&mut self, scene: &Scene) -> Result<Vec<(&'static str, f64)>, HostError> {
        self.renderer.enable_stats(self.gpu);
        render_frame(self.gpu, self.renderer, scene, Output::Color).map_err(HostCallError::from)?;
        let s = self
            .renderer
            .wait_stats()
            .ok_or(HostCallError::NoCounters)?;
        // The count is what was drawn; the times are not.
        self.seen = mixed(self.seen, &s.primitives.to_le_bytes());
        let values = [s.primitives as f64, s.surface_ms, s.deco_ms, s.frame_ms];
        Ok(COUNTERS.into_iter().zip(values).collect())
    }

    fn probe(&mut self, scene: &Scene, px: f64, py: f64) -> Result<Probe, HostError> {
        // Logical pixels, as the mouse counts them (the same as device pixels headless).
        let (w, h) = scene.logical_size(scene.viewport.0, scene.viewport.1);
        if !(px >= 0.0 && py >= 0.0 && px < w as f64 && py < h as f64) {
            return Err(HostCallError::Outside { px, py, w, h }.into());
        }
        let s = scene.scale as f64;
        let (x, y) = (
            ((px * s) as u32).min(scene.viewport.0 - 1),
            ((py * s) as u32).min(scene.viewport.1 - 1),
        );
        let (_, [p, n, sp, sn, t, c]) = self.frames(scene)?;
        let [p, n, sp, sn, t] = [p, n, sp, sn, t].map(|fb| fb.pixel_rgba32f(x, y));
        let c = c.pixel_rgba8(x, y);
        let read: Vec<u8> = [p, n, sp, sn, t]
            .iter()
            .flat_map(|v| v.iter().flat_map(|f| f.to_le_bytes()))
            .chain(c)
            .collect();
        self.seen = mixed(self.seen, &read);
        Ok(Probe {
            hit: p[3] > 0.0,
            position: [p[0], p[1], p[2]],
            normal: [n[0], n[1], n[2]],
            surface_position: [sp[0], sp[1], sp[2]],
            surface_normal: [sn[0], sn[1], sn[2]],
            texcoord: [t[0], t[1]],
            color: [
                c[0] as f32 / 255.0,
                c[1] as f32 / 255.0,
                c[2] as f32 / 255.0,
            ],
        })
    }

    fn texel(&mut self, t: usize, u: f64, v: f64) -> Result<[f32; 3], HostError> {
        let texture = self
            .textures
            .get(t.wrapping_sub(1))
            .ok_or(HostCallError::NoTexel(t))?;
        let [r, g, b, _] = texture
            .sample(u as f32, v as f32)
            .map_err(HostCallError::from)?;
        Ok([r, g, b])
    }

    fn height(&mut self, scene: &Scene, x: f64, y: f64) -> Result<f64, HostError> {
        if !scene.displace {
            return Ok(0.0);
        }
        // The CPU reads params and time from the scene, as the GPU's uniforms do.
        for p in &scene.params {
            self.scripts.set_value(&p.name, p.value);
        }
        self.scripts.set_value("time", scene.time);
        if scene.displace_texture != 0 {
            let t = self
                .textures
                .get(scene.displace_texture - 1)
                .ok_or(HostCallError::NoHeightTexture(scene.displace_texture))?;
            let z = t.displacement(scene.z_scale, x as f32, y as f32);
            return Ok(z.map(f64::from).map_err(HostCallError::from)?);
        }
        let z = self
            .scripts
            .eval(scene.active_function(), x, y)
            .map_err(HostCallError::from)?;
        Ok(scene.z_scale as f64 * z)
    }
}
