//! macOS: a raw CGL context with no drawable, current on the calling thread; frames go to
//! FBOs. Plain CGL (`CGLChoosePixelFormat`, `CGLCreateContext`, `CGLSetCurrentContext`) is
//! thread-agnostic, unlike glutin's CGL backend, which wraps an `NSOpenGLContext` and sends
//! some of its calls to the main thread's dispatch queue: from a test's or a worker's thread
//! that waits forever while the main thread is busy. The window keeps glutin's path, on the
//! main thread where winit runs it.
//!
//! Written against Apple's CGL reference and the `cgl` crate; no Mac has run it (see
//! ARCHITECTURE.md, "Contexts and threads"). The attribute list is unit-tested everywhere.

/// The pixel-format attributes, as `CGLPixelFormatAttribute` values. They are defined here
/// (and checked against the `cgl` crate on macOS) so the list can be tested on any machine.
#[cfg_attr(not(target_os = "macos"), allow(dead_code))]
pub mod attributes {
    use std::ffi::c_int;

    pub const PFA_ACCELERATED: c_int = 73;
    pub const PFA_ALLOW_OFFLINE_RENDERERS: c_int = 96;
    pub const PFA_OPENGL_PROFILE: c_int = 99;
    /// `kCGLOGLPVersion_GL4_Core`: the newest profile macOS has (4.1 core, forward
    /// compatible). The `cgl` crate stops at 3.2 core.
    pub const OGLP_VERSION_GL4_CORE: c_int = 0x4100;

    /// The zero-terminated list for `CGLChoosePixelFormat`: a 4.1 core profile, offline
    /// renderers allowed (a Mac's second GPU when it is idle), and, on the first try, a
    /// hardware renderer. The second try (`accelerated` false) also accepts Apple's software
    /// renderer.
    pub fn list(accelerated: bool) -> Vec<c_int> {
        let mut list = vec![PFA_OPENGL_PROFILE, OGLP_VERSION_GL4_CORE];
        if accelerated {
            list.push(PFA_ACCELERATED);
        }
        list.push(PFA_ALLOW_OFFLINE_RENDERERS);
        list.push(0);
        list
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn asks_for_gl4_core_accelerated_first_then_any_renderer() {
            assert_eq!(list(true), [99, 0x4100, 73, 96, 0]);
            assert_eq!(list(false), [99, 0x4100, 96, 0]);
            // The profile's value follows its key, and the list ends with its only zero.
            for l in [list(true), list(false)] {
                assert_eq!(l.iter().filter(|&&a| a == 0).count(), 1);
                assert_eq!(l.last(), Some(&0));
            }
        }
    }
}

#[cfg(target_os = "macos")]
pub use mac::create;

#[cfg(target_os = "macos")]
mod mac {
    use super::attributes;
    use crate::gpu::GpuError;
    use cgl::{
        kCGLNoError, CGLChoosePixelFormat, CGLContextObj, CGLCreateContext, CGLDestroyContext,
        CGLError, CGLErrorString, CGLGetCurrentContext, CGLPixelFormatObj, CGLReleasePixelFormat,
        CGLSetCurrentContext,
    };
    use std::ffi::{c_void, CStr};
    use std::sync::OnceLock;

    // The constants relief defines match Apple's where the crate has them.
    const _: () = assert!(attributes::PFA_ACCELERATED == cgl::kCGLPFAAccelerated);
    const _: () =
        assert!(attributes::PFA_ALLOW_OFFLINE_RENDERERS == cgl::kCGLPFAAllowOfflineRenderers);
    const _: () = assert!(attributes::PFA_OPENGL_PROFILE == cgl::kCGLPFAOpenGLProfile);

    fn describe(e: CGLError) -> String {
        // SAFETY: CGLErrorString returns a static string for any code.
        let text = unsafe { CGLErrorString(e) };
        if text.is_null() {
            format!("CGL error {e}")
        } else {
            // SAFETY: a NUL-terminated static string.
            unsafe { CStr::from_ptr(text) }
                .to_string_lossy()
                .into_owned()
        }
    }

    /// The OpenGL framework, opened once, for looking GL functions up by name.
    fn framework() -> *mut c_void {
        static HANDLE: OnceLock<usize> = OnceLock::new();
        *HANDLE.get_or_init(|| {
            let path = c"/System/Library/Frameworks/OpenGL.framework/OpenGL";
            // SAFETY: a NUL-terminated path; the framework is already loaded (relief links it).
            unsafe { libc::dlopen(path.as_ptr(), libc::RTLD_LAZY | libc::RTLD_LOCAL) as usize }
        }) as *mut c_void
    }

    /// The context, released and destroyed on drop.
    pub struct NativeContext(CGLContextObj);

    impl NativeContext {
        pub fn api(&self) -> &str {
            "CGL"
        }
    }

    impl Drop for NativeContext {
        fn drop(&mut self) {
            // SAFETY: the context was made by CGLCreateContext; it is released from this
            // thread first if current here (Gpu is not Send, so this is its thread).
            unsafe {
                if CGLGetCurrentContext() == self.0 {
                    CGLSetCurrentContext(std::ptr::null_mut());
                }
                CGLDestroyContext(self.0);
            }
        }
    }

    /// Creates an OpenGL 4.1 core context, current on this thread, with no drawable.
    pub fn create() -> Result<(glow::Context, NativeContext), GpuError> {
        let mut format: CGLPixelFormatObj = std::ptr::null_mut();
        let mut why = String::new();
        for accelerated in [true, false] {
            let list = attributes::list(accelerated);
            let mut count = 0;
            // SAFETY: a zero-terminated attribute list and two out-parameters.
            let e = unsafe { CGLChoosePixelFormat(list.as_ptr(), &mut format, &mut count) };
            if e == kCGLNoError && !format.is_null() {
                break;
            }
            why = if e == kCGLNoError {
                "no pixel format matches".into()
            } else {
                describe(e)
            };
        }
        if format.is_null() {
            return Err(GpuError::Version {
                found: format!("not offered by CGL ({why})"),
            });
        }
        let mut context: CGLContextObj = std::ptr::null_mut();
        // SAFETY: a valid pixel format; the context retains it, so it is released here.
        let e = unsafe {
            let e = CGLCreateContext(format, std::ptr::null_mut(), &mut context);
            CGLReleasePixelFormat(format);
            e
        };
        if e != kCGLNoError || context.is_null() {
            return Err(GpuError::Context(format!(
                "cannot create a CGL context: {}",
                describe(e)
            )));
        }
        let owner = NativeContext(context);
        // SAFETY: a live context, made current on this thread only.
        let e = unsafe { CGLSetCurrentContext(context) };
        if e != kCGLNoError {
            return Err(GpuError::Context(format!(
                "cannot make the CGL context current: {}",
                describe(e)
            )));
        }
        let framework = framework();
        if framework.is_null() {
            return Err(GpuError::Context(
                "cannot open OpenGL.framework to load GL functions".into(),
            ));
        }
        // SAFETY: the context is current; dlsym on the framework's handle.
        let gl = unsafe {
            glow::Context::from_loader_function_cstr(|name| {
                libc::dlsym(framework, name.as_ptr()).cast_const()
            })
        };
        Ok((gl, owner))
    }
}
