//! Soak: 1,000 reload cycles in one process, through the real notify watcher, [`Live`] and the
//! real renderer, as the window runs them. Shader saves alternate good and broken (compile,
//! preprocessor and link errors in turn); every 10th cycle saves a script instead (good and
//! broken in turn) and every 50th a texture. Asserted:
//!
//! - every good save goes live: the frame shows that save's own colour (each good save paints
//!   a distinct one), the live program is the file's content and no error shows;
//! - every broken save reports its error at the right place and the last good frame stays;
//! - no GL object leaks: relief's counters of programs, shaders and textures, and the driver's
//!   own answer (`glIsProgram`/`glIsShader`/`glIsTexture` over every name relief was given),
//!   are the same at the end as after the first build (and the counters after every cycle);
//! - resident memory at the end is within 10% of what it was after a warm-up of 100 cycles,
//!   and the Rust heap (counted by this test's allocator: relief, Rhai, notify, not the
//!   driver) within 64 KiB of it.
//!
//! `cargo test --test soak -- --nocapture` prints the timings, memory and object counts.
//! `RELIEF_SOAK_CYCLES=N` runs another number of cycles (for a quick look; CI runs 1,000).

mod common;

use relief::capture::Offscreen;
use relief::gpu::{program, texture};
use relief::live::{Live, Outcome};
use relief::render::{Kind, Refresh, Sources};
use relief::scene::Scene;
use relief::textures::shown;
use relief::watch::{Batch, Watcher};
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::mpsc;
use std::time::{Duration, Instant};

type Rgb = [u8; 3];

/// Counts the bytes live on the Rust heap (relief, Rhai, notify; not the driver's C heap), so
/// the report can tell a growth of VmRSS in relief from one in Mesa.
struct Counting;

static RUST_HEAP: std::sync::atomic::AtomicIsize = std::sync::atomic::AtomicIsize::new(0);

