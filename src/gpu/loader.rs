//! Loading GL functions by name for glow, with WGL's odd failure values handled.
//!
//! `wglGetProcAddress` is documented to return NULL for a function it does not know, but some
//! Windows drivers return 1, 2, 3 or −1 instead. glutin only falls back to `opengl32.dll`'s
//! exports on NULL, so such a value would reach glow as a function pointer and the first call
//! through it would jump to address 1. Here every one of those values is looked up in
//! `opengl32.dll` instead (which exports the GL 1.1 functions wglGetProcAddress does not give).

use std::ffi::{c_void, CStr};

/// True for what `wglGetProcAddress` returns when it has no such function: NULL, or one of
/// the small sentinels 1, 2, 3 and −1 some drivers use.
pub fn is_wgl_failure(address: *const c_void) -> bool {
    matches!(address as isize, -1..=3)
}

/// Wraps a window system's `get_proc_address` for glow. On Windows a failure value from WGL
/// is replaced by `opengl32.dll`'s export of that name (or NULL); elsewhere the lookup is
/// passed through as it is.
pub fn with_fallback<'a>(
    lookup: impl Fn(&CStr) -> *const c_void + 'a,
) -> impl Fn(&CStr) -> *const c_void + 'a {
    move |name| {
        let address = lookup(name);
        if is_wgl_failure(address) {
            opengl32_export(name)
        } else {
            address
        }
    }
}

#[cfg(windows)]
fn opengl32_export(name: &CStr) -> *const c_void {
    use windows_sys::Win32::System::LibraryLoader::{GetModuleHandleW, GetProcAddress};
    let module: Vec<u16> = "opengl32.dll\0".encode_utf16().collect();
    // SAFETY: both strings are NUL-terminated; opengl32.dll is loaded by WGL before any
    // context exists (GetModuleHandleW returns 0 otherwise, and so do we).
    unsafe {
        let opengl32 = GetModuleHandleW(module.as_ptr());
        if opengl32 == 0 {
            return std::ptr::null();
        }
        GetProcAddress(opengl32, name.as_ptr().cast()).map_or(std::ptr::null(), |f| f as _)
    }
}

/// Outside Windows no loader uses sentinels: a failure stays a failure.
#[cfg(not(windows))]
fn opengl32_export(_name: &CStr) -> *const c_void {
    std::ptr::null()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wgl_sentinels_are_failures_and_real_addresses_are_not() {
        for sentinel in [0isize, 1, 2, 3, -1] {
            assert!(is_wgl_failure(sentinel as *const c_void), "{sentinel}");
        }
        for address in [4isize, 0x1000, 0x7ff0_1234_5678, -2] {
            assert!(!is_wgl_failure(address as *const c_void), "{address:#x}");
        }
    }

    #[test]
    fn a_sentinel_never_reaches_glow() {
        let name = c"glClear";
        for sentinel in [1isize, 2, 3, -1] {
            let load = with_fallback(|_| sentinel as *const c_void);
            let got = load(name) as isize;
            assert!(
                !is_wgl_failure(got as *const c_void) || got == 0,
                "{sentinel} -> {got}"
            );
        }
        // A real address passes through untouched.
        let load = with_fallback(|_| 0x1234 as *const c_void);
        assert_eq!(load(name) as isize, 0x1234);
    }
}
