//! Live reload, headless: real files in a temp workspace, the real notify watcher, the real
//! renderer. Each test asserts on the rendered frame (and the live program's source hash).

use crate::common;

use relief::capture::Offscreen;
use relief::live::Live;
use relief::render::{Kind, Sources};
use relief::scene::Scene;
use relief::watch::{Batch, Watcher};
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

mod assets;

type Rgb = [u8; 3];

/// A fragment shader that paints the surface one flat colour; it includes tint.glsl.
fn frag(c: Rgb) -> String {
    format!(
        "#version 410 core\n#include \"tint.glsl\"\nout vec4 fragColor;\nvoid main() {{\n    fragColor = vec4(vec3({}, {}, {}) / 255.0 * tint(), 1.0);\n}}\n",
        c[0], c[1], c[2]
    )
}

const TINT: &str = "// multiplies the colour\nvec3 tint() {\n    return vec3(1.0);\n}\n";

struct Harness {
    dir: PathBuf,
    ws: Workspace,
    o: Offscreen,
    live: Live,
    rx: mpsc::Receiver<Batch>,
    scene: Scene,
    watcher: Watcher,
    /// Watcher batches handled so far.
    batches: usize,
}

impl Harness {
    fn new(name: &str) -> Harness {
        let dir = std::env::temp_dir().join(format!("relief-reload-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        Workspace::init(&dir).unwrap();
        std::fs::write(dir.join("shaders/tint.glsl"), TINT).unwrap();
        std::fs::write(dir.join("shaders/surface.frag"), frag([10, 20, 30])).unwrap();
        let common::live::Rig {
            ws,
            o,
            live,
            rx,
            scene,
            watcher,
        } = common::live::start(&dir, 400);
        let h = Harness {
            dir,
            ws,
            o,
            live,
            rx,
            scene,
            watcher,
            batches: 0,
        };
        assert_eq!(h.pixel(), [10, 20, 30], "the starting shader is live");
        h
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.join("shaders").join(name)
    }

    /// A surface pixel of the current frame.
    fn pixel(&self) -> Rgb {
        let img = self.o.color(&self.scene).unwrap();
        let p = img.get_pixel(200, 300);
        [p[0], p[1], p[2]]
    }

    /// Handles watcher batches (as the window's event loop does) for up to `wait`.
    fn pump(&mut self, wait: Duration) {
        let end = Instant::now() + wait;
        while let Some(left) = end.checked_duration_since(Instant::now()) {
            match self.rx.recv_timeout(left) {
                Ok(batch) => {
                    let gpu = &self.o.headless.gpu;
                    self.live.on_batch(
                        &batch,
                        gpu,
                        (&mut self.o.builder, &mut self.o.renderer),
                        &mut self.ws,
                    );
                    // As the window does after a reload (app/reload.rs).
                    assert!(self.live.follow(&mut self.watcher).is_empty());
                    self.batches += 1;
                }
                Err(_) => break,
            }
        }
    }

    fn wait_until(&mut self, what: &str, done: impl Fn(&Harness) -> bool) {
        let end = Instant::now() + Duration::from_secs(5);
        while !done(self) {
            assert!(Instant::now() < end, "timed out waiting for {what}");
            self.pump(Duration::from_millis(20));
        }
    }

    fn wait_for(&mut self, c: Rgb) {
        self.wait_until(&format!("colour {c:?}"), |h| h.pixel() == c);
    }

    /// The final content is live and stays live, with no error showing.
    fn assert_live(&mut self, c: Rgb) {
        self.wait_for(c);
        self.pump(Duration::from_millis(100));
        assert_eq!(self.pixel(), c, "still live after the dust settles");
        assert!(
            self.live.status.shader_errors.is_empty(),
            "{:?}",
            self.live.status.shader_errors
        );
        let on_disk = Sources::assemble(&self.ws, Kind::Surface).unwrap().hash;
        assert_eq!(
            self.o.renderer.program_hash(Kind::Surface),
            on_disk,
            "the live program is the file's content"
        );
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn rename(a: &Path, b: &Path) {
    std::fs::rename(a, b).unwrap();
}

fn with_suffix(p: &Path, suffix: &str) -> PathBuf {
    PathBuf::from(format!("{}{suffix}", p.display()))
}

#[test]
fn every_editor_save_style_goes_live() {
    let mut h = Harness::new("styles");
    let target = h.path("surface.frag");
    type Save = fn(&Path, &str);
    let styles: [(&str, Save); 6] = [
        ("vim: rename away, write new", |t, text| {
            std::fs::write(t.with_file_name("4913"), "").unwrap();
            std::fs::remove_file(t.with_file_name("4913")).unwrap();
            rename(t, &with_suffix(t, "~"));
            std::fs::write(t, text).unwrap();
            std::fs::remove_file(with_suffix(t, "~")).unwrap();
        }),
        ("JetBrains safe-write", |t, text| {
            let tmp = with_suffix(t, "___jb_tmp___");
            let old = with_suffix(t, "___jb_old___");
            std::fs::write(&tmp, text).unwrap();
            rename(t, &old);
            rename(&tmp, t);
            std::fs::remove_file(old).unwrap();
        }),
        ("VS Code: truncate, then write in chunks", |t, text| {
            use std::io::Write;
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .truncate(true)
                .open(t)
                .unwrap();
            let (a, b) = text.split_at(text.len() / 2);
            f.write_all(a.as_bytes()).unwrap();
            f.flush().unwrap();
            std::thread::sleep(Duration::from_millis(2));
            f.write_all(b.as_bytes()).unwrap();
        }),
        ("in-place truncate and write", |t, text| {
            std::fs::write(t, text).unwrap()
        }),
        ("temp file renamed over", |t, text| {
            let tmp = t.with_file_name(".surface.frag.tmp4242");
            std::fs::write(&tmp, text).unwrap();
            rename(&tmp, t);
        }),
        ("delete, then recreate", |t, text| {
            std::fs::remove_file(t).unwrap();
            std::thread::sleep(Duration::from_millis(60));
            std::fs::write(t, text).unwrap();
        }),
    ];
    for (i, (name, save)) in styles.iter().enumerate() {
        let c = [40 + 30 * i as u8, 100, 200 - 20 * i as u8];
        eprintln!("save style: {name}");
        save(&target, &frag(c));
        h.assert_live(c);
    }
}

#[test]
fn a_burst_of_saves_ends_with_the_last_and_compiles_once_a_batch_at_most() {
    let mut h = Harness::new("burst");
    let target = h.path("surface.frag");
    let (before, batches_before) = (h.live.status.compiles, h.batches);
    let writer = std::thread::spawn(move || {
        for i in 0..100u8 {
            std::fs::write(&target, frag([i, 2 * i, 255 - i])).unwrap();
        }
    });
    while !writer.is_finished() {
        h.pump(Duration::from_millis(5));
    }
    writer.join().unwrap();
    h.assert_live([99, 198, 156]);
    let batches = h.batches - batches_before;
    // However the saves fall into batches, a batch compiles once at most, and the last
    // save wins.
    let compiles = h.live.status.compiles - before;
    assert!(
        (1..=batches).contains(&(compiles as usize)),
        "{compiles} compiles for 100 saves in {batches} batches"
    );
}

#[test]
fn a_broken_save_keeps_the_last_good_frame_until_the_fix() {
    let mut h = Harness::new("broken");
    let target = h.path("surface.frag");
    let broken = frag([200, 0, 0]).replace("fragColor = vec4(", "fragColor = vec4(oops + ");
    std::fs::write(&target, &broken).unwrap();
    h.wait_until("the error", |h| !h.live.status.shader_errors.is_empty());
    assert_eq!(
        h.pixel(),
        [10, 20, 30],
        "the last good program stays on screen"
    );
    let errors = h.live.status.shader_errors.join("\n");
    // Exact line and column: `oops` is on line 5 of the file, at column 22.
    let expected = format!(
        "{}:5:22: error: `oops' undeclared",
        relief::paths::shown(&target)
    );
    assert!(
        errors.contains(&expected) && errors.contains("oops"),
        "{expected} in {errors}"
    );
    std::fs::write(&target, frag([0, 200, 0])).unwrap();
    h.assert_live([0, 200, 0]);
}

#[test]
fn a_broken_include_is_reported_in_the_include() {
    let mut h = Harness::new("include");
    let tint = h.path("tint.glsl");
    std::fs::write(
        &tint,
        TINT.replace("return vec3(1.0);", "return vec3(1.0) * nope;"),
    )
    .unwrap();
    h.wait_until("the error", |h| !h.live.status.shader_errors.is_empty());
    assert_eq!(h.pixel(), [10, 20, 30]);
    let errors = h.live.status.shader_errors.join("\n");
    // Through the include: line 3 of tint.glsl, where `nope` starts at column 24.
    let expected = format!(
        "{}:3:24: error: `nope' undeclared",
        relief::paths::shown(&tint)
    );
    assert!(errors.contains(&expected), "{expected} in {errors}");
    std::fs::write(&tint, TINT.replace("vec3(1.0);", "vec3(0.5);")).unwrap();
    // 10, 20, 30 halved, rounded by the framebuffer.
    h.assert_live([5, 10, 15]);
}

#[test]
fn a_missing_include_names_the_line_that_includes_it() {
    let mut h = Harness::new("missing-include");
    let target = h.path("surface.frag");
    std::fs::write(&target, frag([1, 2, 3]).replace("tint.glsl", "tnit.glsl")).unwrap();
    h.wait_until("the error", |h| !h.live.status.shader_errors.is_empty());
    let errors = h.live.status.shader_errors.join("\n");
    let expected = format!(
        "{}:2:1: error: cannot include \"tnit.glsl\"",
        relief::paths::shown(&target)
    );
    assert!(errors.contains(&expected), "{expected} in {errors}");
    assert_eq!(h.pixel(), [10, 20, 30]);
    std::fs::write(&target, frag([1, 2, 3])).unwrap();
    h.assert_live([1, 2, 3]);
}

#[test]
fn an_include_from_a_folder_made_after_start_up_goes_live() {
    let mut h = Harness::new("later-folder");
    let target = h.path("surface.frag");
    // The shader includes lib/tint.glsl before lib/ exists: an error, and nothing to watch yet.
    std::fs::write(
        &target,
        frag([40, 80, 120]).replace("tint.glsl", "lib/tint.glsl"),
    )
    .unwrap();
    h.wait_until("the error", |h| !h.live.status.shader_errors.is_empty());
    assert_eq!(h.pixel(), [10, 20, 30], "the last good frame stays");
    // Making the folder and then the file, as an editor's "save as" does, is seen.
    std::fs::create_dir(h.path("lib")).unwrap();
    std::fs::write(h.path("lib/tint.glsl"), TINT).unwrap();
    h.assert_live([40, 80, 120]);
    // And later saves of the file in the new folder go live too.
    std::fs::write(
        h.path("lib/tint.glsl"),
        TINT.replace("vec3(1.0);", "vec3(0.5);"),
    )
    .unwrap();
    h.assert_live([20, 40, 60]);
}

#[test]
fn files_a_reload_does_not_read_make_no_batch() {
    let mut h = Harness::new("unread");
    let scripts = h.ws.script_dir().expect("relief init makes scripts/");
    let before = h.batches;
    // Notes and logs in a watched folder (only scripts/*.rhai is read from there), written
    // the way a recording or a log is: again and again.
    for i in 0..20 {
        std::fs::write(scripts.join("notes.txt"), format!("line {i}\n")).unwrap();
        h.pump(Duration::from_millis(10));
    }
    h.pump(Duration::from_millis(200));
    assert_eq!(h.batches, before, "a file no reload reads made a batch");
    std::fs::write(h.path("surface.frag"), frag([40, 50, 60])).unwrap();
    h.assert_live([40, 50, 60]);
}

#[test]
fn an_include_from_another_watched_folder_goes_live_once_included() {
    let mut h = Harness::new("scripts-include");
    let scripts = h.ws.script_dir().expect("relief init makes scripts/");
    let lib = scripts.join("tint.glsl");
    std::fs::write(&lib, TINT.replace("vec3(1.0)", "vec3(0.5)")).unwrap();
    // Not read by any reload yet: no batch.
    h.pump(Duration::from_millis(200));
    assert_eq!(h.pixel(), [10, 20, 30]);
    std::fs::write(
        h.path("surface.frag"),
        frag([40, 80, 120]).replace("\"tint.glsl\"", "\"../scripts/tint.glsl\""),
    )
    .unwrap();
    h.wait_for([20, 40, 60]);
    // From now on scripts/tint.glsl is read by a reload: a save of it goes live.
    std::fs::write(&lib, TINT.replace("vec3(1.0)", "vec3(0.25)")).unwrap();
    h.wait_for([10, 20, 30]);
}

#[test]
fn an_include_from_a_folder_outside_shaders_made_later_goes_live() {
    let mut h = Harness::new("outside-include");
    let common = h.dir.join("common");
    std::fs::create_dir(&common).unwrap();
    let lib = common.join("tint.glsl");
    std::fs::write(&lib, TINT.replace("vec3(1.0)", "vec3(0.5)")).unwrap();
    std::fs::write(
        h.path("surface.frag"),
        frag([40, 80, 120]).replace("\"tint.glsl\"", "\"../common/tint.glsl\""),
    )
    .unwrap();
    h.wait_for([20, 40, 60]);
    // common/ is watched from that reload on: a save there goes live by itself.
    std::fs::write(&lib, TINT.replace("vec3(1.0)", "vec3(0.25)")).unwrap();
    h.wait_for([10, 20, 30]);
}