// SAFETY: forwards every call to the system allocator unchanged; only counts sizes.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        RUST_HEAP.fetch_add(layout.size() as isize, Ordering::Relaxed);
        std::alloc::System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        RUST_HEAP.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        std::alloc::System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, size: usize) -> *mut u8 {
        RUST_HEAP.fetch_add(size as isize - layout.size() as isize, Ordering::Relaxed);
        std::alloc::System.realloc(ptr, layout, size)
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn rust_heap_kib() -> isize {
    RUST_HEAP.load(Ordering::Relaxed) / 1024
}

const CYCLES: usize = 1000;
/// The cycle after which resident memory is taken as the warm reference.
const WARM_UP: usize = 100;
/// A frame this small is enough for one pixel and keeps each cycle's draw cheap.
const SIZE: u32 = 64;
/// The surface pixel checked (the default camera looks at the saddle there).
const PIXEL: (u32, u32) = (32, 48);
/// How much the Rust heap may grow between the warm-up and the end (it holds the scene, the
/// scripts and the watcher's state, which do not grow with the number of reloads).
const HEAP_GROWTH_KIB: isize = 64;
/// How long one save may take to be delivered and handled before the test fails.
const TIMEOUT: Duration = Duration::from_secs(10);

/// A good fragment shader: the surface in one flat colour `c`, through an include.
fn frag(c: Rgb) -> String {
    format!(
        "#version 410 core\n#include \"soak_tint.glsl\"\nout vec4 fragColor;\nvoid main() {{\n    fragColor = vec4(vec3({}, {}, {}) / 255.0 * tint(), 1.0);\n}}\n",
        c[0], c[1], c[2]
    )
}

const TINT: &str = "vec3 tint() {\n    return vec3(1.0);\n}\n";

/// A distinct colour per cycle (distinct from the starting one too).
fn colour(cycle: usize) -> Rgb {
    [(cycle % 256) as u8, 40 + (cycle / 256) as u8 * 50, 201]
}

/// The three ways a shader save breaks, in turn.
#[derive(Clone, Copy, Debug)]
enum Broken {
    /// An undeclared identifier: a compile error at line 5, column 22 of surface.frag.
    Compile,
    /// An include of a file that does not exist: a preprocessor error at line 2.
    Include,
    /// A function declared but never defined: every stage compiles, the link fails.
    Link,
}

fn broken_frag(kind: Broken, c: Rgb) -> String {
    let good = frag(c);
    match kind {
        Broken::Compile => good.replace("fragColor = vec4(", "fragColor = vec4(oops + "),
        Broken::Include => good.replace("soak_tint.glsl", "soak_tnit.glsl"),
        Broken::Link => good
            .replace("out vec4", "vec3 soakUndefined();\nout vec4")
            .replace("* tint()", "* tint() * soakUndefined()"),
    }
}

/// Good script save `k`: one extra surface after the course's six (so the displayed one,
/// and the frame, stay), whose formula, and so the generated GLSL, changes every time.
fn good_script(k: usize) -> String {
    format!("// soak save {k}\nsurface(\"soak\", |x, y| {k}.0 * 0.001 * x * y);\n")
}

/// Broken script saves, in turn: (source, line, col, part of the message).
fn broken_script(k: usize) -> (String, usize, usize, &'static str) {
    match k % 3 {
        0 => (
            format!("// soak save {k}\nsurface(\"soak\", |x, y| {{\n    let s = x;\n    s.len()\n}});\n"),
            4,
            6,
            "can't be translated to GLSL",
        ),
        1 => (
            format!("// soak save {k}\nsurface(\"soak\", |x, y| x +* y);\n"),
            2,
            0,
            "",
        ),
        _ => (
            format!("// soak save {k}\nsurface(\"soak\", |x, y| x);\nthrow \"soak {k}\";\n"),
            3,
            1,
            "error: soak",
        ),
    }
}

/// A 16×16 texture in one colour, PNG-encoded.
fn png(c: Rgb) -> Vec<u8> {
    let img = image::RgbImage::from_pixel(16, 16, image::Rgb(c));
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
    bytes.into_inner()
}

/// How a file is saved: in place, or written beside the workspace and renamed over (the
/// two families of editor saves; tests/reload.rs covers each editor's exact steps).
fn save(dir: &Path, target: &Path, bytes: &[u8], cycle: usize) {
    if cycle % 2 == 0 {
        std::fs::write(target, bytes).unwrap();
    } else {
        let tmp = dir.join(".soak-save.tmp");
        std::fs::write(&tmp, bytes).unwrap();
        std::fs::rename(&tmp, target).unwrap();
    }
}

/// VmRSS of this process, in KiB.
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

/// GL objects as relief counts them and as the driver reports them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Objects {
    programs: usize,
    shaders: usize,
    textures: usize,
    driver_programs: usize,
    driver_shaders: usize,
    driver_textures: usize,
}

struct Harness {
    dir: PathBuf,
    ws: Workspace,
    o: Offscreen,
    live: Live,
    rx: mpsc::Receiver<Batch>,
    scene: Scene,
    /// Per batch: first event → batch received (the debounce), and `on_batch` (reads,
    /// compiles, links, uploads); per frame: draw and readback.
    debounce: Vec<Duration>,
    handle: Vec<Duration>,
    frames: std::cell::RefCell<Vec<Duration>>,
    _watcher: Watcher,
}

