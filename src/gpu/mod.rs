//! The GL layer: the only place with `unsafe` and raw `glow` calls (the crate denies
//! `unsafe_code` elsewhere).
//!
//! It owns context creation ([`headless`]: an EGL device where there is one, else a context
//! of the window system, GLX, a hidden Win32 window with WGL, or CGL; [`window`]: the real
//! window through glutin-winit; [`share`]: a worker's context in the window's share group),
//! programs, meshes, textures, framebuffers, readback and GPU counters. Everything above it
//! speaks in the safe types defined here.

mod ask;
/// The bench-only renderers, built only with the `bench` feature (ARCHITECTURE.md, "Layers").
#[cfg(feature = "bench")]
pub mod bench;
pub mod framebuffer;
pub mod headless;
mod loader;
pub mod mesh;
pub mod program;
pub mod query;
pub mod readback;
pub mod share;
pub mod texture;
pub mod window;

use glow::HasContext;
use std::any::Any;
use std::rc::Rc;
use std::sync::Arc;

pub use framebuffer::{Framebuffer, PixelFormat};
pub use mesh::{Mesh, Primitive};
pub use program::{Program, ProgramError, Stage};
pub use texture::UploadError;

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("OpenGL 4.1 core with tessellation is required, but this context is {found}")]
    Version { found: String },
    #[error("no OpenGL context: {0}")]
    Context(String),
    #[error("framebuffer {width}x{height}: {reason}")]
    Framebuffer {
        width: u32,
        height: u32,
        reason: FramebufferProblem,
    },
}

/// What is wrong with an off-screen target of a given size.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FramebufferProblem {
    #[error("each side must be within 1..={}", framebuffer::MAX_SIZE)]
    Size,
    #[error("the driver allows at most {0} pixels a side")]
    DriverMax(u32),
    /// The driver refused to make an object (glow's own wording).
    #[error("{0}")]
    Driver(String),
    #[error("incomplete (status 0x{0:x}); out of memory?")]
    Incomplete(u32),
    /// An image to blit of another size than the target's.
    #[error("a {0}x{1} image cannot fill a {2}x{3} target")]
    ImageSize(u32, u32, u32, u32),
    #[error("the driver could not map the frame read back (out of memory?)")]
    Unmapped,
}

/// What the driver says about itself (for logs and failure messages).
#[derive(Clone, Debug)]
pub struct GlInfo {
    pub version: String,
    pub renderer: String,
    pub major: u32,
    pub minor: u32,
    /// GL_CONTEXT_FLAG_FORWARD_COMPATIBLE_BIT is set: the deprecated features that 4.1 core
    /// still has are gone too (wide lines: glLineWidth above 1 is GL_INVALID_VALUE). macOS
    /// only offers such contexts; Mesa gives one with MESA_GL_VERSION_OVERRIDE=4.1FC.
    pub forward_compatible: bool,
}

impl std::fmt::Display for GlInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "OpenGL {} on {}", self.version, self.renderer)
    }
}

/// Parses "4.5 (Core Profile) Mesa 22.3.6" or "4.1 ATI-4.14" into (4, 5).
fn parse_version(text: &str) -> Option<(u32, u32)> {
    let head = text.split_whitespace().next()?;
    let mut parts = head.split('.');
    Some((parts.next()?.parse().ok()?, parts.next()?.parse().ok()?))
}

/// A GL context: the loaded functions and the platform objects that keep it alive (EGL
/// display and context, a window and its surface, ...). Every GL object relief makes holds an
/// `Rc` of it, so the platform context is destroyed only after the last of them is freed,
/// whatever order their owners drop in (ARCHITECTURE.md, "Lifetimes").
pub struct Context {
    gl: Arc<glow::Context>,
    _owner: Box<dyn Any>,
}

impl std::ops::Deref for Context {
    type Target = glow::Context;

    fn deref(&self) -> &glow::Context {
        &self.gl
    }
}

/// A current GL context and the state-setting calls the renderer needs. Cloning it is
/// cheap and keeps the context alive.
#[derive(Clone)]
pub struct Gpu {
    gl: Rc<Context>,
    info: Rc<GlInfo>,
}

/// The framebuffer a frame is drawn into.
#[derive(Clone, Copy)]
pub enum Target<'a> {
    /// The window's default framebuffer.
    Window {
        width: u32,
        height: u32,
    },
    Offscreen(&'a Framebuffer),
}

impl Target<'_> {
    pub fn size(&self) -> (u32, u32) {
        match self {
            Target::Window { width, height } => (*width, *height),
            Target::Offscreen(fb) => fb.size(),
        }
    }
}

impl Gpu {
    /// Wraps a freshly loaded context and the platform objects that own it (dropped after
    /// every GL object made from it); fails unless it is OpenGL 4.1 or newer.
    pub fn new(gl: glow::Context, owner: impl Any) -> Result<Gpu, GpuError> {
        // SAFETY: the context is current on this thread (the callers just made it so).
        let (version, renderer, flags) = unsafe {
            (
                gl.get_parameter_string(glow::VERSION),
                gl.get_parameter_string(glow::RENDERER),
                gl.get_parameter_i32(glow::CONTEXT_FLAGS) as u32,
            )
        };
        let (major, minor) = parse_version(&version).unwrap_or((0, 0));
        let info = GlInfo {
            version,
            renderer,
            major,
            minor,
            forward_compatible: flags & glow::CONTEXT_FLAG_FORWARD_COMPATIBLE_BIT != 0,
        };
        if (major, minor) < (4, 1) {
            return Err(GpuError::Version {
                found: info.to_string(),
            });
        }
        Ok(Gpu {
            gl: Rc::new(Context {
                gl: Arc::new(gl),
                _owner: Box::new(owner),
            }),
            info: Rc::new(info),
        })
    }

