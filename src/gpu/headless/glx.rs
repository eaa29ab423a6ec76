//! X11 without an EGL device: a GLX context with no drawable at all, on an X connection of
//! its own. Frames go to FBOs, so no window or pbuffer is needed (GLX_ARB_create_context lets
//! a 3.0+ context be current without one).
//!
//! Each context opens its own connection (`XOpenDisplay`) and closes it when dropped, so any
//! thread can make as many contexts as it likes and nothing outlives them: the X server
//! frees every resource of a connection when it closes. Xlib's error handler is per process;
//! relief installs one, once, that hands errors on its own connections to glutin (which
//! needs them to report, say, a GL version the server does not offer) and passes every other
//! connection's errors to the handler it replaced (winit's, when a window is open too).

use crate::gpu::ask::FewestSamples;
use crate::gpu::GpuError;
use glutin::api::glx::context::PossiblyCurrentContext;
use glutin::api::glx::display::Display;
use glutin::config::ConfigTemplateBuilder;
use glutin::prelude::*;
use raw_window_handle::{RawDisplayHandle, XlibDisplayHandle};
use std::collections::BTreeSet;
use std::ffi::{c_int, c_void};
use std::ptr::NonNull;
use std::sync::{Mutex, OnceLock};
use x11_dl::xlib;

type ErrorHandler = unsafe extern "C" fn(*mut xlib::Display, *mut xlib::XErrorEvent) -> c_int;
type Hook = Box<dyn Fn(*mut c_void, *mut c_void) -> bool + Send + Sync>;

/// libX11, loaded once.
static XLIB: OnceLock<Result<xlib::Xlib, String>> = OnceLock::new();
/// glutin's GLX error hook (the same function for every display it opens).
static GLUTIN_HOOK: OnceLock<Hook> = OnceLock::new();
/// The handler relief's replaced, for errors on other connections.
static PREVIOUS: OnceLock<Option<ErrorHandler>> = OnceLock::new();
/// relief's own connections, as addresses.
static OURS: Mutex<BTreeSet<usize>> = Mutex::new(BTreeSet::new());

fn xlib() -> Result<&'static xlib::Xlib, GpuError> {
    XLIB.get_or_init(|| {
        xlib::Xlib::open().map_err(|e| format!("cannot load libX11 ({e}); install libx11-6"))
    })
    .as_ref()
    .map_err(|e| GpuError::Context(e.clone()))
}

fn ours(display: *mut xlib::Display) -> bool {
    OURS.lock()
        .map(|set| set.contains(&(display as usize)))
        .unwrap_or(false)
}

unsafe extern "C" fn on_error(display: *mut xlib::Display, event: *mut xlib::XErrorEvent) -> c_int {
    if !ours(display) {
        return match PREVIOUS.get().copied().flatten() {
            // SAFETY: the previous handler with the arguments Xlib gave us.
            Some(previous) => unsafe { previous(display, event) },
            None => 0,
        };
    }
    let handled = GLUTIN_HOOK
        .get()
        .is_some_and(|hook| hook(display.cast(), event.cast()));
    if !handled {
        // SAFETY: Xlib passes a valid event to its handler.
        let code = unsafe { (*event).error_code };
        log::warn!("X error {code} on the headless GLX connection (ignored)");
    }
    0
}

/// Installs relief's Xlib error handler, once per process.
fn install_handler(xlib: &xlib::Xlib) {
    PREVIOUS.get_or_init(|| {
        // SAFETY: XInitThreads before relief's first Xlib call (a no-op if winit, or libX11
        // itself, already made Xlib thread-safe); the handler is a plain function.
        unsafe {
            (xlib.XInitThreads)();
            (xlib.XSetErrorHandler)(Some(on_error))
        }
    });
}

/// An X connection of relief's own, closed on drop.
struct Connection {
    xlib: &'static xlib::Xlib,
    display: NonNull<xlib::Display>,
}

