//! What a session draws with: a current context, the one [`Renderer`], the caption painter,
//! the reference renderer (key r) and the CPU copies of the textures (for `height()`). Every
//! colour frame it makes, into the window or an off-screen target, is [`Renderer::draw`]
//! (or the reference's, or the difference of the two) with the timeline's captions painted
//! over it at the scene's scale, so the window, F12, `shot`, `record` and `test` see the same
//! pixels (ARCHITECTURE.md, "One session").

use crate::build::Builder;
use crate::caption::CaptionPainter;
use crate::capture::difference::difference;
use crate::capture::host::RenderHost;
use crate::capture::{render_frame, Frame, Offscreen, OffscreenError};
use crate::gpu::framebuffer::{blit_image, Framebuffer, PixelFormat};
use crate::gpu::headless::Headless;
use crate::gpu::texture::UploadError;
use crate::gpu::{Gpu, GpuError, Target};
use crate::render::{Kind, Output, Renderer};
use crate::scene::{Compare, Scene};
use crate::script::ScriptSet;
use crate::textures::TextureImage;
use crate::workspace::Workspace;
use image::RgbaImage;

use super::SessionError;

pub struct Canvas {
    pub gpu: Gpu,
    pub renderer: Renderer,
    /// What makes and installs the renderer's programs (reloads, baked variants).
    pub builder: Builder,
    /// The decoded textures, in the renderer's order (texture displacement on the CPU).
    pub textures: Vec<TextureImage>,
    /// What the timeline's closures have read from the GPU (probes, counts), folded
    /// (`capture::host::mixed`): a test run compares runs by it (`relief lab check`'s
    /// equivalent mutants).
    pub observed: u64,
    views: Views,
}

/// What frames are made with besides the workspace's renderer, each made on first use: a
/// frame without a caption never pays for the painter, one of your shaders never for the
/// reference.
pub(super) struct Views {
    captions: Option<CaptionPainter>,
    /// The workspace whose generated surfaces (scripts) the reference draws too.
    workspace: Workspace,
    /// The built-in reference solution: the embedded shaders, with the same textures, and
    /// its baked variants.
    reference: Option<(Renderer, Builder)>,
}

impl Views {
    fn new(workspace: &Workspace) -> Views {
        Views {
            captions: None,
            workspace: workspace.clone(),
            reference: None,
        }
    }

    /// The reference renderer, made now if need be.
    fn reference(
        &mut self,
        gpu: &Gpu,
        textures: &[TextureImage],
    ) -> Result<&mut (Renderer, Builder), SessionError> {
        let r = match self.reference.take() {
            Some(r) => r,
            None => {
                let mut r = Renderer::new(gpu, &self.workspace.default_shaders())
                    .map_err(SessionError::Reference)?;
                r.set_textures(gpu, textures);
                (r, Builder::default())
            }
        };
        Ok(self.reference.insert(r))
    }

    /// Makes the caption painter now if a frame with `captions` or a legend needs it; true
    /// when it does.
    fn need_painter(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        captions: &[&str],
    ) -> Result<bool, SessionError> {
        if captions.is_empty() && scene.compare != Compare::Difference {
            return Ok(false);
        }
        if self.captions.is_none() {
            self.captions = Some(CaptionPainter::new(gpu)?);
        }
        Ok(true)
    }
}

impl Canvas {
    /// `renderer` drawing with `gpu`; `textures` are the images it was given, `workspace` the
    /// one its programs came from (the reference view draws its generated surfaces too).
    pub fn new(
        gpu: &Gpu,
        renderer: Renderer,
        textures: Vec<TextureImage>,
        workspace: &Workspace,
    ) -> Canvas {
        Canvas {
            gpu: gpu.clone(),
            renderer,
            builder: Builder::default(),
            textures,
            observed: 0,
            views: Views::new(workspace),
        }
    }

    /// A headless context with the programs of `workspace` and `textures` uploaded; the
    /// messages of textures the driver refused come back beside it.
    pub fn headless(
        workspace: &Workspace,
        textures: Vec<TextureImage>,
    ) -> Result<(Canvas, Vec<UploadError>), OffscreenError> {
        let (offscreen, refused) = Offscreen::new(workspace, &textures)?;
        Ok(Canvas::from_offscreen(offscreen, refused, workspace))
    }

    /// [`Canvas::headless`] on a context made beforehand, linking the programs of `kinds`
    /// now and the others on first use.
    pub fn on(
        headless: Headless,
        workspace: &Workspace,
        textures: Vec<TextureImage>,
        kinds: &[Kind],
    ) -> Result<(Canvas, Vec<UploadError>), OffscreenError> {
        let (offscreen, refused) = Offscreen::on(headless, workspace, &textures, kinds)?;
        Ok(Canvas::from_offscreen(offscreen, refused, workspace))
    }