    pub fn info(&self) -> &GlInfo {
        &self.info
    }

    /// The shared context, for libraries that draw with glow themselves (the egui overlay).
    /// They must also hold a clone of this [`Gpu`] while they use it, to keep it alive.
    pub fn shared_context(&self) -> Arc<glow::Context> {
        self.gl.gl.clone()
    }

    /// Whether the context has a default framebuffer to draw into (a window or a pbuffer;
    /// a surfaceless context has none).
    pub fn has_default_framebuffer(&self) -> bool {
        // SAFETY: binding framebuffer 0 and a status query, on the current context.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            self.gl.check_framebuffer_status(glow::FRAMEBUFFER) == glow::FRAMEBUFFER_COMPLETE
        }
    }

    /// Binds the target's framebuffer and sets the viewport to all of it.
    pub fn bind_target(&self, target: &Target) {
        let (w, h) = target.size();
        // SAFETY: plain state calls on the current context with a framebuffer we own.
        unsafe {
            match target {
                Target::Window { .. } => self.gl.bind_framebuffer(glow::FRAMEBUFFER, None),
                Target::Offscreen(fb) => {
                    self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(fb.raw()))
                }
            }
        }
        self.viewport(0, 0, w, h);
    }

    pub fn viewport(&self, x: u32, y: u32, w: u32, h: u32) {
        // SAFETY: state call.
        unsafe { self.gl.viewport(x as i32, y as i32, w as i32, h as i32) }
    }

    pub fn clear(&self, color: [f32; 4]) {
        // SAFETY: state calls; the mask is reset so the clear reaches every channel.
        unsafe {
            self.gl.color_mask(true, true, true, true);
            self.gl.depth_mask(true);
            self.gl.clear_color(color[0], color[1], color[2], color[3]);
            self.gl
                .clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
    }

    pub fn clear_depth(&self) {
        // SAFETY: state call.
        unsafe { self.gl.clear(glow::DEPTH_BUFFER_BIT) }
    }

    /// Hands the draws so far to the rasteriser now. llvmpipe rasterises only what has been
    /// flushed, and otherwise the swap or the readback is a frame's only flush: after a
    /// stereo eye's surface pass, its raster threads draw that surface while this thread
    /// goes on with the decorations and the next eye (docs/performance.md). Changes when
    /// work starts, not the picture.
    pub fn flush(&self) {
        // SAFETY: a flush.
        unsafe { self.gl.flush() }
    }

    pub fn color_mask(&self, r: bool, g: bool, b: bool) {
        // SAFETY: state call.
        unsafe { self.gl.color_mask(r, g, b, true) }
    }

    /// The fixed state every frame starts from: depth test, no blending or culling.
    pub fn frame_state(&self) {
        // SAFETY: state calls.
        unsafe {
            self.gl.enable(glow::DEPTH_TEST);
            self.gl.depth_func(glow::LESS);
            self.gl.disable(glow::BLEND);
            self.gl.disable(glow::CULL_FACE);
            // The overlay (egui) leaves a scissor box behind.
            self.gl.disable(glow::SCISSOR_TEST);
        }
    }

    /// The two clip planes (E2): on for the surface, off for shaders that write no distances.
    pub fn clip_planes(&self, on: bool) {
        // SAFETY: state calls.
        unsafe {
            for plane in [glow::CLIP_DISTANCE0, glow::CLIP_DISTANCE1] {
                if on {
                    self.gl.enable(plane);
                } else {
                    self.gl.disable(plane);
                }
            }
        }
    }

    pub fn wireframe(&self, on: bool) {
        let mode = if on { glow::LINE } else { glow::FILL };
        // SAFETY: state call.
        unsafe { self.gl.polygon_mode(glow::FRONT_AND_BACK, mode) }
    }

    /// Waits until the GPU has finished every command (for benchmarks and readback).
    pub fn finish(&self) {
        // SAFETY: synchronisation call.
        unsafe { self.gl.finish() }
    }

    /// GL errors since the last call, as names like GL_INVALID_VALUE (empty when all is
    /// well).
    pub fn errors(&self) -> Vec<String> {
        let mut out = Vec::new();
        for _ in 0..16 {
            // SAFETY: error query.
            let e = unsafe { self.gl.get_error() };
            if e == glow::NO_ERROR {
                break;
            }
            out.push(error_name(e));
        }
        out
    }
}

/// The name of a glGetError code (the codes OpenGL 4.1 core can return).
fn error_name(code: u32) -> String {
    match code {
        glow::INVALID_ENUM => "GL_INVALID_ENUM".into(),
        glow::INVALID_VALUE => "GL_INVALID_VALUE".into(),
        glow::INVALID_OPERATION => "GL_INVALID_OPERATION".into(),
        glow::INVALID_FRAMEBUFFER_OPERATION => "GL_INVALID_FRAMEBUFFER_OPERATION".into(),
        glow::OUT_OF_MEMORY => "GL_OUT_OF_MEMORY".into(),
        other => format!("GL error 0x{other:04x}"),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn versions_parse() {
        assert_eq!(
            super::parse_version("4.5 (Core Profile) Mesa 22.3.6"),
            Some((4, 5))
        );
        assert_eq!(super::parse_version("4.1 ATI-4.14.1"), Some((4, 1)));
        assert_eq!(super::parse_version("3.3.0 NVIDIA 535"), Some((3, 3)));
        assert_eq!(super::parse_version("garbage"), None);
    }

    #[test]
    fn errors_have_names() {
        assert_eq!(super::error_name(glow::INVALID_VALUE), "GL_INVALID_VALUE");
        assert_eq!(super::error_name(0x1234), "GL error 0x1234");
    }
}
