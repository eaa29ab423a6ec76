//! Frame time of the real window, as a user sees it: `relief` under an Xvfb of this bench's
//! own, redrawing a static frame (a timeline that only waits keeps it drawing), timed by
//! Mesa's GALLIUM_HUD dump (one swap-to-swap frame time per line, for any GL program).
//!
//! `cargo bench --bench window` prints ms/frame (median and mean) in three states, relief's
//! frames unpaced (`RELIEF_PACE=off`), as fast as the driver draws them.
//! `cargo bench --bench window -- --anchor DIR` sets relief against the course's C++ program
//! instead (DIR is its built `src/` folder with `main.exe`, or the executable itself; never
//! part of this repo), the two taking turns ([`parity`]), its state driven by xdotool keys
//! (its key table: u raises both tessellation levels, f the function, s the stereo mode).
//! `cargo bench --bench window -- --checklist` measures the live checklist instead
//! ([`checklist`]); `-- --hitch`, what a save costs the running window ([`hitch`]).
//! Needs Xvfb, xdotool and ImageMagick's `import`, like the e2e tests.

#[path = "window/checklist.rs"]
mod checklist;
#[path = "window/hitch.rs"]
mod hitch;
#[path = "window/parity.rs"]
mod parity;
#[path = "window/rig.rs"]
mod rig;
#[path = "../tests/it/common/xvfb.rs"]
#[allow(dead_code)] // start(): this bench needs the 900x600 screen
mod xvfb;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use xvfb::Xvfb;

/// Frames of the first second after the state is reached are dropped (shader JIT, first
/// allocations); then this long is measured.
const SETTLE: Duration = Duration::from_millis(1000);
const MEASURE: Duration = Duration::from_millis(4000);

struct State {
    name: &'static str,
    /// relief's `--set`s.
    sets: &'static [&'static str],
    /// The anchor's keys from its start-up state (tessellation 40, function 1, mono).
    keys: &'static [(&'static str, usize)],
}

const STATES: [State; 3] = [
    State {
        name: "default (tess 40, function 1)",
        sets: &[],
        keys: &[],
    },
    State {
        name: "tess 64, function 6",
        sets: &["tess_inner=64", "tess_outer=64", "function=6"],
        keys: &[("u", 24), ("f", 5)],
    },
    State {
        name: "tess 64, function 6, anaglyph",
        sets: &[
            "tess_inner=64",
            "tess_outer=64",
            "function=6",
            "stereo=anaglyph",
        ],
        keys: &[("u", 24), ("f", 5), ("s", 1)],
    },
];

