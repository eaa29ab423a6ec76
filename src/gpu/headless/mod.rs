//! A headless OpenGL context: what `shot`, `record`, `test` and `check` draw with. Frames go
//! into framebuffer objects (`super::Framebuffer`), so the picture does not depend on which
//! backend made the context.
//!
//! Two backends, chosen automatically (docs/ci.md):
//! - **egl**: an EGL device, surfaceless (Linux, and Windows where a libEGL exists). Needs no
//!   X server: Mesa's software device renders on a machine without GPU or display.
//! - **window**: the platform's window system, without winit: GLX with no drawable on an X
//!   connection of the context's own (`glx`), WGL on a hidden Win32 window of its own
//!   (`wgl`), raw CGL with no drawable on macOS (`cgl`).
//!
//! Every backend makes its context on the calling thread, on any thread, as many times as
//! asked, and frees all it made when the context is dropped (ARCHITECTURE.md, "Contexts and
//! threads"). `RELIEF_HEADLESS=egl|window` forces one; otherwise egl is tried first (except
//! on macOS, which has no EGL) and window takes over when it fails.

/// The attribute list is built and tested on every platform; the context only on macOS.
mod cgl;
#[cfg(not(target_os = "macos"))]
mod egl;
#[cfg(all(unix, not(target_os = "macos")))]
mod glx;
#[cfg(windows)]
mod wgl;

#[cfg(target_os = "macos")]
use cgl as native;
#[cfg(all(unix, not(target_os = "macos")))]
use glx as native;
#[cfg(windows)]
use wgl as native;

/// How many windows the calling thread has (the leak test).
#[cfg(windows)]
pub use wgl::thread_windows;

use super::{Gpu, GpuError};

/// Which backend a headless context comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    #[cfg(not(target_os = "macos"))]
    Egl,
    Window,
}

impl Backend {
    /// The backends `RELIEF_HEADLESS` asks for, in the order to try them.
    fn wanted(value: Option<&str>) -> Result<Vec<Backend>, GpuError> {
        #[cfg(target_os = "macos")]
        let (auto, egl) = (
            vec![Backend::Window],
            Err(GpuError::Context(
                "RELIEF_HEADLESS=egl: macOS has no EGL; use RELIEF_HEADLESS=window or leave it unset"
                    .into(),
            )),
        );
        #[cfg(not(target_os = "macos"))]
        let (auto, egl) = (vec![Backend::Egl, Backend::Window], Ok(vec![Backend::Egl]));
        match value.map(str::trim) {
            None | Some("") | Some("auto") => Ok(auto),
            Some("window") => Ok(vec![Backend::Window]),
            Some("egl") => egl,
            Some(other) => Err(GpuError::Context(format!(
                "RELIEF_HEADLESS={other}: expected egl, window or auto"
            ))),
        }
    }
}

/// Keeps the context current for drawing; the platform objects live in the [`Gpu`]'s context,
/// so they outlast every GL object made with it.
pub struct Headless {
    pub gpu: Gpu,
    backend: Backend,
    describe: String,
}

impl Headless {
    /// Creates an OpenGL 4.1+ core context, current on this thread, drawing only into
    /// framebuffer objects. When every backend fails, the error names each one's reason.
    pub fn new() -> Result<Headless, GpuError> {
        let wanted = Backend::wanted(std::env::var("RELIEF_HEADLESS").ok().as_deref())?;
        let mut failures = Vec::new();
        for &backend in &wanted {
            match Self::with(backend) {
                Ok(h) => {
                    log::info!("headless {} through {}", h.gpu.info(), h.describe());
                    return Ok(h);
                }
                Err(e) => {
                    log::debug!("headless {backend:?} failed: {e}");
                    failures.push((backend, e));
                }
            }
        }
        match failures.len() {
            1 => Err(failures.remove(0).1),
            _ => Err(GpuError::Context(
                failures
                    .iter()
                    .map(|(b, e)| {
                        let name = match b {
                            #[cfg(not(target_os = "macos"))]
                            Backend::Egl => "EGL device",
                            Backend::Window => "window system",
                        };
                        let why = match e {
                            GpuError::Context(why) => why.clone(),
                            other => other.to_string(),
                        };
                        format!("{name}: {why}")
                    })
                    .collect::<Vec<_>>()
                    .join("; "),
            )),
        }
    }

    fn with(backend: Backend) -> Result<Headless, GpuError> {
        let (gpu, describe) = match backend {
            #[cfg(not(target_os = "macos"))]
            Backend::Egl => {
                let (gl, owner) = egl::create()?;
                (Gpu::new(gl, owner)?, "an EGL device".to_string())
            }
            Backend::Window => {
                let (gl, owner) = native::create()?;
                let describe = format!("the window system ({})", owner.api());
                (Gpu::new(gl, owner)?, describe)
            }
        };
        Ok(Headless {
            gpu,
            backend,
            describe,
        })
    }

    /// The backend this context came from.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// "an EGL device" or "the window system (GLX 1.4)": for logs and failure messages.
    pub fn describe(&self) -> &str {
        &self.describe
    }
}

#[cfg(test)]
mod tests {
    use super::Backend;

    #[test]
    fn relief_headless_picks_the_backends() {
        let auto = Backend::wanted(None).unwrap();
        assert_eq!(
            auto.last(),
            Some(&Backend::Window),
            "the window is the fallback"
        );
        #[cfg(target_os = "macos")]
        assert_eq!(auto, [Backend::Window]);
        #[cfg(not(target_os = "macos"))]
        {
            assert_eq!(auto, [Backend::Egl, Backend::Window]);
            assert_eq!(Backend::wanted(Some("egl")).unwrap(), [Backend::Egl]);
        }
        assert_eq!(Backend::wanted(Some("")).unwrap(), auto);
        assert_eq!(Backend::wanted(Some("auto")).unwrap(), auto);
        assert_eq!(Backend::wanted(Some("window")).unwrap(), [Backend::Window]);
        let e = Backend::wanted(Some("glx")).unwrap_err().to_string();
        assert!(
            e.contains("RELIEF_HEADLESS=glx") && e.contains("egl, window"),
            "{e}"
        );
    }
}
