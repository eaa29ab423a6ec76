//! The window harness of the end-to-end tests: `relief` under an own Xvfb (xvfb.rs beside
//! this file), xdotool for real X events and ImageMagick's `import` for screenshots; what
//! relief logs is read by stderr.rs. Used by tests/it/e2e/, tests/it/hidpi.rs and
//! tests/it/window_shots.rs.
#![allow(dead_code)]

use super::xvfb::{stop, wait_timeout, Xvfb};
use image::RgbImage;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// How long a step may take to show (the first anaglyph frame JIT-compiles new variants).
pub const STEP_TIMEOUT: Duration = Duration::from_secs(15);
/// Frames "equal within tolerance": at most `SAME_PIXELS` pixels (0.2% of the frame) have a
/// channel off by more than `SAME_LEVELS` (3%); a 10% dimming fails. The window and
/// `relief shot` differ in ~30 edge pixels, by a level or two.
pub const SAME_LEVELS: u8 = 8;
pub const SAME_PIXELS: usize = 1080;

pub fn relief_bin() -> &'static str {
    env!("CARGO_BIN_EXE_relief")
}

/// A fresh workspace written by `relief init`, removed on drop unless the test failed.
pub struct TempWorkspace(pub PathBuf);

impl TempWorkspace {
    pub fn init(name: &str) -> TempWorkspace {
        let dir = std::env::temp_dir().join(format!("relief-e2e-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let o = Command::new(relief_bin())
            .arg("init")
            .arg(&dir)
            .output()
            .expect("run relief init");
        assert!(
            o.status.success(),
            "relief init: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        TempWorkspace(dir)
    }
}

impl Drop for TempWorkspace {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// The window, driven through xdotool and captured with import.
pub struct Window {
    pub child: Child,
    pub display: String,
    pub id: String,
    pub ws: PathBuf,
    pub stderr_path: PathBuf,
    pub frames_dir: PathBuf,
    pub step: u32,
}

impl Window {
    pub fn open(x: &Xvfb, ws: &Path, test: &str) -> Window {
        Window::open_with(x, ws, test, &[])
    }

    /// `relief --root WS ARGS...`, started in WS (so a relative SCRIPT is the workspace's).
    pub fn open_with(x: &Xvfb, ws: &Path, test: &str, args: &[&str]) -> Window {
        Window::open_env(x, ws, test, args, &[])
    }

    /// [`Window::open_with`] with extra environment variables for relief.
    pub fn open_env(
        x: &Xvfb,
        ws: &Path,
        test: &str,
        args: &[&str],
        env: &[(&str, &str)],
    ) -> Window {
        let frames_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("e2e")
            .join(test);
        let _ = std::fs::remove_dir_all(&frames_dir);
        std::fs::create_dir_all(&frames_dir).unwrap();
        let stderr_path = ws.join("relief-stderr.txt");
        let child = Command::new(relief_bin())
            .arg("--root")
            .arg(ws)
            .args(args)
            .current_dir(ws)
            .env("DISPLAY", &x.display)
            .env_remove("WAYLAND_DISPLAY")
            .envs(env.iter().copied())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&stderr_path).unwrap())
            .spawn()
            .expect("start relief");
        let mut w = Window {
            child,
            display: x.display.clone(),
            id: String::new(),
            ws: ws.to_path_buf(),
            stderr_path,
            frames_dir,
            step: 0,
        };
        // `--sync` waits for the window to be mapped; a window manager-less Xvfb never
        // activates it, so focus is given explicitly before keys.
        let out = w.xdo_output(&["search", "--sync", "--limit", "1", "--name", "^relief"]);
        w.id = out.lines().next().unwrap_or_default().trim().to_string();
        assert!(!w.id.is_empty(), "no window named relief*{}", w.stderr());
        // Focus now, well before the first key: winit sends a synthetic press for every key
        // that is down when the window gains focus, and relief acts on those too, so a key
        // sent right after the focus change could act twice (SPACE pausing and resuming).
        let id = w.id.clone();
        w.xdo(&["windowfocus", "--sync", &id]);
        w
    }

    pub fn xdo_output(&mut self, args: &[&str]) -> String {
        let mut cmd = Command::new("xdotool");
        cmd.args(args).env("DISPLAY", &self.display);
        let start = Instant::now();
        let mut child = cmd
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run xdotool");
        // `search --sync` waits forever: bound it, and notice a relief that died meanwhile
        // (only there: after the quit key relief may well exit before xdotool does).
        loop {
            if let Ok(Some(_)) = child.try_wait() {
                break;
            }
            if args[0] == "search" {
                if let Ok(Some(status)) = self.child.try_wait() {
                    let _ = child.kill();
                    panic!(
                        "relief exited ({status}) before its window showed{}",
                        self.stderr()
                    );
                }
            }
            if start.elapsed() > Duration::from_secs(20) {
                let _ = child.kill();
                panic!("xdotool {args:?} timed out{}", self.stderr());
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        let o = child.wait_with_output().unwrap();
        assert!(
            o.status.success(),
            "xdotool {args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).into_owned()
    }

    pub fn xdo(&mut self, args: &[&str]) {
        self.xdo_output(args);
    }

    /// Presses keys (xdotool key names) in the focused window.
    pub fn keys(&mut self, keys: &[&str]) {
        let id = self.id.clone();
        self.xdo(&["windowfocus", "--sync", &id]);
        let mut args = vec!["key", "--delay", "20"];
        args.extend_from_slice(keys);
        self.xdo(&args);
    }

    /// Moves the pointer to window coordinates.
    pub fn pointer(&mut self, x: i32, y: i32) {
        let id = self.id.clone();
        let (x, y) = (x.to_string(), y.to_string());
        self.xdo(&["mousemove", "--sync", "--window", &id, &x, &y]);
    }

    pub fn title(&mut self) -> String {
        let id = self.id.clone();
        self.xdo_output(&["getwindowname", &id]).trim().to_string()
    }

    /// One screenshot of the window (PPM through a pipe: several times faster than PNG).
    pub fn capture(&mut self) -> RgbImage {
        let o = Command::new("import")
            .args(["-window", &self.id, "-depth", "8", "ppm:-"])
            .env("DISPLAY", &self.display)
            .output()
            .expect("run import");
        assert!(
            o.status.success(),
            "import -window {}: {}{}",
            self.id,
            String::from_utf8_lossy(&o.stderr),
            self.stderr()
        );
        parse_ppm(&o.stdout).unwrap_or_else(|e| panic!("import's output: {e}"))
    }

    /// Waits until the frame differs from `prev` (none: until the window shows anything) and
    /// then holds still over three captures; saves it as `NN-name.png` and returns it.
    pub fn settle(&mut self, prev: Option<&RgbImage>, name: &str) -> RgbImage {
        let start = Instant::now();
        let mut frame = self.capture();
        loop {
            let changed = match prev {
                Some(p) => differing(&frame, p, 0) > 0,
                None => frame.pixels().any(|p| p.0 != frame.get_pixel(0, 0).0),
            };
            if changed {
                break;
            }
            if start.elapsed() > STEP_TIMEOUT {
                let path = self.save(&frame, &format!("{name}.stuck"));
                panic!(
                    "{name}: the window did not change within {STEP_TIMEOUT:?} (frame: {}){}",
                    path.display(),
                    self.stderr()
                );
            }
            std::thread::sleep(Duration::from_millis(30));
            frame = self.capture();
        }
        let mut same = 0;
        while same < 2 {
            std::thread::sleep(Duration::from_millis(40));
            let next = self.capture();
            if next == frame {
                same += 1;
            } else {
                same = 0;
                frame = next;
            }
            assert!(
                start.elapsed() < STEP_TIMEOUT * 2,
                "{name}: the window never held still{}",
                self.stderr()
            );
        }
        eprintln!("e2e: {name}: settled in {:.2?}", start.elapsed());
        self.save(&frame, name);
        frame
    }

    /// Polls screenshots until `ready` holds for one (for a window that never holds still);
    /// saves it as `NN-name.png` and returns it.
    pub fn wait_for(&mut self, name: &str, ready: impl Fn(&RgbImage) -> bool) -> RgbImage {
        let start = Instant::now();
        loop {
            let frame = self.capture();
            if ready(&frame) {
                eprintln!("e2e: {name}: shown after {:.2?}", start.elapsed());
                self.save(&frame, name);
                return frame;
            }
            if start.elapsed() > STEP_TIMEOUT {
                let path = self.save(&frame, &format!("{name}.stuck"));
                panic!(
                    "{name}: not shown within {STEP_TIMEOUT:?} (frame: {}){}",
                    path.display(),
                    self.stderr()
                );
            }
            std::thread::sleep(Duration::from_millis(30));
        }
    }

    /// One screenshot, saved as `NN-name.png`.
    pub fn snap(&mut self, name: &str) -> RgbImage {
        let frame = self.capture();
        self.save(&frame, name);
        frame
    }

    pub fn save(&mut self, img: &RgbImage, name: &str) -> PathBuf {
        self.step += 1;
        let slug: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '.' {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        let path = self.frames_dir.join(format!("{:02}-{slug}.png", self.step));
        img.save(&path).unwrap();
        path
    }

    /// Asserts that `frame` equals `expected` within the tolerance, naming both images.
    pub fn assert_same(&mut self, frame: &RgbImage, expected: &RgbImage, what: &str) {
        let bad = differing(frame, expected, SAME_LEVELS);
        eprintln!("e2e: {what}: {bad} px differ");
        if bad > SAME_PIXELS {
            let a = self.save(frame, &format!("{what}.actual"));
            let e = self.save(expected, &format!("{what}.expected"));
            panic!(
                "{what}: {bad} pixels differ by more than {SAME_LEVELS} levels (allowed {SAME_PIXELS}); see {} and {}{}",
                a.display(),
                e.display(),
                self.stderr()
            );
        }
    }

    /// A `relief shot` of the same workspace, 900x600, with these arguments.
    pub fn shot(&self, name: &str, args: &[&str]) -> Shot {
        let out = self.ws.join(format!("shot-{name}.png"));
        let child = Command::new(relief_bin())
            .arg("shot")
            .arg("--root")
            .arg(&self.ws)
            .arg("-o")
            .arg(&out)
            .args(args)
            .env_remove("DISPLAY")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run relief shot");
        Shot { child, out }
    }

    /// Quits with `key` and returns the exit status (panics if it does not exit in 10 s).
    pub fn quit(mut self, key: &str) -> ExitStatus {
        self.keys(&[key]);
        let start = Instant::now();
        match wait_timeout(&mut self.child, Duration::from_secs(10)) {
            Some(status) => {
                eprintln!("e2e: {key}: exited ({status}) after {:?}", start.elapsed());
                status
            }
            None => panic!("{key}: relief still runs 10 s later{}", self.stderr()),
        }
    }
}

impl Drop for Window {
    fn drop(&mut self) {
        stop(&mut self.child);
    }
}

/// A reference frame being rendered headless, in parallel with the window's steps.
pub struct Shot {
    pub child: Child,
    pub out: PathBuf,
}

impl Shot {
    pub fn image(self) -> RgbImage {
        let o = self.child.wait_with_output().unwrap();
        assert!(
            o.status.success(),
            "relief shot -o {}: {}",
            self.out.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        image::open(&self.out).unwrap().into_rgb8()
    }
}

pub fn parse_ppm(data: &[u8]) -> Result<RgbImage, String> {
    // P6 <w> <h> <max>, whitespace separated (comments allowed), one byte of whitespace,
    // then the raw RGB bytes.
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while i < data.len() && (data[i].is_ascii_whitespace() || data[i] == b'#') {
            if data[i] == b'#' {
                while i < data.len() && data[i] != b'\n' {
                    i += 1;
                }
            }
            i += 1;
        }
        let start = i;
        while i < data.len() && !data[i].is_ascii_whitespace() {
            i += 1;
        }
        if start == i {
            return Err("truncated PPM header".into());
        }
        fields.push(String::from_utf8_lossy(&data[start..i]).into_owned());
    }
    i += 1;
    if fields[0] != "P6" || fields[3] != "255" {
        return Err(format!("not an 8-bit P6 PPM: {fields:?}"));
    }
    let w: u32 = fields[1].parse().map_err(|_| "bad width")?;
    let h: u32 = fields[2].parse().map_err(|_| "bad height")?;
    let raw = data
        .get(i..i + (w * h * 3) as usize)
        .ok_or("truncated PPM data")?;
    RgbImage::from_raw(w, h, raw.to_vec()).ok_or_else(|| "bad PPM size".into())
}

/// Pixels where some channel differs by more than `threshold`.
pub fn differing(a: &RgbImage, b: &RgbImage, threshold: u8) -> usize {
    assert_eq!(a.dimensions(), b.dimensions(), "frame sizes differ");
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > threshold))
        .count()
}
