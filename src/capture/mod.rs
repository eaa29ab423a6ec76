//! Frames off the GPU: render a scene off-screen, read it back, write PNG or float32 EXR, and
//! compare images with goldens (image-compare), writing actual and diff images on failure.

pub mod difference;
pub mod golden;
pub mod host;
pub mod record;

use crate::build::Builder;
use crate::caption::CaptionPainter;
use crate::gpu::headless::Headless;
use crate::gpu::texture::UploadError;
use crate::gpu::{Framebuffer, Gpu, GpuError, PixelFormat, Target};
use crate::render::{fitting, Kind, Output, RenderError, Renderer};
use crate::scene::Command;
use crate::scene::Scene;
use crate::shader_pp::Loader;
use crate::textures::TextureImage;
use image::{Rgba32FImage, RgbaImage};
use std::path::Path;

/// One frame read back from the GPU.
pub enum Frame {
    Color(RgbaImage),
    /// Position or normal per pixel; alpha is 0 where nothing was drawn.
    Float(Rgba32FImage),
}

#[derive(Debug, thiserror::Error)]
pub enum CaptureError {
    #[error("{path}: cannot write: {source}")]
    Write {
        path: String,
        #[source]
        source: image::ImageError,
    },
}

impl Frame {
    /// Writes a colour frame as PNG (or any format the extension names) and a float frame as
    /// OpenEXR (float32 RGBA).
    pub fn save(&self, path: &Path) -> Result<(), CaptureError> {
        let png = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        let result = match self {
            // The recorder's encoder (fast deflate, one filter): the same bytes as a recorded
            // frame's, in about half the time of the adaptive filter (docs/performance.md).
            Frame::Color(img) if png => {
                return write_png(img, path).map_err(|source| CaptureError::Write {
                    path: path.display().to_string(),
                    source,
                })
            }
            // JPEG has no alpha channel, and the frame is opaque: its colour alone.
            Frame::Color(img)
                if matches!(
                    image::ImageFormat::from_path(path),
                    Ok(image::ImageFormat::Jpeg)
                ) =>
            {
                image::DynamicImage::ImageRgba8(img.clone())
                    .to_rgb8()
                    .save(path)
            }
            Frame::Color(img) => img.save(path),
            Frame::Float(img) => img.save_with_format(path, image::ImageFormat::OpenExr),
        };
        result.map_err(|source| CaptureError::Write {
            path: path.display().to_string(),
            source,
        })
    }
}

/// Writes `img` as PNG with the recorder's encoder, so every PNG relief writes (shot, F12,
/// a timeline's stills, recorded frames) has the same bytes for the same pixels. The error
/// is the reason alone (an I/O error reads as the OS's); callers name the file.
pub fn write_png(img: &RgbaImage, path: &Path) -> Result<(), image::ImageError> {
    let file = std::fs::File::create(path)?;
    let mut out = std::io::BufWriter::new(file);
    record::encode_png(img.as_raw(), img.width(), img.height(), &mut out)?;
    Ok(std::io::Write::flush(&mut out)?)
}

/// Draws `scene` off-screen at its viewport size and reads the result back.
pub fn render_frame(
    gpu: &Gpu,
    renderer: &Renderer,
    scene: &Scene,
    output: Output,
) -> Result<Frame, GpuError> {
    render_frame_with(gpu, renderer, scene, output, |_, _| {})
}

/// The colour frame with a timeline's captions burned in (what `record` and `test` see).
pub fn render_captioned(
    gpu: &Gpu,
    renderer: &Renderer,
    scene: &Scene,
    captions: &mut CaptionPainter,
    lines: &[&str],
) -> Result<RgbaImage, GpuError> {
    let frame = render_frame_with(gpu, renderer, scene, Output::Color, |w, h| {
        captions.paint(w, h, scene.scale, lines, None)
    })?;
    match frame {
        Frame::Color(img) => Ok(img),
        Frame::Float(_) => unreachable!("colour output gives an 8-bit frame"),
    }
}

