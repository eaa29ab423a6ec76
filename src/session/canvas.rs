//! What a session draws with: a current context, the one [`Renderer`], the caption painter
//! and the CPU copies of the textures (for `height()`). Every colour frame it makes, into the
//! window or an off-screen target, is [`Renderer::draw`] with the timeline's captions painted
//! over it at the scene's scale, so the window, F12, `shot`, `record` and `test` see the same
//! pixels (ARCHITECTURE.md, "One session").

use crate::caption::CaptionPainter;
use crate::capture::host::RenderHost;
use crate::capture::{render_captioned, render_frame, Frame, Offscreen, OffscreenError};
use crate::gpu::headless::Headless;
use crate::gpu::{Gpu, Target};
use crate::render::{Kind, Output, Renderer};
use crate::scene::Scene;
use crate::script::ScriptSet;
use crate::shader_pp::Loader;
use crate::textures::TextureImage;
use image::RgbaImage;

pub struct Canvas {
    pub gpu: Gpu,
    pub renderer: Renderer,
    /// The decoded textures, in the renderer's order (texture displacement on the CPU).
    pub textures: Vec<TextureImage>,
    /// Made for the first frame with a caption: a frame without one never pays for it.
    captions: Option<CaptionPainter>,
}

impl Canvas {
    /// `renderer` drawing with `gpu`; `textures` are the images it was given.
    pub fn new(gpu: &Gpu, renderer: Renderer, textures: Vec<TextureImage>) -> Canvas {
        Canvas {
            gpu: gpu.clone(),
            renderer,
            textures,
            captions: None,
        }
    }

    /// A headless context with the programs of `loader` and `textures` uploaded; the
    /// messages of textures the driver refused come back beside it.
    pub fn headless(
        loader: &dyn Loader,
        textures: Vec<TextureImage>,
    ) -> Result<(Canvas, Vec<String>), OffscreenError> {
        let (offscreen, refused) = Offscreen::new(loader, &textures)?;
        Ok(Canvas::from_offscreen(offscreen, textures, refused))
    }

    /// [`Canvas::headless`] on a context made beforehand, linking the programs of `kinds`
    /// now and the others on first use.
    pub fn on(
        headless: Headless,
        loader: &dyn Loader,
        textures: Vec<TextureImage>,
        kinds: &[Kind],
    ) -> Result<(Canvas, Vec<String>), OffscreenError> {
        let (offscreen, refused) = Offscreen::on(headless, loader, &textures, kinds)?;
        Ok(Canvas::from_offscreen(offscreen, textures, refused))
    }

    fn from_offscreen(
        offscreen: Offscreen,
        textures: Vec<TextureImage>,
        refused: Vec<String>,
    ) -> (Canvas, Vec<String>) {
        let Offscreen { renderer, headless } = offscreen;
        // The context lives as long as the Gpu (and every GL object made with it).
        (Canvas::new(&headless.gpu, renderer, textures), refused)
    }

    /// Draws `scene` into `target` with `captions` over it (what the window shows).
    /// The scene is drawn even when the captions cannot be (their error comes back).
    pub fn draw(
        &mut self,
        scene: &Scene,
        captions: &[&str],
        target: &Target,
    ) -> Result<(), String> {
        // Made before drawing: making the painter sets GL state.
        let painter = painter(&self.gpu, &mut self.captions, captions);
        self.renderer.draw(&self.gpu, scene, target, Output::Color);
        if let Some(p) = painter? {
            let (w, h) = target.size();
            p.paint(w, h, scene.scale, captions);
        }
        Ok(())
    }

    /// The colour frame of `scene` with `captions`, read back: what F12, `screenshot(name)`,
    /// `relief shot` and the golden comparisons write.
    pub fn frame(&mut self, scene: &Scene, captions: &[&str]) -> Result<RgbaImage, String> {
        color_frame(
            &self.gpu,
            &self.renderer,
            &mut self.captions,
            scene,
            captions,
        )
    }

    /// Any output of `scene`, without captions (the numeric outputs of `shot --aov`).
    pub fn render(&self, scene: &Scene, output: Output) -> Result<Frame, String> {
        render_frame(&self.gpu, &self.renderer, scene, output).map_err(|e| e.to_string())
    }

    /// The renderer's answers to `probe()` and `height()` for `scripts`.
    pub fn host<'a>(&'a self, scripts: &'a ScriptSet) -> RenderHost<'a> {
        RenderHost::new(&self.gpu, &self.renderer, scripts, &self.textures)
    }

    /// What probes read beside the caption painter, for a cue's [`super::Moment`].
    pub(super) fn parts(&mut self) -> CanvasParts<'_> {
        (
            &self.gpu,
            &self.renderer,
            &self.textures,
            &mut self.captions,
        )
    }
}

pub(super) type CanvasParts<'a> = (
    &'a Gpu,
    &'a Renderer,
    &'a [TextureImage],
    &'a mut Option<CaptionPainter>,
);

/// The painter for `captions`, made on first use.
fn painter<'a>(
    gpu: &Gpu,
    slot: &'a mut Option<CaptionPainter>,
    captions: &[&str],
) -> Result<Option<&'a mut CaptionPainter>, String> {
    if captions.is_empty() {
        return Ok(None);
    }
    if slot.is_none() {
        *slot = Some(CaptionPainter::new(gpu)?);
    }
    Ok(slot.as_mut())
}

pub(super) fn color_frame(
    gpu: &Gpu,
    renderer: &Renderer,
    slot: &mut Option<CaptionPainter>,
    scene: &Scene,
    captions: &[&str],
) -> Result<RgbaImage, String> {
    let frame = match painter(gpu, slot, captions)? {
        Some(p) => render_captioned(gpu, renderer, scene, p, captions).map(Frame::Color),
        None => render_frame(gpu, renderer, scene, Output::Color),
    };
    match frame.map_err(|e| e.to_string())? {
        Frame::Color(img) => Ok(img),
        Frame::Float(_) => Err("a colour frame came back as floats".into()),
    }
}
