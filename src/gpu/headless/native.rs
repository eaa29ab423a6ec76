//! The window-system headless backend: the platform's own GL context, for machines with no
//! EGL device (macOS, most Windows machines, an X11 desktop without libEGL).

use crate::gpu::GpuError;

#[cfg(target_os = "macos")]
pub use cgl::create;
#[cfg(not(target_os = "macos"))]
pub use hidden::create;

/// X11 and Windows: a context on a window that is never shown. winit allows one event loop
/// per process, so the first one made is kept (leaked) for this thread's later contexts.
#[cfg(not(target_os = "macos"))]
mod hidden {
    use super::GpuError;
    use crate::gpu::window::{Loop, WindowContext};
    use std::cell::Cell;
    use winit::dpi::PhysicalSize;
    use winit::event_loop::EventLoop;
    use winit::window::Window;

    pub struct NativeContext(WindowContext);

    impl NativeContext {
        pub fn api(&self) -> &str {
            &self.0.api
        }
    }

    thread_local! {
        static EVENT_LOOP: Cell<Option<&'static EventLoop<()>>> = const { Cell::new(None) };
    }

    fn event_loop() -> Result<&'static EventLoop<()>, GpuError> {
        if let Some(event_loop) = EVENT_LOOP.get() {
            return Ok(event_loop);
        }
        #[cfg(all(unix, not(target_os = "macos")))]
        if std::env::var_os("DISPLAY").is_none() {
            return Err(GpuError::Context(
                "DISPLAY is not set (run under an X server such as Xvfb, or install Mesa's EGL \
                 to render without one)"
                    .into(),
            ));
        }
        let mut builder = EventLoop::builder();
        // Tests and the probe host create contexts off the main thread.
        #[cfg(windows)]
        winit::platform::windows::EventLoopBuilderExtWindows::with_any_thread(&mut builder, true);
        #[cfg(all(unix, not(target_os = "macos")))]
        winit::platform::x11::EventLoopBuilderExtX11::with_any_thread(&mut builder, true);
        let event_loop = builder.build().map_err(|e| {
            GpuError::Context(format!("cannot reach the window system: {}", tidy(&e)))
        })?;
        let event_loop: &'static EventLoop<()> = Box::leak(Box::new(event_loop));
        EVENT_LOOP.set(Some(event_loop));
        Ok(event_loop)
    }

    /// winit's OS errors read "os error at SOURCE_FILE:LINE: message"; users need the message.
    fn tidy(e: &impl std::fmt::Display) -> String {
        let text = e.to_string();
        match text.strip_prefix("os error at ") {
            Some(rest) => rest
                .split_once(": ")
                .map_or(text.clone(), |(_, message)| message.to_string()),
            None => text,
        }
    }

    pub fn create() -> Result<(glow::Context, NativeContext), GpuError> {
        let attributes = Window::default_attributes()
            .with_title("relief (headless)")
            .with_visible(false)
            .with_inner_size(PhysicalSize::new(64, 64));
        let (gl, window) = WindowContext::create(Loop::Idle(event_loop()?), attributes)?;
        Ok((gl, NativeContext(window)))
    }
}

/// macOS: a CGL context with no drawable, current on any thread; frames go to FBOs.
#[cfg(target_os = "macos")]
mod cgl {
    use super::GpuError;
    use glutin::api::cgl::context::PossiblyCurrentContext;
    use glutin::api::cgl::display::Display;
    use glutin::config::ConfigTemplateBuilder;
    use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
    use glutin::display::GlDisplay;
    use raw_window_handle::{AppKitDisplayHandle, RawDisplayHandle};

    pub struct NativeContext {
        _context: PossiblyCurrentContext,
        _display: Display,
    }

    impl NativeContext {
        pub fn api(&self) -> &str {
            "CGL"
        }
    }

    fn err(what: &str, e: impl std::fmt::Display) -> GpuError {
        GpuError::Context(format!("{what}: {e}"))
    }

    pub fn create() -> Result<(glow::Context, NativeContext), GpuError> {
        let handle = RawDisplayHandle::AppKit(AppKitDisplayHandle::new());
        // SAFETY: AppKit's display handle is a marker; CGL needs nothing else.
        let display = unsafe { Display::new(handle) }.map_err(|e| err("no CGL display", e))?;
        let template = ConfigTemplateBuilder::new().with_depth_size(24).build();
        // SAFETY: plain pixel-format queries.
        let config = unsafe { display.find_configs(template) }
            .map_err(|e| err("no CGL pixel format", e))?
            .next()
            .ok_or_else(|| GpuError::Context("CGL offers no pixel format".into()))?;
        let attributes = ContextAttributesBuilder::new()
            .with_profile(GlProfile::Core)
            .with_context_api(ContextApi::OpenGl(Some(Version::new(4, 1))))
            .build(None);
        // SAFETY: config and display belong together.
        let context = unsafe { display.create_context(&config, &attributes) }.map_err(|e| {
            GpuError::Version {
                found: format!("not offered by CGL ({e})"),
            }
        })?;
        let context = context
            .make_current_surfaceless()
            .map_err(|e| err("cannot make the CGL context current", e))?;
        // SAFETY: the context is current on this thread.
        let gl = unsafe {
            glow::Context::from_loader_function_cstr(|name| display.get_proc_address(name))
        };
        Ok((
            gl,
            NativeContext {
                _context: context,
                _display: display,
            },
        ))
    }
}
