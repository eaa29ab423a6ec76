//! A window with an OpenGL 4.1+ core context, through glutin and winit (GLX, else EGL, on
//! X11; WGL, else EGL, on Windows; CGL on macOS). Only creation, resize and present live
//! here; drawing goes through [`Gpu`]. The window runs on the thread of winit's event loop,
//! the main thread (macOS requires it); headless contexts (`super::headless`) do without
//! winit and work on any thread.

use super::share::SharedContext;
use super::{Gpu, GpuError};
use crate::gpu::ask::FewestSamples;
use glutin::config::{Config, ConfigTemplateBuilder};
use glutin::context::{NotCurrentContext, PossiblyCurrentContext};
use glutin::display::{Display, DisplayApiPreference, GetGlDisplay};
use glutin::prelude::*;
use glutin::surface::{PbufferSurface, Surface, SwapInterval, WindowSurface};
use glutin_winit::GlWindow;
use raw_window_handle::HasWindowHandle;
use std::num::NonZeroU32;
use std::rc::Rc;
use winit::event_loop::ActiveEventLoop;
use winit::window::{Window, WindowAttributes};

/// winit's window for `attributes`, made before the display: WGL loads its extensions
/// through a window.
#[cfg(windows)]
fn create_window(
    event_loop: &ActiveEventLoop,
    attributes: WindowAttributes,
) -> Result<Window, GpuError> {
    event_loop
        .create_window(attributes)
        .map_err(|e| err("cannot open a window", e))
}

fn display_handle(
    event_loop: &ActiveEventLoop,
) -> Result<raw_window_handle::RawDisplayHandle, GpuError> {
    use raw_window_handle::HasDisplayHandle;
    event_loop
        .display_handle()
        .map(|h| h.as_raw())
        .map_err(|e| err("no display handle", e))
}

/// macOS runs the window (AppKit, and glutin's NSOpenGLContext) on the main thread only:
/// winit panics and glutin waits forever elsewhere, so anywhere else this is an error.
/// Other platforms can open the window on any thread.
pub fn require_main_thread() -> Result<(), GpuError> {
    #[cfg(target_os = "macos")]
    {
        // SAFETY: pthread_main_np only reads the calling thread's identity.
        if unsafe { libc::pthread_main_np() } == 0 {
            return Err(GpuError::Context(
                "on macOS the window can only be opened on the main thread".into(),
            ));
        }
    }
    Ok(())
}

/// The display and the window for it. glutin-winit's DisplayBuilder does the same, but its
/// config picker must return a config, so an empty list could only panic; here it is an
/// error. WGL needs the window first, to load its extensions; X11 needs the config first.
fn display_and_window(
    event_loop: &ActiveEventLoop,
    attributes: WindowAttributes,
) -> Result<(Config, Window), GpuError> {
    let template = ConfigTemplateBuilder::new().with_depth_size(24);
    #[cfg(windows)]
    let (window, preference, template) = {
        let window = create_window(event_loop, attributes)?;
        let handle = window
            .window_handle()
            .map_err(|e| err("no window handle", e))?
            .as_raw();
        (
            window,
            DisplayApiPreference::WglThenEgl(Some(handle)),
            template.compatible_with_native_window(handle),
        )
    };
    #[cfg(target_os = "macos")]
    let preference = DisplayApiPreference::Cgl;
    #[cfg(all(unix, not(target_os = "macos")))]
    let preference =
        DisplayApiPreference::GlxThenEgl(Box::new(winit::platform::x11::register_xlib_error_hook));
    // SAFETY: the display handle comes from the live event loop.
    let display = unsafe { Display::new(display_handle(event_loop)?, preference) }
        .map_err(|e| err("cannot open a window", e))?;
    // SAFETY: plain config queries on a valid display.
    let config = unsafe { display.find_configs(template.build()) }
        .map_err(|e| err("no OpenGL config", e))?
        // Prefer a config without multisampling: the lab's images are aliased, and the
        // window should match headless shots.
        .fewest_samples()
        .ok_or_else(|| {
            GpuError::Context(format!(
                "{} offers no OpenGL config with a depth buffer (is an OpenGL driver installed?)",
                display.version_string()
            ))
        })?;
    #[cfg(not(windows))]
    let window = glutin_winit::finalize_window(event_loop, attributes, &config)
        .map_err(|e| err("cannot open a window", e))?;
    Ok((config, window))
}

