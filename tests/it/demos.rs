//! The demos shipped in demos/ work: each one loads with the course's surfaces and plays to
//! its end without an event failing, and the worked demo docs/scripting.md walks through
//! ("Presenting") has the steps the docs list, each step's frame renders by `relief shot
//! --step`, and each step changes what is seen, so no `]` of the talk shows the same frame.

use relief::script::{ScriptError, ScriptSet};
use relief::session::{Frames, Session};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const TOUR: &str = "demos/tp6-tour.rhai";
/// The tour's own size (its `size()`, what a recording of the talk shows), given to `shot`,
/// which does not read it: smaller, a caption wraps onto lines that hide the scene the
/// comparison looks at.
const SIZE: &str = "1280x720";

#[derive(Default)]
struct Errors(Vec<String>);

impl Frames for Errors {
    fn error(&mut self, e: &ScriptError) {
        self.0.push(e.to_string());
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A session of the repo's surfaces and the demo `path`, as `relief shot` loads them.
fn session(path: &Path) -> Session {
    let surfaces = Path::new(ROOT).join("scripts/surfaces.rhai");
    let name = path.strip_prefix(ROOT).unwrap().display().to_string();
    let set = ScriptSet::load(&[
        ("scripts/surfaces.rhai".into(), read(&surfaces)),
        (name, read(path)),
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    // The repo ships nine textures (tests/it/textures.rs checks it): `t` and `c` cycle them.
    let scene = set.scene(320, 200, 9);
    Session::new(std::sync::Arc::new(set), scene)
}

fn demos() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("demos"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rhai"))
        .collect();
    out.sort();
    out
}

#[test]
fn every_demo_loads_and_plays_to_its_end_without_an_error() {
    let all = demos();
    assert!(all.iter().any(|p| p.ends_with(TOUR)), "{all:?}");
    for path in all {
        let mut s = session(&path);
        let mut errors = Errors::default();
        let end = s.player().end();
        s.play_on(end, &mut errors);
        assert!(errors.0.is_empty(), "{}: {:?}", path.display(), errors.0);
    }
}

/// The titles of the worked demo as docs/scripting.md lists them: the numbered list of its
/// "The worked demo" section, each item's title in bold.
fn documented_titles() -> Vec<String> {
    let page = read(&Path::new(ROOT).join("docs/scripting.md"));
    let section = page
        .split("### The worked demo")
        .nth(1)
        .expect("docs/scripting.md has a section on the worked demo");
    section
        .lines()
        .take_while(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let (number, rest) = l.split_once(". **")?;
            number.parse::<usize>().ok()?;
            Some(rest.split_once("**")?.0.to_string())
        })
        .collect()
}

#[test]
fn the_tours_steps_are_the_documented_ones_and_each_changes_the_frame() {
    let titles: Vec<String> = session(&Path::new(ROOT).join(TOUR))
        .steps()
        .into_iter()
        .map(|e| {
            assert!(e.hold, "{:?} holds: the talk waits at every step", e.title);
            e.title
        })
        .collect();
    assert_eq!(
        titles,
        documented_titles(),
        "docs/scripting.md lists the steps"
    );
    let dir = crate::common::fresh("demos", "tour");
    std::fs::create_dir_all(&dir).unwrap();
    // One process per step, side by side: each plays the timeline to its step.
    let shots: Vec<_> = (1..=titles.len())
        .map(|n| {
            let out = dir.join(format!("step{n}.png"));
            let child = Command::new(env!("CARGO_BIN_EXE_relief"))
                .args(["shot", TOUR, "--step", &n.to_string(), "--size", SIZE])
                .arg("-o")
                .arg(&out)
                .current_dir(ROOT)
                .env_remove("RELIEF_HEADLESS")
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn();
            (n, out, child)
        })
        .collect();
    let frames: Vec<image::RgbaImage> = shots
        .into_iter()
        .map(|(n, out, child)| {
            let o = child.unwrap().wait_with_output().unwrap();
            assert!(
                o.status.success() && o.stderr.is_empty(),
                "--step {n}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            image::open(&out).unwrap().to_rgba8()
        })
        .collect();
    for (i, pair) in frames.windows(2).enumerate() {
        let changed = changed_fraction(&pair[0], &pair[1]);
        assert!(
            changed > 0.01,
            "step {} ({:?}) looks like step {} ({:?}): {:.1} % of the pixels differ",
            i + 2,
            titles[i + 1],
            i + 1,
            titles[i],
            changed * 100.0
        );
    }
}

/// The bottom rows a caption may cover (src/caption.rs: its margin, a line of text and the
/// box around it, in logical pixels, as a shot draws at scale 1), left out of the
/// comparison: every step has a caption of its own, so only the scene above it says
/// whether a step changes what is seen.
const CAPTION_BAND: u32 = 72;

/// The fraction of pixels above the caption band that differ visibly (more than a few levels
/// in a channel).
fn changed_fraction(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let rows = a.height() - CAPTION_BAND;
    let changed = (0..rows)
        .flat_map(|y| (0..a.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
            p.iter().zip(q).any(|(x, y)| x.abs_diff(y) > 8)
        })
        .count();
    changed as f64 / (a.width() * rows) as f64
}