    fn from_offscreen(
        offscreen: Offscreen,
        refused: Vec<UploadError>,
        workspace: &Workspace,
    ) -> (Canvas, Vec<UploadError>) {
        let Offscreen {
            renderer,
            builder,
            headless,
            textures,
        } = offscreen;
        // The context lives as long as the Gpu (and every GL object made with it).
        let mut canvas = Canvas::new(&headless.gpu, renderer, textures, workspace);
        canvas.builder = builder;
        (canvas, refused)
    }

    /// After a reload that changed the scripts' surfaces or the textures: the reference is
    /// made again, from `workspace`, when it is next shown.
    pub fn reload_reference(&mut self, workspace: &Workspace) {
        self.views.workspace = workspace.clone();
        self.views.reference = None;
    }

    /// Draws `scene` into `target` with `captions` over it (what the window shows).
    pub fn draw(
        &mut self,
        scene: &Scene,
        captions: &[&str],
        target: &Target,
    ) -> Result<(), SessionError> {
        // The frame's baked variant, if it draws with one (the reference's is made in `draw`).
        if scene.compare == Compare::Yours {
            self.builder
                .prepare(&self.gpu, &mut self.renderer, scene, target);
        }
        let (gpu, renderer, textures, views) = self.parts();
        draw(gpu, renderer, textures, views, scene, captions, target)
    }

    /// The colour frame of `scene` with `captions`, read back: what F12, `screenshot(name)`,
    /// `relief shot` and the golden comparisons write.
    pub fn frame(&mut self, scene: &Scene, captions: &[&str]) -> Result<RgbaImage, SessionError> {
        let (gpu, renderer, textures, views) = self.parts();
        color_frame(gpu, renderer, textures, views, scene, captions)
    }

    /// Any output of `scene` from your shaders, without captions (the numeric outputs of
    /// `shot --aov`).
    pub fn render(&self, scene: &Scene, output: Output) -> Result<Frame, GpuError> {
        render_frame(&self.gpu, &self.renderer, scene, output)
    }

    /// The renderer's answers to `probe()` and `height()` for `scripts`.
    pub fn host<'a>(&'a self, scripts: &'a ScriptSet) -> RenderHost<'a> {
        RenderHost::new(&self.gpu, &self.renderer, scripts, &self.textures)
    }

    /// What probes read beside the views, for a cue's [`super::Moment`].
    pub(super) fn parts(&mut self) -> CanvasParts<'_> {
        (&self.gpu, &self.renderer, &self.textures, &mut self.views)
    }
}

pub(super) type CanvasParts<'a> = (&'a Gpu, &'a Renderer, &'a [TextureImage], &'a mut Views);

/// Draws the view of `scene` that key r chose into `target`, and `captions` (and the
/// difference's legend) over it. The scene is drawn even when the captions cannot be
/// (their error comes back).
pub(super) fn draw(
    gpu: &Gpu,
    renderer: &Renderer,
    textures: &[TextureImage],
    views: &mut Views,
    scene: &Scene,
    captions: &[&str],
    target: &Target,
) -> Result<(), SessionError> {
    // Made before drawing: making the painter sets GL state.
    let painter = views.need_painter(gpu, scene, captions);
    let differs = match scene.compare {
        Compare::Yours => {
            renderer.draw(gpu, scene, target, Output::Color);
            None
        }
        Compare::Reference => {
            let (reference, builder) = views.reference(gpu, textures)?;
            builder.prepare(gpu, reference, scene, target);
            reference.draw(gpu, scene, target, Output::Color);
            None
        }
        Compare::Difference => {
            let yours = color(render_frame(gpu, renderer, scene, Output::Color))?;
            let (reference, _) = views.reference(gpu, textures)?;
            let theirs = color(render_frame(gpu, reference, scene, Output::Color))?;
            let (heat, differs) = difference(&yours, &theirs);
            blit_image(gpu, &heat, target)?;
            Some(differs)
        }
    };
    if painter? {
        if let Some(p) = views.captions.as_mut() {
            let (w, h) = target.size();
            p.paint(w, h, scene.scale, captions, differs.as_ref());
        }
    }
    Ok(())
}

fn color(frame: Result<Frame, GpuError>) -> Result<RgbaImage, SessionError> {
    match frame? {
        Frame::Color(img) => Ok(img),
        Frame::Float(_) => Err(SessionError::NotColor),
    }
}

/// [`draw`] into an off-screen target of the scene's size, read back.
pub(super) fn color_frame(
    gpu: &Gpu,
    renderer: &Renderer,
    textures: &[TextureImage],
    views: &mut Views,
    scene: &Scene,
    captions: &[&str],
) -> Result<RgbaImage, SessionError> {
    let (w, h) = scene.viewport;
    let fb = Framebuffer::new(gpu, w, h, PixelFormat::Rgba8)?;
    draw(
        gpu,
        renderer,
        textures,
        views,
        scene,
        captions,
        &Target::Offscreen(&fb),
    )?;
    Ok(fb.read_rgba8())
}