/// [`render_frame`], with `over(width, height)` drawing into the target before readback.
pub fn render_frame_with(
    gpu: &Gpu,
    renderer: &Renderer,
    scene: &Scene,
    output: Output,
    over: impl FnOnce(u32, u32),
) -> Result<Frame, GpuError> {
    let (w, h) = scene.viewport;
    let format = match output {
        Output::Color => PixelFormat::Rgba8,
        _ => PixelFormat::Rgba32F,
    };
    let fb = Framebuffer::new(gpu, w, h, format)?;
    renderer.draw(gpu, scene, &Target::Offscreen(&fb), output);
    over(w, h);
    Ok(match format {
        PixelFormat::Rgba8 => Frame::Color(fb.read_rgba8()),
        PixelFormat::Rgba32F => Frame::Float(fb.read_rgba32f()),
    })
}

#[derive(Debug, thiserror::Error)]
pub enum OffscreenError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// A headless context with a renderer: what `shot`, `record` and the tests draw with.
pub struct Offscreen {
    pub renderer: Renderer,
    /// What rebuilds the renderer's programs when its shaders change (`build`).
    pub builder: Builder,
    pub headless: Headless,
    /// The renderer's texture cycle, as decoded (the driver's refusals left out).
    pub textures: Vec<TextureImage>,
}

impl Offscreen {
    /// A context, the programs from `loader`'s shaders, and `textures` uploaded. Textures the
    /// driver refuses are left out; their messages come back beside the result.
    pub fn new(
        loader: &dyn Loader,
        textures: &[TextureImage],
    ) -> Result<(Offscreen, Vec<UploadError>), OffscreenError> {
        let t = std::time::Instant::now();
        let headless = Headless::new()?;
        log::debug!("context in {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
        Offscreen::on(headless, loader, textures, &Kind::ALL)
    }

    /// [`Offscreen::new`] on a context made beforehand (`relief shot` makes it while its
    /// scripts and textures load), linking the programs of `kinds` now and the others on
    /// first use (see [`Renderer::new_for`]).
    pub fn on(
        headless: Headless,
        loader: &dyn Loader,
        textures: &[TextureImage],
        kinds: &[Kind],
    ) -> Result<(Offscreen, Vec<UploadError>), OffscreenError> {
        let t = std::time::Instant::now();
        let mut renderer = Renderer::new_for(&headless.gpu, loader, kinds)?;
        log::debug!("+ programs at {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
        let (textures, errors) = fitting(&headless.gpu, textures.to_vec());
        renderer.set_textures(&headless.gpu, &textures);
        log::debug!("+ textures at {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
        let offscreen = Offscreen {
            renderer,
            builder: Builder::default(),
            headless,
            textures,
        };
        Ok((offscreen, errors))
    }

    /// A default scene of `width`×`height` that knows this renderer's textures.
    pub fn scene(&self, width: u32, height: u32) -> Scene {
        let mut scene = Scene::default();
        scene.apply(Command::Resize { width, height });
        scene.apply(Command::TextureCount(self.textures.len()));
        scene
    }

    pub fn gpu(&self) -> &Gpu {
        &self.headless.gpu
    }

    pub fn render(&self, scene: &Scene, output: Output) -> Result<Frame, GpuError> {
        render_frame(&self.headless.gpu, &self.renderer, scene, output)
    }

    pub fn color(&self, scene: &Scene) -> Result<RgbaImage, GpuError> {
        match self.render(scene, Output::Color)? {
            Frame::Color(img) => Ok(img),
            Frame::Float(_) => unreachable!("colour output gives an 8-bit frame"),
        }
    }

    pub fn floats(&self, scene: &Scene, output: Output) -> Result<Rgba32FImage, GpuError> {
        match self.render(scene, output)? {
            Frame::Float(img) => Ok(img),
            Frame::Color(img) => Ok(image::DynamicImage::ImageRgba8(img).into_rgba32f()),
        }
    }
}
