//! Headless contexts on any thread (ARCHITECTURE.md, "Contexts and threads"): threads side
//! by side each make a context, draw into it, read their own pixels back and drop it, a
//! hundred times in all, and the process holds no more OS objects afterwards than before.
//!
//! The test runs through whichever backend `RELIEF_HEADLESS` picks: EGL in a plain
//! `cargo test`, WGL's hidden windows under Wine (.ci/windows-wine.sh runs this binary
//! there). On Linux a second test runs the first again in a child process through the
//! window-system backend (GLX, one X connection per context) on an Xvfb of its own.
//!
//! A binary of its own, not a module of tests/it/: the first test counts the open files of
//! the whole process before and after, which any test running beside it would change, and
//! the second runs this binary again with `--exact` on the first.

#[cfg(target_os = "linux")]
#[path = "it/common/xvfb.rs"]
#[allow(dead_code)]
mod xvfb;

use relief::gpu::headless::Headless;
use relief::gpu::{Framebuffer, PixelFormat, Target};
use std::sync::{Arc, Barrier, Mutex};

/// The tests here run one at a time: the count of open files must see only its own.
static ALONE: Mutex<()> = Mutex::new(());

const THREADS: usize = 4;
const PER_THREAD: usize = 25;

/// A colour no other (thread, round) pair clears to: 8-bit exact through an RGBA8 target.
fn colour(thread: usize, round: usize) -> [u8; 4] {
    [10 + thread as u8 * 40, 5 + round as u8 * 9, 200, 255]
}

/// Makes a context on this thread, clears an FBO to `rgba` and reads it back.
fn draw_in_a_new_context(rgba: [u8; 4]) -> Result<(Vec<[u8; 4]>, String), String> {
    let h = Headless::new().map_err(|e| e.to_string())?;
    let fb = Framebuffer::new(&h.gpu, 16, 8, PixelFormat::Rgba8).map_err(|e| e.to_string())?;
    h.gpu.bind_target(&Target::Offscreen(&fb));
    h.gpu.viewport(0, 0, 16, 8);
    h.gpu.clear(rgba.map(|c| c as f32 / 255.0));
    let errors = h.gpu.errors();
    if !errors.is_empty() {
        return Err(format!("GL errors: {errors:?}"));
    }
    let pixels = fb.read_rgba8().pixels().map(|p| p.0).collect();
    Ok((pixels, h.describe().to_string()))
}

/// The OS objects this process holds that a leaked context would keep: open file
/// descriptors (an X connection is a socket) on Linux.
fn os_objects() -> usize {
    #[cfg(target_os = "linux")]
    return std::fs::read_dir("/proc/self/fd").map_or(0, |d| d.count());
    #[cfg(not(target_os = "linux"))]
    return 0;
}

/// Windows: the hidden windows of the calling thread, where a leak would show (Windows
/// destroys a thread's windows when the thread ends). Zero elsewhere.
fn thread_windows() -> usize {
    #[cfg(windows)]
    return relief::gpu::headless::thread_windows();
    #[cfg(not(windows))]
    return 0;
}

#[test]
fn a_hundred_contexts_on_four_threads_draw_their_own_pixels_and_leave_nothing_behind() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    // The first context loads the driver, which keeps its own files open for good.
    let (first, through) = draw_in_a_new_context(colour(0, 0)).unwrap_or_else(|e| panic!("{e}"));
    assert!(first.iter().all(|&p| p == colour(0, 0)));
    println!("contexts through {through}");
    assert_eq!(thread_windows(), 0, "the first context's window is left");
    let before = os_objects();
    let start = Arc::new(Barrier::new(THREADS));
    let threads: Vec<_> = (0..THREADS)
        .map(|t| {
            let start = start.clone();
            std::thread::spawn(move || {
                start.wait();
                for round in 0..PER_THREAD {
                    let want = colour(t, round);
                    let (got, _) = draw_in_a_new_context(want)
                        .unwrap_or_else(|e| panic!("thread {t}, context {round}: {e}"));
                    let wrong = got.iter().filter(|&&p| p != want).count();
                    assert_eq!(
                        wrong, 0,
                        "thread {t}, context {round}: {wrong} of {} pixels are not {want:?} (first {:?})",
                        got.len(),
                        got[0]
                    );
                }
                let left = thread_windows();
                assert_eq!(left, 0, "thread {t}: {left} hidden windows left");
            })
        })
        .collect();
    for thread in threads {
        if let Err(e) = thread.join() {
            std::panic::resume_unwind(e);
        }
    }
    let after = os_objects();
    assert_eq!(
        after,
        before,
        "{} contexts made and dropped on {THREADS} threads left {} OS objects behind",
        THREADS * PER_THREAD,
        after as isize - before as isize
    );
}

/// The test above again, in a child process through GLX on an Xvfb of its own, with EGL
/// made unavailable as on a machine without it.
#[cfg(target_os = "linux")]
#[test]
fn the_window_system_backend_gives_each_thread_its_own_context() {
    if std::env::var_os("RELIEF_CONTEXTS_CHILD").is_some() {
        return;
    }
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    let x = xvfb::Xvfb::start();
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "a_hundred_contexts_on_four_threads_draw_their_own_pixels_and_leave_nothing_behind",
            "--nocapture",
        ])
        .env("RELIEF_CONTEXTS_CHILD", "1")
        .env("RELIEF_HEADLESS", "window")
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent.json")
        .env("DISPLAY", &x.display)
        .output()
        .expect("run this test binary again");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    assert!(text.contains("1 passed"), "the child ran no test:\n{text}");
    assert!(
        text.contains("contexts through the window system (GLX"),
        "the child did not use GLX:\n{text}"
    );
}
