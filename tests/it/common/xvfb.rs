//! An Xvfb server of a test's own, and the process helpers around it, for the suites that
//! drive real windows (tests/it/e2e/) or need a display (tests/it/headless.rs).

use std::io::Read;
use std::path::Path;
use std::process::{Child, ChildStdout, Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Fails (never skips) when the X tools are missing, naming the packages.
pub fn require_tools() {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let missing: Vec<&str> = ["Xvfb", "xdotool", "import"]
        .into_iter()
        .filter(|tool| !std::env::split_paths(&path).any(|dir| dir.join(tool).is_file()))
        .collect();
    assert!(
        missing.is_empty(),
        "the e2e tests drive the real window and need {} on PATH (import is ImageMagick's); install them with \
         `apt-get install xvfb xdotool imagemagick` (.ci/run does)",
        missing.join(", ")
    );
}

/// Sends SIGTERM (so the process can clean up), then SIGKILL if it is still there after 2 s.
pub fn stop(child: &mut Child) {
    if let Ok(Some(_)) = child.try_wait() {
        return;
    }
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .stderr(Stdio::null())
        .status();
    if wait_timeout(child, Duration::from_secs(2)).is_none() {
        let _ = child.kill();
        let _ = child.wait();
    }
}

pub fn wait_timeout(child: &mut Child, timeout: Duration) -> Option<ExitStatus> {
    let start = Instant::now();
    loop {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        if start.elapsed() > timeout {
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// An Xvfb server, killed on drop (also when the test panics).
pub struct Xvfb {
    child: Child,
    _stdout: ChildStdout,
    pub display: String,
}

impl Xvfb {
    /// Starts Xvfb on the first display from :90 that is free. `-displayfd` makes it print
    /// the number once it accepts connections, or it exits when the display is taken (also by
    /// a concurrent test), and then the next one is tried.
    pub fn start() -> Xvfb {
        Xvfb::start_screen("1280x800")
    }

    /// [`Xvfb::start`] with a screen of `size` pixels ("WxH", or "WxHxDEPTH"): a window must
    /// fit on it whole for `import` to capture all of it.
    pub fn start_screen(size: &str) -> Xvfb {
        // "WxH" is a 24-bit screen; "WxHxD" names the depth too.
        let screen = match size.matches('x').count() {
            1 => format!("{size}x24"),
            _ => size.to_string(),
        };
        for n in 90..190 {
            if Path::new(&format!("/tmp/.X{n}-lock")).exists()
                || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
            {
                continue;
            }
            let mut child = Command::new("Xvfb")
                .arg(format!(":{n}"))
                .args(["-displayfd", "1", "-nolisten", "tcp", "-noreset"])
                // 96 dpi: winit's scale factor is 1 (WINIT_X11_SCALE_FACTOR overrides it).
                .args(["-screen", "0", &screen, "-dpi", "96"])
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::null())
                .spawn()
                .expect("start Xvfb");
            let mut stdout = child.stdout.take().unwrap();
            let (tx, rx) = mpsc::channel();
            let reader = std::thread::spawn(move || {
                let mut line = String::new();
                let mut byte = [0u8; 1];
                while let Ok(1) = stdout.read(&mut byte) {
                    if byte[0] == b'\n' {
                        break;
                    }
                    line.push(byte[0] as char);
                }
                let _ = tx.send(line);
                stdout
            });
            match rx.recv_timeout(Duration::from_secs(10)) {
                Ok(line) if line.trim() == n.to_string() => {
                    let stdout = reader.join().unwrap();
                    return Xvfb {
                        child,
                        _stdout: stdout,
                        display: format!(":{n}"),
                    };
                }
                _ => {
                    stop(&mut child);
                }
            }
        }
        panic!("no free X display in :90..:189 for Xvfb");
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        stop(&mut self.child);
    }
}
