//! Windows without an EGL device: a WGL context on a plain Win32 window of its own that is
//! never shown. WGL can only make a context current on a device context, hence the window;
//! frames still go to FBOs.
//!
//! The window is made with `CreateWindowExW` on the calling thread (no winit event loop, so
//! any thread can make contexts, and as many as it likes) and destroyed with `DestroyWindow`
//! when the context is dropped, on the same thread: `Gpu` is not `Send`, so it is dropped
//! where it was made, as Win32 requires. The class has `CS_OWNDC`, so the device context
//! glutin takes with `GetDC` belongs to the window and goes with it.

use crate::gpu::ask::FewestSamples;
use crate::gpu::loader;
use crate::gpu::GpuError;
use glutin::api::wgl::context::PossiblyCurrentContext;
use glutin::api::wgl::display::Display;
use glutin::api::wgl::surface::Surface;
use glutin::config::ConfigTemplateBuilder;
use glutin::prelude::*;
use glutin::surface::{SurfaceAttributesBuilder, WindowSurface};
use raw_window_handle::{
    RawDisplayHandle, RawWindowHandle, Win32WindowHandle, WindowsDisplayHandle,
};
use std::num::{NonZeroIsize, NonZeroU32};
use std::sync::OnceLock;
use windows_sys::Win32::Foundation::{GetLastError, BOOL, HWND, LPARAM};
use windows_sys::Win32::System::LibraryLoader::GetModuleHandleW;
use windows_sys::Win32::System::Threading::GetCurrentThreadId;
use windows_sys::Win32::UI::WindowsAndMessaging::{
    CreateWindowExW, DefWindowProcW, DestroyWindow, EnumThreadWindows, RegisterClassExW, CS_OWNDC,
    WNDCLASSEXW, WS_OVERLAPPEDWINDOW,
};

/// The window class of every headless window, NUL-terminated UTF-16.
fn class_name() -> &'static [u16] {
    static NAME: OnceLock<Vec<u16>> = OnceLock::new();
    NAME.get_or_init(|| "relief headless\0".encode_utf16().collect())
}

/// Registers the class once per process (a class belongs to the module, not the thread).
fn register_class(instance: isize) -> Result<(), GpuError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let class = WNDCLASSEXW {
                cbSize: std::mem::size_of::<WNDCLASSEXW>() as u32,
                style: CS_OWNDC,
                lpfnWndProc: Some(DefWindowProcW),
                cbClsExtra: 0,
                cbWndExtra: 0,
                hInstance: instance,
                hIcon: 0,
                hCursor: 0,
                hbrBackground: 0,
                lpszMenuName: std::ptr::null(),
                lpszClassName: class_name().as_ptr(),
                hIconSm: 0,
            };
            // SAFETY: the struct is filled in and its strings are 'static.
            match unsafe { RegisterClassExW(&class) } {
                0 => Err(format!(
                    "cannot register a window class (error {})",
                    unsafe { GetLastError() }
                )),
                _ => Ok(()),
            }
        })
        .clone()
        .map_err(GpuError::Context)
}

/// A window that is never shown, destroyed on drop.
struct HiddenWindow {
    hwnd: HWND,
    instance: isize,
}

impl HiddenWindow {
    fn new() -> Result<HiddenWindow, GpuError> {
        // SAFETY: NULL asks for the executable's own module.
        let instance = unsafe { GetModuleHandleW(std::ptr::null()) };
        register_class(instance)?;
        let title: Vec<u16> = "relief (headless)\0".encode_utf16().collect();
        // SAFETY: a registered class, NUL-terminated strings; no parent, menu or parameter.
        let hwnd = unsafe {
            CreateWindowExW(
                0,
                class_name().as_ptr(),
                title.as_ptr(),
                WS_OVERLAPPEDWINDOW,
                0,
                0,
                64,
                64,
                0,
                0,
                instance,
                std::ptr::null(),
            )
        };
        if hwnd == 0 {
            return Err(GpuError::Context(format!(
                "cannot create a hidden window (error {})",
                // SAFETY: reads this thread's last error.
                unsafe { GetLastError() }
            )));
        }
        Ok(HiddenWindow { hwnd, instance })
    }

