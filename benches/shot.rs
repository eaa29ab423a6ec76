//! `relief shot` against two bare processes, side by side in one run:
//! `cargo bench --bench shot --features bench`. docs/performance.md.
//!
//! Both floors are this bench's own binary, each making the same headless EGL context as
//! relief (relief::gpu::headless) and writing the PNG with relief's encoder:
//! - `--bare-frame OUT` draws relief's default frame with bare GL calls (the render bench's
//!   baseline, src/gpu/bench/baseline.rs: the same assembled shaders, uniforms and geometry, the
//!   scripts loaded as relief loads them), so what it saves is relief's own structure; the
//!   two PNGs must be the same picture;
//! - `--bare OUT` is the least a tessellated screenshot takes: four small stages
//!   (benches/shot/), one patch at level 40 at 900×600, one draw (src/gpu/bench/prototype.rs).
//!
//! All three end alike, with `exit_now` (src/process.rs) and their context alive.
//! All three are timed from spawn to exit, alternating in rounds so that a busy moment hits
//! them alike; prints medians and ratios. RELIEF_BENCH_ROUNDS sets the rounds (default 20).

// Ends as `relief` does (the binary's process policy, one file for both).
#[allow(unsafe_code, dead_code)]
#[path = "../src/process.rs"]
mod process;

mod baseline;

use relief::gpu::bench::baseline::Baseline;
use relief::gpu::bench::prototype;
use relief::gpu::headless::Headless;
use relief::gpu::{Framebuffer, PixelFormat, Stage, Target};
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const SIZE: (u32, u32) = (900, 600);

/// The bare process: context, program, draw, read back, PNG.
fn bare(out: &Path) -> Result<(), String> {
    let headless = Headless::new().map_err(|e| e.to_string())?;
    let sources = [
        (Stage::Vertex, include_str!("shot/quad.vert")),
        (Stage::TessControl, include_str!("shot/quad.tesc")),
        (Stage::TessEval, include_str!("shot/quad.tese")),
        (Stage::Fragment, include_str!("shot/quad.frag")),
    ]
    .map(|(stage, text)| (stage, text.to_string()));
    let image = prototype::frame(&headless.gpu, &sources, SIZE).map_err(|e| e.to_string())?;
    relief::capture::write_png(&image, out).map_err(|e| e.to_string())?;
    // Ends as `relief shot` does: the process goes with its context (main: exit_now).
    std::mem::forget(headless);
    Ok(())
}

/// The bare process drawing relief's default frame.
fn bare_frame(out: &Path) -> Result<(), String> {
    let headless = Headless::new().map_err(|e| e.to_string())?;
    let gpu = &headless.gpu;
    let mut ws = Workspace::open(env!("CARGO_MANIFEST_DIR")).map_err(|e| e.to_string())?;
    let set = ws.load_scripts().map_err(|e| e.to_string())?;
    let scene = set.scene(SIZE.0, SIZE.1, 0);
    let setup = baseline::setup(&ws, &scene)?;
    let bare = Baseline::new(gpu, &setup).map_err(|e| e.to_string())?;
    let fb =
        Framebuffer::new(gpu, SIZE.0, SIZE.1, PixelFormat::Rgba8).map_err(|e| e.to_string())?;
    bare.draw(gpu, &Target::Offscreen(&fb));
    relief::capture::write_png(&fb.read_rgba8(), out).map_err(|e| e.to_string())?;
    std::mem::forget((bare, fb, headless));
    Ok(())
}

fn run(cmd: &mut Command, out: &Path) -> Duration {
    let _ = std::fs::remove_file(out);
    let t = Instant::now();
    let status = cmd.status().expect("spawn");
    let wall = t.elapsed();
    assert!(status.success() && out.exists(), "{cmd:?} failed");
    wall
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    for (flag, child) in [
        ("--bare", bare as fn(&Path) -> Result<(), String>),
        ("--bare-frame", bare_frame),
    ] {
        if let Some(i) = args.iter().position(|a| a == flag) {
            let out = args.get(i + 1).expect("OUT");
            if let Err(e) = child(Path::new(out)) {
                eprintln!("shot {flag}: {e}");
                std::process::exit(1);
            }
            process::exit_now(0);
        }
    }
    let rounds: usize = std::env::var("RELIEF_BENCH_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = std::env::temp_dir().join(format!("relief-bench-shot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let me = std::env::current_exe().expect("own path");
    let png = |name: &str| -> PathBuf { dir.join(name) };
    let command = |which: usize| -> (Command, PathBuf) {
        let (mut c, out) = match which {
            0 => {
                let mut c = Command::new(env!("CARGO_BIN_EXE_relief"));
                c.args(["shot", "-o"]);
                (c, png("relief.png"))
            }
            1 => {
                let mut c = Command::new(&me);
                c.arg("--bare-frame");
                (c, png("frame.png"))
            }
            _ => {
                let mut c = Command::new(&me);
                c.arg("--bare");
                (c, png("bare.png"))
            }
        };
        c.arg(&out).current_dir(root);
        (c, out)
    };
    // Warm the shader caches and the page cache of both binaries.
    for _ in 0..3 {
        for which in 0..3 {
            let (mut c, out) = command(which);
            run(&mut c, &out);
        }
    }
    let mut walls: [Vec<Duration>; 3] = Default::default();
    for round in 0..rounds {
        for k in 0..3 {
            let which = (round + k) % 3;
            let (mut c, out) = command(which);
            walls[which].push(run(&mut c, &out));
        }
    }
    // The bare frame must be relief's picture, or its ratio prices something else.
    let a = image::open(png("relief.png"))
        .expect("relief's PNG")
        .to_rgba8();
    let b = image::open(png("frame.png"))
        .expect("the bare frame's PNG")
        .to_rgba8();
    let differ = a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        a.dimensions() == b.dimensions() && differ == 0,
        "the bare frame is not relief's picture ({differ} pixels differ)"
    );
    let [o, f, b] = walls.map(median);
    println!("spawn to exit, 900x600, median of {rounds} alternated rounds:");
    println!("  relief shot, default scene:                  {o:.1} ms");
    println!(
        "  bare GL, the same frame (0 pixels differ):   {f:.1} ms   relief / it: {:.2}",
        o / f
    );
    println!(
        "  bare EGL + tessellation, one small program:  {b:.1} ms   relief / it: {:.2}",
        o / b
    );
}