#[derive(Clone, Copy, PartialEq)]
enum Program {
    Relief,
    Anchor,
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn xdotool(display: &str, args: &[&str]) -> String {
    let out = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display)
        .stderr(Stdio::null())
        .output()
        .expect("run xdotool (apt-get install xdotool)");
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// The id of the first visible window whose name matches `pattern`, once it exists.
fn find_window(display: &str, pattern: &str, child: &mut Child) -> String {
    let start = Instant::now();
    loop {
        let id = xdotool(display, &["search", "--onlyvisible", "--name", pattern]);
        if let Some(first) = id.lines().next() {
            return first.to_string();
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the program exited ({status}) before its window showed");
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no window named {pattern} after 20 s"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn screenshot(display: &str, id: &str, path: &Path) {
    let ok = Command::new("import")
        .args(["-window", id])
        .arg(path)
        .env("DISPLAY", display)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "import could not capture window {id}");
}

/// A program started in `state` on `x`, its frame times dumped into `dump`.
struct Running {
    child: Child,
    id: String,
    dump: PathBuf,
    started: Instant,
    /// When the state was reached, since the spawn.
    ready: Duration,
}

/// Starts `program` on `x` and brings it to `state`: relief by its `--set`s, the course's
/// program by its keys. `tag` names its frame-time dump.
fn start(x: &Xvfb, program: Program, state: &State, anchor: Option<&Path>, tag: &str) -> Running {
    let root = env!("CARGO_MANIFEST_DIR");
    let dump =
        std::env::temp_dir().join(format!("relief-window-bench-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dump);
    std::fs::create_dir_all(&dump).unwrap();
    let mut cmd = match program {
        Program::Relief => {
            let script = dump.join("wait.rhai");
            std::fs::write(&script, "wait(120);\n").unwrap();
            let mut c = Command::new(env!("CARGO_BIN_EXE_relief"));
            // What a frame costs, as the course's program draws: as fast as the driver allows,
            // not once per display refresh (src/app/pace.rs).
            c.arg(&script).arg("--root").arg(root).current_dir(root);
            c.env("RELIEF_PACE", "off");
            for s in state.sets {
                c.args(["--set", s]);
            }
            c
        }
        Program::Anchor => {
            let exe = anchor.unwrap();
            let mut c = Command::new(exe);
            // It reads its shaders and textures from its own folder.
            c.current_dir(exe.parent().unwrap());
            c
        }
    };
    let started = Instant::now();
    let mut child = cmd
        .env("DISPLAY", &x.display)
        .env("GALLIUM_HUD", "fps,frametime")
        .env("GALLIUM_HUD_VISIBLE", "false")
        .env("GALLIUM_HUD_PERIOD", "0.5")
        .env("GALLIUM_HUD_DUMP_DIR", &dump)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start the program");
    let pattern = match program {
        Program::Relief => "^relief",
        Program::Anchor => "^INF2705",
    };
    let id = find_window(&x.display, pattern, &mut child);
    if program == Program::Anchor {
        // It opens at (100, 100): bring it whole onto the 900x600 screen, like relief.
        xdotool(&x.display, &["windowmove", "--sync", &id, "0", "0"]);
        xdotool(&x.display, &["windowfocus", "--sync", &id]);
        for &(key, times) in state.keys {
            let keys: Vec<&str> = std::iter::repeat_n(key, times).collect();
            let mut args = vec!["key", "--delay", "40"];
            args.extend(keys);
            xdotool(&x.display, &args);
        }
    }
    let ready = started.elapsed();
    Running {
        child,
        id,
        dump,
        started,
        ready,
    }
}

impl Running {
    /// Quits with q and reads every frame with when it ended (since the spawn, on the
    /// dump's clock, see rig::frames_between), from `skip` to `until`.
    fn finish(mut self, x: &Xvfb, skip: Duration, until: Duration) -> Vec<(Duration, f64)> {
        let last = rig::quit(x, &self.id, &mut self.child).duration_since(self.started);
        let frames = rig::frames_between(&self.dump, last, skip, until);
        let _ = std::fs::remove_dir_all(&self.dump);
        frames
    }
}

/// One run of relief in `state`: start, reach the state, settle, screenshot, measure, quit
/// with q, and read the frame times that fall in the measured span.
fn run(x: &Xvfb, state: &State, shot: &Path) -> Vec<f64> {
    let tag = shot.file_stem().unwrap().to_string_lossy().to_string();
    let r = start(x, Program::Relief, state, None, &tag);
    std::thread::sleep(SETTLE);
    screenshot(&x.display, &r.id, shot);
    std::thread::sleep(MEASURE);
    let skip = r.ready + SETTLE;
    let frames: Vec<f64> = r
        .finish(x, skip, skip + MEASURE)
        .into_iter()
        .map(|(_, f)| f)
        .collect();
    assert!(
        frames.len() >= 20,
        "only {} frames measured in {}",
        frames.len(),
        state.name
    );
    frames
}

/// Fraction of pixels whose channels differ by more than 24 levels (a rough "same state"
/// check between the two programs' screenshots; their pictures are not identical).
fn differing(a: &Path, b: &Path) -> f64 {
    let (Ok(a), Ok(b)) = (image::open(a), image::open(b)) else {
        return f64::NAN;
    };
    let (a, b) = (a.to_rgb8(), b.to_rgb8());
    if a.dimensions() != b.dimensions() {
        return 1.0;
    }
    let n = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 24))
        .count();
    n as f64 / (a.width() * a.height()) as f64
}

fn anchor_arg() -> Option<PathBuf> {
    let args: Vec<String> = std::env::args().collect();
    let at = args.iter().position(|a| a == "--anchor")?;
    let Some(path) = args.get(at + 1) else {
        eprintln!("window bench: --anchor needs the course program's folder or executable");
        std::process::exit(2);
    };
    let path = PathBuf::from(path);
    let exe = if path.is_dir() {
        path.join("main.exe")
    } else {
        path
    };
    if !exe.is_file() {
        eprintln!(
            "window bench: --anchor {}: no built program there (build it with `make exe` in its src/)",
            exe.display()
        );
        std::process::exit(2);
    }
    Some(std::fs::canonicalize(exe).unwrap())
}

fn main() {
    let anchor = anchor_arg();
    xvfb::require_tools();
    let x = Xvfb::start_screen("900x600");
    if std::env::args().any(|a| a == "--checklist") {
        return checklist::run(&x);
    }
    if std::env::args().any(|a| a == "--hitch") {
        return hitch::run(&x, anchor.as_deref());
    }
    let shots = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("window-bench");
    std::fs::create_dir_all(&shots).unwrap();
    if let Some(anchor) = anchor {
        return parity::run(&x, &anchor, &shots);
    }
    let mut medians = Vec::new();
    let mut lines = Vec::new();
    for (n, state) in STATES.iter().enumerate() {
        let mut frames = Vec::new();
        for run_index in 0..3 {
            let shot = shots.join(format!("state{n}-relief-{run_index}.png"));
            let r = run(&x, state, &shot);
            eprintln!(
                "  {:<30} {:.2} ms median, {:.2} mean, {} frames",
                state.name,
                median(&r),
                mean(&r),
                r.len()
            );
            frames.extend(r);
        }
        medians.push(median(&frames));
        lines.push(format!(
            "{:<30} relief {:6.2} ms/frame median, {:6.2} mean",
            state.name,
            median(&frames),
            mean(&frames)
        ));
    }
    println!("window frame time, 900x600 on Xvfb, GALLIUM_HUD frametime (3 runs of {} s after {} s settling; medians pool every run's frames):",
        MEASURE.as_secs_f64(), SETTLE.as_secs_f64());
    for l in lines {
        println!("{l}");
    }
    println!(
        "anaglyph / mono (tess 64, function 6): {:.2} (goal <= 2)",
        medians[2] / medians[1]
    );
    println!("screenshots: {}", shots.display());
}