/// A window, its surface and the context current on it.
pub struct WindowContext {
    /// The surface and the context, freed in `Drop` before the window they were made on.
    gl: Option<(Surface<WindowSurface>, PossiblyCurrentContext)>,
    pub window: Window,
    /// The window-system API that made the context, e.g. "GLX 1.4" or "WGL".
    pub api: String,
    /// The config the context was made with (shared contexts are made with it too).
    config: Config,
}

/// The window's context: the [`Gpu`] holds the window and its surface too (an `Rc`), so they
/// outlast every GL object drawn into them.
pub struct WindowGl {
    pub gpu: Gpu,
    parts: Rc<WindowContext>,
}

fn err(what: &str, e: impl std::fmt::Display) -> GpuError {
    GpuError::Context(format!("{what}: {e}"))
}

impl Drop for WindowContext {
    fn drop(&mut self) {
        // The surface and the context go first: they were made on the window.
        self.gl = None;
    }
}

impl WindowContext {
    /// Opens a window with `attributes` and makes a 4.1 core context current on it. Returns
    /// the loaded GL functions beside the window (the caller wraps them in a [`Gpu`]).
    pub fn create(
        event_loop: &ActiveEventLoop,
        attributes: WindowAttributes,
    ) -> Result<(glow::Context, WindowContext), GpuError> {
        let (config, window) = display_and_window(event_loop, attributes)?;
        let handle = window
            .window_handle()
            .map_err(|e| err("no window handle", e))?
            .as_raw();
        let display = config.display();
        let api = display.version_string();
        let attributes = crate::gpu::ask::core_41(Some(handle));
        // SAFETY: the config, display and window handle belong together.
        let not_current = match unsafe { display.create_context(&config, &attributes) } {
            Ok(c) => c,
            Err(e) => {
                return Err(GpuError::Version {
                    found: format!("not offered by {api} ({e})"),
                })
            }
        };
        let surface_attributes = window
            .build_surface_attributes(Default::default())
            .map_err(|e| err("cannot describe the window surface", e))?;
        // SAFETY: as above.
        let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
            .map_err(|e| err("cannot create the window surface", e))?;
        let context = not_current
            .make_current(&surface)
            .map_err(|e| err("cannot make the context current", e))?;
        // SAFETY: the context is current on this thread.
        let gl = unsafe {
            glow::Context::from_loader_function_cstr(super::loader::with_fallback(|s| {
                display.get_proc_address(s)
            }))
        };
        Ok((
            gl,
            WindowContext {
                gl: Some((surface, context)),
                window,
                api,
                config,
            },
        ))
    }
}

impl WindowGl {
    pub fn new(
        event_loop: &ActiveEventLoop,
        attributes: WindowAttributes,
    ) -> Result<WindowGl, GpuError> {
        let (gl, parts) = WindowContext::create(event_loop, attributes).map_err(|e| match e {
            GpuError::Context(why) => GpuError::Context(format!(
                "{why} (is DISPLAY set? `relief shot` renders without a window)"
            )),
            other => other,
        })?;
        if let Some((surface, context)) = &parts.gl {
            if let Err(e) = surface.set_swap_interval(context, SwapInterval::Wait(NonZeroU32::MIN))
            {
                log::warn!("vsync unavailable: {e}");
            }
        }
        let parts = Rc::new(parts);
        let gpu = Gpu::new(gl, parts.clone())?;
        log::info!("window {} through {}", gpu.info(), parts.api);
        Ok(WindowGl { gpu, parts })
    }

    pub fn window(&self) -> &Window {
        &self.parts.window
    }

    pub fn size(&self) -> (u32, u32) {
        let s = self.parts.window.inner_size();
        (s.width.max(1), s.height.max(1))
    }

    pub fn resize(&self, width: u32, height: u32) {
        if let (Some(w), Some(h)) = (NonZeroU32::new(width), NonZeroU32::new(height)) {
            if let Some((surface, context)) = &self.parts.gl {
                surface.resize(context, w, h);
            }
        }
    }