impl Harness {
    fn new(cycles: usize) -> Harness {
        let dir = std::env::temp_dir().join(format!("relief-soak-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        Workspace::init(&dir).unwrap();
        std::fs::write(dir.join("shaders/soak_tint.glsl"), TINT).unwrap();
        std::fs::write(dir.join("shaders/surface.frag"), frag([10, 20, 30])).unwrap();
        let common::live::Rig {
            ws,
            o,
            live,
            rx,
            scene,
            watcher,
        } = common::live::start(&dir, SIZE);
        let h = Harness {
            dir,
            ws,
            o,
            live,
            rx,
            scene,
            // Room for every cycle up front: the Rust heap then holds only what relief holds.
            debounce: Vec::with_capacity(2 * cycles),
            handle: Vec::with_capacity(2 * cycles),
            frames: std::cell::RefCell::new(Vec::with_capacity(2 * cycles)),
            _watcher: watcher,
        };
        assert_eq!(h.pixel(), [10, 20, 30], "the starting shader is live");
        h
    }

    fn pixel(&self) -> Rgb {
        let t = Instant::now();
        let img = self.o.color(&self.scene).unwrap();
        self.frames.borrow_mut().push(t.elapsed());
        let p = img.get_pixel(PIXEL.0, PIXEL.1);
        [p[0], p[1], p[2]]
    }

    /// Handles watcher batches, as the window's event loop does, until `done` says the save
    /// has been handled. Returns how many batches that took.
    fn handle_until(&mut self, what: &str, done: impl Fn(&Outcome, &Live) -> bool) -> usize {
        let end = Instant::now() + TIMEOUT;
        let mut batches = 0;
        loop {
            let left = end
                .checked_duration_since(Instant::now())
                .unwrap_or_else(|| {
                    panic!(
                        "timed out waiting for {what}; status {:?}",
                        self.live.status
                    )
                });
            let Ok(batch) = self.rx.recv_timeout(left) else {
                continue;
            };
            batches += 1;
            let received = Instant::now();
            self.debounce.push(received - batch.first_event);
            let gpu = &self.o.headless.gpu;
            let outcome = self
                .live
                .on_batch(&batch, gpu, &mut self.o.renderer, &mut self.ws);
            self.handle.push(received.elapsed());
            if done(&outcome, &self.live) {
                return batches;
            }
        }
    }

    fn objects(&self) -> Objects {
        let gpu = self.o.gpu();
        let (driver_programs, driver_shaders) = program::driver_counts(gpu);
        Objects {
            programs: program::LIVE_PROGRAMS.load(Ordering::Relaxed),
            shaders: program::LIVE_SHADERS.load(Ordering::Relaxed),
            textures: texture::LIVE_TEXTURES.load(Ordering::Relaxed),
            driver_programs,
            driver_shaders,
            driver_textures: texture::driver_count(gpu),
        }
    }

    fn surface_hash_on_disk(&self) -> u64 {
        Sources::assemble(&self.ws, Kind::Surface).unwrap().hash
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn rebuilt(o: &Outcome) -> bool {
    matches!(o.shaders, Some(Refresh::Rebuilt { .. }))
}

fn percentile(sorted: &[Duration], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i].as_secs_f64() * 1e3
}

#[test]
fn a_thousand_reloads_leak_nothing_and_every_good_save_goes_live() {
    let cycles: usize = std::env::var("RELIEF_SOAK_CYCLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CYCLES);
    let started = Instant::now();
    let mut h = Harness::new(cycles);
    let frag_path = h.dir.join("shaders/surface.frag");
    let script_path = h.dir.join("scripts/zsoak.rhai");
    let texture_path = h.dir.join("textures/01-dome-small.png");
    let texture_count = h.o.renderer.texture_count();

    let start = h.objects();
    eprintln!("soak: objects after the first build: {start:?}");
    assert_eq!(
        (start.programs, start.shaders),
        (Kind::ALL.len(), 0),
        "one program per kind, no shader left behind"
    );
    assert_eq!(
        (
            start.driver_programs,
            start.driver_shaders,
            start.driver_textures
        ),
        (start.programs, start.shaders, start.textures),
        "the driver agrees with relief's counters"
    );

    let mut last_good = [10, 20, 30];
    let mut live_hash = h.o.renderer.program_hash(Kind::Surface);
    let mut latencies: Vec<Duration> = Vec::with_capacity(cycles);
    let mut extra_batches = 0;
    let (mut good, mut broken, mut scripts, mut textures) = (0, 0, 0, 0);
    let mut warm_rss = None;
    // Whether the last script and texture saves were broken (with 1,000 cycles the last of
    // each is good; fewer may end on a broken one).
    let (mut script_broken, mut texture_broken) = (false, false);
    let warm_up = WARM_UP.min(cycles / 2);

    for cycle in 0..cycles {
        let saved = Instant::now();
        let batches;
        if cycle % 10 == 9 {
            // A script save: a good one changes the extra surface (a rebuild, same frame), a
            // broken one is reported and changes nothing.
            let k = cycle / 10;
            scripts += 1;
            script_broken = k % 2 == 0;
            if !script_broken {
                save(&h.dir, &script_path, good_script(k).as_bytes(), cycle);
                batches =
                    h.handle_until("the good script", |o, _| o.surfaces.is_some() && rebuilt(o));
                let names = h.ws.scripts().unwrap().names.clone();
                assert_eq!(names.last().map(String::as_str), Some("soak"), "{names:?}");
                assert!(h.live.status.script_errors.is_empty());
                let on_disk = h.surface_hash_on_disk();
                assert_ne!(
                    on_disk, live_hash,
                    "cycle {cycle}: the script changed the GLSL"
                );
                assert_eq!(h.o.renderer.program_hash(Kind::Surface), on_disk);
                live_hash = on_disk;
                latencies.push(saved.elapsed());
            } else {
                let (source, line, col, message) = broken_script(k);
                save(&h.dir, &script_path, source.as_bytes(), cycle);
                batches = h.handle_until("the script error", |o, live| {
                    o.surfaces.is_none() && !live.status.script_errors.is_empty()
                });
                let error = h.live.status.script_errors.join("\n");
                let at = format!("{}:{line}:", shown(&script_path));
                assert!(
                    error.starts_with(&at) && error.contains(message),
                    "cycle {cycle}: {at}…{message} in {error}"
                );
                if col > 0 {
                    assert!(error.starts_with(&format!("{at}{col}: error: ")), "{error}");
                }
                assert_eq!(h.o.renderer.program_hash(Kind::Surface), live_hash);
            }
        } else if cycle % 50 == 24 {
            // A texture save: a good one replaces the texture, a broken one keeps it.
            let k = cycle / 50;
            textures += 1;
            texture_broken = k % 2 == 0;
            if !texture_broken {
                save(&h.dir, &texture_path, &png(colour(cycle)), cycle);
                batches = h.handle_until("the new texture", |o, live| {
                    o.textures_changed && live.status.texture_errors.is_empty()
                });
            } else {
                save(&h.dir, &texture_path, b"\x89PNG but not really", cycle);
                batches = h.handle_until("the texture error", |_, live| {
                    !live.status.texture_errors.is_empty()
                });
                let errors = h.live.status.texture_errors.join("\n");
                assert!(
                    errors.contains("01-dome-small.png")
                        && errors.contains("previous version stays"),
                    "{errors}"
                );
            }
            assert_eq!(h.o.renderer.texture_count(), texture_count);
        } else if cycle % 2 == 0 {
            // A good shader save goes live, in its own colour.
            let c = colour(cycle);
            good += 1;
            save(&h.dir, &frag_path, frag(c).as_bytes(), cycle);
            batches = h.handle_until("the good shader", |o, _| rebuilt(o));
            let shown_pixel = h.pixel();
            latencies.push(saved.elapsed());
            assert_eq!(shown_pixel, c, "cycle {cycle}: the good save is on screen");
            assert!(
                h.live.status.shader_errors.is_empty(),
                "{:?}",
                h.live.status.shader_errors
            );
            live_hash = h.surface_hash_on_disk();
            assert_eq!(h.o.renderer.program_hash(Kind::Surface), live_hash);
            last_good = c;
        } else {
            // A broken shader save is reported where it is; the last good frame stays.
            let kind = [Broken::Compile, Broken::Include, Broken::Link][(cycle / 2) % 3];
            broken += 1;
            save(
                &h.dir,
                &frag_path,
                broken_frag(kind, colour(cycle)).as_bytes(),
                cycle,
            );
            batches = h.handle_until("the shader error", |o, _| {
                assert!(
                    !rebuilt(o),
                    "cycle {cycle}: the broken save ({kind:?}) built"
                );
                o.shaders_failed
            });
            let errors = h.live.status.shader_errors.join("\n");
            let file = shown(&frag_path);
            let expected = match kind {
                Broken::Compile => format!("{file}:5:22: error: `oops' undeclared"),
                Broken::Include => format!("{file}:2:1: error: cannot include \"soak_tnit.glsl\""),
                Broken::Link => "error: link: ".to_string(),
            };
            assert!(
                errors.contains(&expected),
                "cycle {cycle} ({kind:?}): {expected} in {errors}"
            );
            if let Broken::Link = kind {
                assert!(errors.contains("soakUndefined"), "{errors}");
            }
            assert_eq!(
                h.pixel(),
                last_good,
                "cycle {cycle}: the last good frame stays"
            );
            assert_eq!(h.o.renderer.program_hash(Kind::Surface), live_hash);
        }
        extra_batches += batches - 1;
        // Between builds relief owns exactly the live programs and no shader.
        let now = h.objects();
        assert_eq!(
            (now.programs, now.shaders, now.textures),
            (start.programs, start.shaders, start.textures),
            "cycle {cycle}: relief's GL object counters"
        );
        if cycle + 1 == warm_up {
            warm_rss = Some((rss_kib(), rust_heap_kib()));
        }
        if (cycle + 1) % 100 == 0 {
            eprintln!(
                "soak: {} cycles, {:.1} s, VmRSS {} KiB (Rust heap {} KiB), {now:?}",
                cycle + 1,
                started.elapsed().as_secs_f64(),
                rss_kib(),
                rust_heap_kib()
            );
            assert_eq!(now, start, "cycle {cycle}: GL objects (relief and driver)");
        }
    }

    // The last good saves are live, and only a broken last save is still reported.
    assert_eq!(h.pixel(), last_good);
    let status = &h.live.status;
    assert!(
        status.shader_errors.is_empty()
            && status.script_errors.is_empty() != script_broken
            && status.texture_errors.is_empty() != texture_broken,
        "{status:?}"
    );
    let end = h.objects();
    let (end_rss, end_heap) = (rss_kib(), rust_heap_kib());
    let (warm_rss, warm_heap) = warm_rss.expect("a warm-up");
    latencies.sort();
    eprintln!(
        "soak: {cycles} cycles ({good} good and {broken} broken shader saves, {scripts} script \
         saves, {textures} texture saves) in {:.1} s; {extra_batches} extra batches",
        started.elapsed().as_secs_f64()
    );
    eprintln!(
        "soak: good save -> live: median {:.1} ms, p95 {:.1} ms, max {:.1} ms",
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.95),
        percentile(&latencies, 1.0)
    );
    for (what, mut d) in [
        ("debounce (first event -> batch)", h.debounce.clone()),
        ("on_batch (read, compile, link, upload)", h.handle.clone()),
        ("frame (draw + readback)", h.frames.borrow().clone()),
    ] {
        d.sort();
        eprintln!(
            "soak:   {what}: median {:.1} ms, p95 {:.1} ms, total {:.1} s",
            percentile(&d, 0.5),
            percentile(&d, 0.95),
            d.iter().sum::<Duration>().as_secs_f64()
        );
    }
    eprintln!(
        "soak: VmRSS after {warm_up} cycles {warm_rss} KiB, at the end {end_rss} KiB ({:+.1}%); \
         of which the Rust heap {warm_heap} KiB, then {end_heap} KiB",
        (end_rss as f64 / warm_rss as f64 - 1.0) * 100.0
    );
    eprintln!("soak: objects at the start {start:?}");
    eprintln!("soak: objects at the end   {end:?}");
    assert_eq!(
        end, start,
        "GL objects leaked (relief's counters, then the driver's)"
    );
    assert!(
        end_rss as f64 <= 1.1 * warm_rss as f64,
        "resident memory grew from {warm_rss} KiB to {end_rss} KiB"
    );
    assert!(
        end_heap - warm_heap <= HEAP_GROWTH_KIB,
        "the Rust heap grew from {warm_heap} KiB to {end_heap} KiB"
    );
}