impl Connection {
    fn open() -> Result<Connection, GpuError> {
        let Some(name) = std::env::var_os("DISPLAY").filter(|d| !d.is_empty()) else {
            return Err(GpuError::Context(
                "DISPLAY is not set (run under an X server such as Xvfb, or install Mesa's EGL \
                 to render without one)"
                    .into(),
            ));
        };
        let xlib = xlib()?;
        install_handler(xlib);
        // SAFETY: NULL opens $DISPLAY.
        let display =
            NonNull::new(unsafe { (xlib.XOpenDisplay)(std::ptr::null()) }).ok_or_else(|| {
                GpuError::Context(format!(
                    "cannot open the X display {}",
                    name.to_string_lossy()
                ))
            })?;
        if let Ok(mut set) = OURS.lock() {
            set.insert(display.as_ptr() as usize);
        }
        Ok(Connection { xlib, display })
    }
}

impl Drop for Connection {
    fn drop(&mut self) {
        // SAFETY: the display was opened by XOpenDisplay and nothing uses it any more.
        unsafe { (self.xlib.XCloseDisplay)(self.display.as_ptr()) };
        if let Ok(mut set) = OURS.lock() {
            set.remove(&(self.display.as_ptr() as usize));
        }
    }
}

/// The context, its glutin display and the connection under them, freed in that order.
pub struct NativeContext {
    context: Option<PossiblyCurrentContext>,
    display: Option<Display>,
    _connection: Connection,
    api: String,
}

impl NativeContext {
    pub fn api(&self) -> &str {
        &self.api
    }
}

impl Drop for NativeContext {
    fn drop(&mut self) {
        // Not current first: a context destroyed while current is freed only when released,
        // which would be after its connection is gone.
        if let Some(context) = self.context.take() {
            if let Err(e) = context.make_not_current() {
                log::warn!("cannot release the headless GLX context: {e}");
            }
        }
        self.display = None;
    }
}

fn err(what: &str, e: impl std::fmt::Display) -> GpuError {
    GpuError::Context(format!("{what}: {e}"))
}

/// Creates an OpenGL 4.1+ core context, current on this thread, with no drawable.
pub fn create() -> Result<(glow::Context, NativeContext), GpuError> {
    let connection = Connection::open()?;
    let xlib = connection.xlib;
    // SAFETY: a live display.
    let screen = unsafe { (xlib.XDefaultScreen)(connection.display.as_ptr()) };
    let handle = RawDisplayHandle::Xlib(XlibDisplayHandle::new(
        Some(connection.display.cast()),
        screen,
    ));
    let register: glutin::api::glx::XlibErrorHookRegistrar = Box::new(|hook| {
        let _ = GLUTIN_HOOK.set(hook);
    });
    // SAFETY: the display is live for as long as the glutin display (dropped first), and the
    // hook is called from relief's error handler for this connection.
    let display = unsafe { Display::new(handle, register) }
        .map_err(|e| err("no GLX on this X display", e))?;
    let api = display.version_string();
    // SAFETY: plain config queries on a valid display.
    let config = unsafe { display.find_configs(ConfigTemplateBuilder::new().build()) }
        .map_err(|e| err("no GLX config", e))?
        .fewest_samples()
        .ok_or_else(|| {
            GpuError::Context(format!(
                "{api} offers no OpenGL config on this screen (is an OpenGL driver installed?)"
            ))
        })?;
    let attributes = crate::gpu::ask::core_41(None);
    // SAFETY: config and display belong together.
    let context =
        unsafe { display.create_context(&config, &attributes) }.map_err(|e| GpuError::Version {
            found: format!("not offered by {api} ({e})"),
        })?;
    let context = context
        .make_current_surfaceless()
        .map_err(|e| err("cannot make the GLX context current without a drawable", e))?;
    // SAFETY: the context is current on this thread.
    let gl =
        unsafe { glow::Context::from_loader_function_cstr(|name| display.get_proc_address(name)) };
    Ok((
        gl,
        NativeContext {
            context: Some(context),
            display: Some(display),
            _connection: connection,
            api,
        },
    ))
}
