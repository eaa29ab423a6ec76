//! What the window bench's live modes share: a workspace made by `relief init`, `relief` run
//! in it with GALLIUM_HUD's frame-time dump, saves that Mesa's disk cache has never seen, and
//! the dump read back against the bench's clock.

use super::xdotool;
use super::xvfb::{stop, wait_timeout, Xvfb};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// `relief ARGS DIR` (an `init`), which must succeed.
pub fn init(args: &[&str], dir: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .arg(dir)
        .output()
        .expect("run relief init");
    assert!(out.status.success(), "relief {args:?} failed");
}

/// Saves of a workspace's `shaders/surface.frag`, each declaring a constant with a new value
/// (this run's clock, then counting), so Mesa's disk cache has never seen the source: a
/// user's edit is new too.
pub struct Saves {
    dir: PathBuf,
    frag: PathBuf,
    original: String,
    next: u64,
    /// Where the nonce goes: None at the end of the file (given code), else inside E9's
    /// part, after the part's line that takes the diffuse colour (`Saves::in_part`).
    part_line: Option<usize>,
}

impl Saves {
    pub fn of(workspace: &Path) -> Saves {
        let frag = workspace.join("shaders/surface.frag");
        let original = std::fs::read_to_string(&frag).unwrap();
        let next = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64;
        Saves {
            dir: workspace.to_path_buf(),
            frag,
            original,
            next,
            part_line: None,
        }
    }

    /// Saves that edit inside E9's part of surface.frag (the code between its lab marks), as
    /// a student's edits do, instead of the given code: a lab graded on its own code then
    /// compiles E9's text alone again.
    pub fn in_part(workspace: &Path) -> Saves {
        let mut saves = Saves::of(workspace);
        let at = saves
            .original
            .lines()
            .position(|l| l.trim_start().starts_with("vec3 diffuse ="))
            .expect("surface.frag takes the diffuse colour in E9's part");
        saves.part_line = Some(at + 1);
        saves
    }

    /// Writes the next save whole and renames it into place, as editors save; returns when
    /// the rename began.
    pub fn save(&mut self) -> Instant {
        let nonce = format!(
            "const float reliefBenchNonce = {}.0;",
            self.next % 1_000_000
        );
        let text = match self.part_line {
            None => format!("{}\n{nonce}\n", self.original),
            Some(at) => {
                let mut lines: Vec<&str> = self.original.lines().collect();
                let indented = format!("    {nonce}");
                lines.insert(at, &indented);
                lines.join("\n") + "\n"
            }
        };
        self.next += 1;
        let tmp = self.dir.join("surface.frag.tmp");
        std::fs::write(&tmp, text).unwrap();
        let at = Instant::now();
        std::fs::rename(&tmp, &self.frag).unwrap();
        at
    }
}

/// q to the window `id`, then the process's end (killed after 10 s).
/// Returns when q was sent: the last swap is at most a frame after it.
pub fn quit(x: &Xvfb, id: &str, child: &mut Child) -> Instant {
    xdotool(&x.display, &["windowfocus", "--sync", id]);
    xdotool(&x.display, &["key", "q"]);
    let sent = Instant::now();
    if wait_timeout(child, Duration::from_secs(10)).is_none() {
        stop(child);
    }
    sent
}

/// One run's frame times from `skip` to `until` (times since the spawn), the dump's clock
/// set by `last`, when q was sent ([`frames_ending`]).
pub fn frames(dump: &Path, last: Duration, skip: Duration, until: Duration) -> Vec<f64> {
    frames_between(dump, last, skip, until)
        .into_iter()
        .map(|(_, f)| f)
        .collect()
}

/// [`frames`], each with when it ended.
pub fn frames_between(
    dump: &Path,
    last: Duration,
    skip: Duration,
    until: Duration,
) -> Vec<(Duration, f64)> {
    frames_ending(dump, last)
        .into_iter()
        .filter(|(t, _)| *t >= skip && *t <= until)
        .collect()
}

/// `relief` in the workspace `root` on the bench's Xvfb, its frame times dumped into
/// `dump`, its log on a pipe, with `env` added; `redraw`: a timeline that only waits keeps it
/// drawing.
pub fn relief_env(x: &Xvfb, root: &Path, dump: &Path, redraw: bool, env: &[(&str, &str)]) -> Child {
    std::fs::create_dir_all(dump).unwrap();
    let script = dump.join("wait.rhai");
    std::fs::write(&script, "wait(600);\n").unwrap();
    let mut relief = Command::new(env!("CARGO_BIN_EXE_relief"));
    if redraw {
        relief.arg(&script);
    }
    relief
        .arg("--root")
        .arg(root)
        .env("DISPLAY", &x.display)
        .env("RUST_LOG", "relief=info")
        .env("GALLIUM_HUD", "fps,frametime")
        .env("GALLIUM_HUD_VISIBLE", "false")
        .env("GALLIUM_HUD_PERIOD", "0")
        .env("GALLIUM_HUD_DUMP_DIR", dump)
        .envs(env.iter().copied())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start relief")
}

/// Every frame of the dump with when it ended, in time since the spawn, the dump's clock set
/// by its end: the running sum of swap-to-swap times is the time since the first swap, and
/// the last swap came within a frame of `last` (q sent, also since the spawn). The first
/// swap's own time after the spawn (start-up, a few hundred ms) is then no error.
///
/// Every context of the process gets a HUD, and each opens the dump anew: the first build
/// worker's context (made for the baked variant, during the settle) truncates the
/// file while the window's HUD goes on writing at its own offset, so the frames before it
/// read back as NUL bytes. They are skipped; the frames after them keep their place, since
/// the clock is set by the end.
pub fn frames_ending(dump: &Path, last: Duration) -> Vec<(Duration, f64)> {
    let text = std::fs::read(dump.join("frametime_(ms)"))
        .expect("GALLIUM_HUD wrote no frametime dump (is this Mesa?)");
    let frames: Vec<f64> = String::from_utf8_lossy(&text)
        .lines()
        .filter_map(|l| {
            l.trim_matches(|c: char| c == '\0' || c.is_whitespace())
                .parse::<f64>()
                .ok()
        })
        .collect();
    // The first swap's time since the spawn, from which the running sum goes on.
    let mut sum = last.as_secs_f64() * 1e3 - frames.iter().sum::<f64>();
    frames
        .into_iter()
        .map(|f| {
            sum += f;
            (Duration::from_secs_f64(sum.max(0.0) / 1e3), f)
        })
        .collect()
}

/// Waits `span` and returns the cores process `pid` kept busy meanwhile: its CPU time over
/// the wall time.
pub fn busy_cores(pid: u32, span: Duration) -> f64 {
    let (from, cpu) = (Instant::now(), cpu_seconds(pid));
    std::thread::sleep(span);
    (cpu_seconds(pid) - cpu) / from.elapsed().as_secs_f64()
}

/// The CPU time process `pid` has used so far, all its threads, user and system, from
/// /proc (its clock ticks by `getconf CLK_TCK`).
fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("read /proc/PID/stat");
    // The fields after the command's name (in parentheses, which may hold spaces): the state,
    // then ... utime and stime, the 14th and 15th fields of the line.
    let after = &stat[stat.rfind(')').expect("a /proc stat line") + 1..];
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks / clock_ticks()
}

fn clock_ticks() -> f64 {
    let out = Command::new("getconf")
        .arg("CLK_TCK")
        .output()
        .expect("run getconf");
    String::from_utf8_lossy(&out.stdout)
        .trim()
        .parse()
        .unwrap_or(100.0)
}
