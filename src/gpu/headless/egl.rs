//! A context on an EGL device: no X server, no window. Linux and Windows only (glutin has
//! no EGL on Apple platforms).
//!
//! On a machine without a GPU this is Mesa's software device (`EGL_MESA_device_software`,
//! llvmpipe). That device is preferred so that images match the goldens; set
//! `RELIEF_EGL_DEVICE=hardware` to prefer a GPU instead.

use crate::gpu::ask::FewestSamples;
use crate::gpu::GpuError;
use glutin::api::egl::context::PossiblyCurrentContext;
use glutin::api::egl::device::Device;
use glutin::api::egl::display::Display;
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::ContextAttributesBuilder;
use glutin::display::GlDisplay;

const SOFTWARE: &str = "EGL_MESA_device_software";

/// Keeps the EGL display and context alive.
pub struct EglContext {
    _context: PossiblyCurrentContext,
    _display: Display,
}

fn context_error(what: &str, e: impl std::fmt::Display) -> GpuError {
    GpuError::Context(format!("{what}: {e}"))
}

/// Creates an OpenGL 4.1+ core context, current on this thread, with no surface.
pub fn create() -> Result<(glow::Context, EglContext), GpuError> {
    let devices: Vec<Device> = Device::query_devices()
        .map_err(|e| context_error("cannot list EGL devices (is Mesa's libEGL installed?)", e))?
        .collect();
    let want_hardware = std::env::var("RELIEF_EGL_DEVICE").is_ok_and(|v| v == "hardware");
    let is_software = |d: &&Device| d.extensions().contains(SOFTWARE);
    let device = devices
        .iter()
        .find(|d| is_software(d) != want_hardware)
        .or_else(|| devices.first())
        .ok_or_else(|| {
            GpuError::Context(
                "no EGL device found; install Mesa's EGL and GL drivers (libegl1 libgl1-mesa-dri)"
                    .into(),
            )
        })?;
    // SAFETY: the device comes from query_devices and outlives this call.
    let display = unsafe { Display::with_device(device, None) }
        .map_err(|e| context_error("cannot open the EGL device", e))?;
    let template = ConfigTemplateBuilder::new()
        .with_surface_type(ConfigSurfaceTypes::empty())
        .build();
    // SAFETY: plain EGL queries on a valid display.
    let config = unsafe { display.find_configs(template) }
        .map_err(|e| context_error("no EGL config", e))?
        .fewest_samples()
        .ok_or_else(|| {
            GpuError::Context("the EGL device offers no config without a surface".into())
        })?;

    let attributes = crate::gpu::ask::core_41(None);
    // SAFETY: config and display belong together.
    let context = match unsafe { display.create_context(&config, &attributes) } {
        Ok(c) => c,
        Err(e) => {
            // Say which version the driver does offer, if any.
            let found =
                probe_version(&display, &config).unwrap_or_else(|| format!("unavailable ({e})"));
            return Err(GpuError::Version { found });
        }
    };
    let context = context
        .make_current_surfaceless()
        .map_err(|e| context_error("cannot make the EGL context current", e))?;
    // SAFETY: the context is current on this thread.
    let gl =
        unsafe { glow::Context::from_loader_function_cstr(|name| display.get_proc_address(name)) };
    Ok((
        gl,
        EglContext {
            _context: context,
            _display: display,
        },
    ))
}

/// Creates a default context just to read its version string.
fn probe_version(display: &Display, config: &glutin::api::egl::config::Config) -> Option<String> {
    let attributes = ContextAttributesBuilder::new().build(None);
    // SAFETY: as above; the context is dropped at the end of this function.
    let ctx = unsafe { display.create_context(config, &attributes) }.ok()?;
    let ctx = ctx.make_current_surfaceless().ok()?;
    let gl = unsafe { glow::Context::from_loader_function_cstr(|n| display.get_proc_address(n)) };
    let version = unsafe { glow::HasContext::get_parameter_string(&gl, glow::VERSION) };
    drop(ctx);
    Some(version)
}