    fn handle(&self) -> RawWindowHandle {
        let mut handle = Win32WindowHandle::new(NonZeroIsize::new(self.hwnd).expect("checked"));
        handle.hinstance = NonZeroIsize::new(self.instance);
        RawWindowHandle::Win32(handle)
    }
}

impl Drop for HiddenWindow {
    fn drop(&mut self) {
        // SAFETY: the window was made on this thread (the context holding it is not Send).
        if unsafe { DestroyWindow(self.hwnd) } == 0 {
            log::warn!("cannot destroy the hidden window (error {})", unsafe {
                GetLastError()
            });
        }
    }
}

/// How many windows the calling thread has now (the leak test: a thread that only makes
/// headless contexts has none once they are dropped). Counted on the thread, because Windows
/// destroys a thread's windows when it ends, which would hide a leak.
pub fn thread_windows() -> usize {
    unsafe extern "system" fn count(_window: HWND, counter: LPARAM) -> BOOL {
        // SAFETY: `counter` is the address of the usize below, alive during the call.
        unsafe { *(counter as *mut usize) += 1 };
        1
    }
    let mut n = 0usize;
    // SAFETY: enumerates this thread's windows; the callback only counts.
    unsafe {
        EnumThreadWindows(
            GetCurrentThreadId(),
            Some(count),
            &mut n as *mut usize as LPARAM,
        )
    };
    n
}

/// The context, its surface, display and window, freed in that order.
pub struct NativeContext {
    context: Option<PossiblyCurrentContext>,
    surface: Option<Surface<WindowSurface>>,
    display: Option<Display>,
    _window: HiddenWindow,
}

impl NativeContext {
    pub fn api(&self) -> &str {
        "WGL"
    }
}

impl Drop for NativeContext {
    fn drop(&mut self) {
        if let Some(context) = self.context.take() {
            if let Err(e) = context.make_not_current() {
                log::warn!("cannot release the headless WGL context: {e}");
            }
        }
        self.surface = None;
        self.display = None;
    }
}

fn err(what: &str, e: impl std::fmt::Display) -> GpuError {
    GpuError::Context(format!("{what}: {e}"))
}

/// Creates an OpenGL 4.1+ core context, current on this thread, on a hidden window.
pub fn create() -> Result<(glow::Context, NativeContext), GpuError> {
    let window = HiddenWindow::new()?;
    let handle = window.handle();
    // SAFETY: the window is live and has its module's hinstance; WGL loads its extensions
    // through it.
    let display = unsafe {
        Display::new(
            RawDisplayHandle::Windows(WindowsDisplayHandle::new()),
            Some(handle),
        )
    }
    .map_err(|e| err("no WGL (is opengl32.dll there?)", e))?;
    let template = ConfigTemplateBuilder::new()
        .with_depth_size(24)
        .compatible_with_native_window(handle)
        .build();
    // SAFETY: plain pixel-format queries.
    let config = unsafe { display.find_configs(template) }
        .map_err(|e| err("no WGL pixel format", e))?
        .fewest_samples()
        .ok_or_else(|| {
            GpuError::Context("WGL offers no pixel format with a depth buffer".into())
        })?;
    let attributes = crate::gpu::ask::core_41(Some(handle));
    // SAFETY: config, display and window belong together.
    let context =
        unsafe { display.create_context(&config, &attributes) }.map_err(|e| GpuError::Version {
            found: format!("not offered by WGL ({e})"),
        })?;
    let size = NonZeroU32::new(64).expect("non-zero");
    let surface_attributes =
        SurfaceAttributesBuilder::<WindowSurface>::new().build(handle, size, size);
    // SAFETY: as above.
    let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
        .map_err(|e| err("cannot use the hidden window's device context", e))?;
    let context = context
        .make_current(&surface)
        .map_err(|e| err("cannot make the WGL context current", e))?;
    // SAFETY: the context is current on this thread.
    let gl = unsafe {
        glow::Context::from_loader_function_cstr(loader::with_fallback(|name| {
            display.get_proc_address(name)
        }))
    };
    Ok((
        gl,
        NativeContext {
            context: Some(context),
            surface: Some(surface),
            display: Some(display),
            _window: window,
        },
    ))
}
