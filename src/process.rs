//! The process's policy, the binary's own (ARCHITECTURE.md, "Layers"): how relief ends and
//! how the C heap keeps what the GL driver frees. The one `unsafe` code outside `src/gpu`,
//! two calls into the C library; the library crate denies `unsafe_code`. The benches that
//! end as `relief shot` does include this file too.

/// Ends the process with `code` once a verb is done, skipping the C exit handlers.
///
/// The driver's exit handlers (LLVM's and Mesa's static destructors, registered when the
/// GL driver was loaded) and its teardown free what the kernel frees with the process
/// anyway; skipping both shortens the end of a shot (docs/performance.md). Everything relief
/// writes is closed by then (each verb drops its files and children before it returns);
/// Rust's stdout buffer is flushed here, stderr is unbuffered.
pub fn exit_now(code: u8) -> ! {
    use std::io::Write;
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    extern "C" {
        // POSIX, and the Windows C runtime's as well.
        fn _exit(status: std::ffi::c_int) -> !;
    }
    // SAFETY: _exit only ends the process; nothing of Rust runs after it, so no invariant
    // can be observed broken.
    unsafe { _exit(code.into()) }
}

/// Keeps the memory that the driver frees at the top of the C heap, for its next frame.
/// llvmpipe allocates each draw's tessellated vertices afresh and frees them after it
/// (megabytes at level 64), and glibc gives a freed heap top back to the system once it
/// passes its trim threshold; then every frame faulted the same pages in again, zeroed by
/// the kernel, on the thread that tessellates (docs/performance.md). The heap keeps up to
/// `KEEP` bytes it does not use. Called first in `main`. Elsewhere than glibc, the C
/// library's own policy stays (never measured here).
pub fn keep_driver_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        const KEEP: std::ffi::c_int = 64 << 20;
        // SAFETY: mallopt only sets one of malloc's tunables, under malloc's own lock.
        unsafe {
            libc::mallopt(libc::M_TRIM_THRESHOLD, KEEP);
        }
    }
}