    /// What makes new contexts in this one's share group, each to be made current on another
    /// thread (`gpu::share`); it runs on the window's thread, with the window's config.
    pub fn sharer(&self) -> impl Fn() -> Result<SharedContext, GpuError> + 'static {
        let parts = self.parts.clone();
        move || parts.share()
    }
}

impl WindowContext {
    fn share(&self) -> Result<SharedContext, GpuError> {
        let Some((_, context)) = &self.gl else {
            return Err(GpuError::Context("the window has no context".into()));
        };
        let handle = self
            .window
            .window_handle()
            .map_err(|e| err("no window handle", e))?
            .as_raw();
        let attributes = crate::gpu::ask::core_41_sharing(Some(handle), context);
        let config = &self.config;
        // SAFETY: the config and display are the window context's own.
        let not_current = unsafe { config.display().create_context(config, &attributes) }
            .map_err(|e| err("cannot make a shared context", e))?;
        // A small pbuffer of the window's own config where the platform has them (not CGL):
        // a draw there has the window's pixel formats, so the driver code compiled for it is
        // the code the window's draws need (llvmpipe finds it in its disk cache).
        let pbuffer = pbuffer(config);
        Ok(SharedContext::new(move || {
            let current = match &pbuffer {
                Some(surface) => not_current.make_current(surface),
                None => surfaceless(not_current),
            };
            let context = current.map_err(|e| err("cannot make a shared context current", e))?;
            let display = context.display();
            // SAFETY: the context is current on this thread.
            let gl = unsafe {
                glow::Context::from_loader_function_cstr(super::loader::with_fallback(|s| {
                    display.get_proc_address(s)
                }))
            };
            // The pbuffer goes before the context.
            Gpu::new(gl, (pbuffer, context))
        }))
    }
}

impl WindowGl {
    pub fn present(&self) -> Result<(), GpuError> {
        match &self.parts.gl {
            Some((surface, context)) => surface
                .swap_buffers(context)
                .map_err(|e| err("swap failed", e)),
            None => Ok(()),
        }
    }
}

/// A small pbuffer of `config` (None where the platform has none, or it fails).
fn pbuffer(config: &Config) -> Option<Surface<PbufferSurface>> {
    #[cfg(target_os = "macos")]
    {
        let _ = config;
        None
    }
    #[cfg(not(target_os = "macos"))]
    {
        let side = NonZeroU32::new(64).expect("64 is not zero");
        let attributes =
            glutin::surface::SurfaceAttributesBuilder::<PbufferSurface>::new().build(side, side);
        // SAFETY: the config is the window's, on its display.
        match unsafe { config.display().create_pbuffer_surface(config, &attributes) } {
            Ok(surface) => Some(surface),
            Err(e) => {
                log::info!("no pbuffer for the build context ({e}): it draws into framebuffers");
                None
            }
        }
    }
}

/// Makes `context` current on this thread with no surface: EGL needs
/// `EGL_KHR_surfaceless_context`, GLX a 3.0+ context, WGL `WGL_ARB_create_context`; CGL has
/// no such limit.
fn surfaceless(context: NotCurrentContext) -> glutin::error::Result<PossiblyCurrentContext> {
    Ok(match context {
        #[cfg(not(target_os = "macos"))]
        NotCurrentContext::Egl(c) => PossiblyCurrentContext::Egl(c.make_current_surfaceless()?),
        #[cfg(all(unix, not(target_os = "macos")))]
        NotCurrentContext::Glx(c) => PossiblyCurrentContext::Glx(c.make_current_surfaceless()?),
        #[cfg(windows)]
        NotCurrentContext::Wgl(c) => PossiblyCurrentContext::Wgl(c.make_current_surfaceless()?),
        #[cfg(target_os = "macos")]
        NotCurrentContext::Cgl(c) => PossiblyCurrentContext::Cgl(c.make_current_surfaceless()?),
    })
}

#[cfg(all(test, target_os = "macos"))]
mod tests {
    #[test]
    fn off_the_main_thread_the_window_is_refused_not_hung() {
        // libtest runs each test on a thread of its own, never the main one.
        let e = super::require_main_thread().unwrap_err().to_string();
        assert!(e.contains("main thread"), "{e}");
    }
}
