//! A window with an OpenGL 4.1+ core context, through glutin-winit (GLX or EGL on X11, WGL,
//! CGL). Only creation, resize and present live here; drawing goes through [`Gpu`].

use super::{Gpu, GpuError};
use glutin::config::{ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, PossiblyCurrentContext, Version,
};
use glutin::display::GetGlDisplay;
use glutin::prelude::*;
use glutin::surface::{Surface, SwapInterval, WindowSurface};
use glutin_winit::{DisplayBuilder, GlWindow};
use raw_window_handle::HasWindowHandle;
use std::num::NonZeroU32;
use winit::event_loop::ActiveEventLoop;
use winit::window::{Window, WindowAttributes};

pub struct WindowGl {
    // Field order is drop order: GL objects, then the surface and context, then the window.
    pub gpu: Gpu,
    surface: Surface<WindowSurface>,
    context: PossiblyCurrentContext,
    pub window: Window,
}

fn err(what: &str, e: impl std::fmt::Display) -> GpuError {
    GpuError::Context(format!("{what}: {e}"))
}

impl WindowGl {
    pub fn new(
        event_loop: &ActiveEventLoop,
        attributes: WindowAttributes,
    ) -> Result<WindowGl, GpuError> {
        let template = ConfigTemplateBuilder::new().with_depth_size(24);
        let (window, config) = DisplayBuilder::new()
            .with_window_attributes(Some(attributes))
            .build(event_loop, template, |configs| {
                // Prefer a config without multisampling: the lab's images are aliased, and
                // the window should match headless shots.
                configs
                    .reduce(|a, b| {
                        if b.num_samples() < a.num_samples() {
                            b
                        } else {
                            a
                        }
                    })
                    .expect("the display offers no OpenGL config")
            })
            .map_err(|e| {
                err(
                    "cannot open a window (is DISPLAY set? use `relief shot` headless)",
                    e,
                )
            })?;
        let window =
            window.ok_or_else(|| GpuError::Context("the window was not created".into()))?;
        let handle = window
            .window_handle()
            .map_err(|e| err("no window handle", e))?
            .as_raw();
        let display = config.display();
        let attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(4, 1))))
            .build(Some(handle));
        // SAFETY: the config, display and window handle belong together.
        let not_current = match unsafe { display.create_context(&config, &attributes) } {
            Ok(c) => c,
            Err(e) => {
                return Err(GpuError::Version {
                    found: format!("not offered by this display ({e})"),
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
        if let Err(e) = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN)) {
            log::warn!("vsync unavailable: {e}");
        }
        // SAFETY: the context is current on this thread.
        let gl =
            unsafe { glow::Context::from_loader_function_cstr(|s| display.get_proc_address(s)) };
        let gpu = Gpu::new(gl)?;
        log::info!("window {}", gpu.info());
        Ok(WindowGl {
            gpu,
            surface,
            context,
            window,
        })
    }

    pub fn size(&self) -> (u32, u32) {
        let s = self.window.inner_size();
        (s.width.max(1), s.height.max(1))
    }

    pub fn resize(&self, width: u32, height: u32) {
        if let (Some(w), Some(h)) = (NonZeroU32::new(width), NonZeroU32::new(height)) {
            self.surface.resize(&self.context, w, h);
        }
    }

    pub fn present(&self) -> Result<(), GpuError> {
        self.surface
            .swap_buffers(&self.context)
            .map_err(|e| err("swap failed", e))
    }
}
