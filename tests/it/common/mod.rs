//! Shared helpers: headless rendering (here), the reload rig (live.rs), the window harness
//! (x11.rs, and stderr.rs for what relief logs) and an Xvfb of a test's own (xvfb.rs).
//! tests/soak/ and tests/contexts.rs include some of them by path; whatever a suite does not
//! call is dead code there.
#![allow(dead_code)]

pub mod live;
pub mod stderr;
pub mod x11;
pub mod xvfb;

use image::{Rgba32FImage, RgbaImage};
use relief::capture::Offscreen;
use relief::render::Output;
use relief::scene::{Command, Key, Scene};
use relief::workspace::Workspace;

/// A headless context with the repo's shaders. Fails loudly (never skips) without GL.
pub fn offscreen() -> Offscreen {
    let mut ws = Workspace::open(env!("CARGO_MANIFEST_DIR")).expect("the repo is a workspace");
    ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (images, bad) = ws.load_textures();
    assert!(bad.is_empty(), "the repo's textures decode: {bad:?}");
    let (o, refused) = Offscreen::new(&ws, &images).unwrap_or_else(|e| {
        panic!(
            "cannot create a headless OpenGL 4.1 context: {e}\n\
             install Mesa's EGL and GL drivers: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri"
        )
    });
    assert!(refused.is_empty(), "{refused:?}");
    o
}

/// An empty `name` folder under the test binary's scratch space, in `group` (what was there
/// from an earlier run is removed).
pub fn fresh(group: &str, name: &str) -> std::path::PathBuf {
    let d = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The default scene at `w`×`h` after `keys` and `sets`.
pub fn scene(w: u32, h: u32, keys: &str, sets: &[&str]) -> Scene {
    let mut s = Scene::default();
    s.apply(Command::Resize {
        width: w,
        height: h,
    });
    // The repo ships nine textures (tests/it/textures.rs checks it).
    s.apply(Command::TextureCount(9));
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    s.configure(&sets, keys, None).expect("valid test input");
    s
}

pub fn press(s: &mut Scene, keys: &str) {
    for k in Key::parse_sequence(keys).unwrap() {
        s.apply(Command::Key(k));
    }
}

pub fn color(o: &Offscreen, s: &Scene) -> RgbaImage {
    o.color(s).expect("render")
}

pub fn floats(o: &Offscreen, s: &Scene, output: Output) -> Rgba32FImage {
    o.floats(s, output).expect("render")
}

/// The background colour, as the renderer clears it.
pub fn is_background(p: &image::Rgba<u8>) -> bool {
    p[0] == 51 && p[1] == 51 && p[2] == 51
}

/// The tp6 starter (`relief init --lab tp6 DIR`) written into `dir`.
pub fn init_starter(dir: &std::path::Path) {
    let lab = relief::lab::folder::built_in("tp6").unwrap().unwrap();
    let files = lab.starter_files().into_iter();
    let files = files.map(|(p, b)| (p, std::borrow::Cow::Owned(b)));
    relief::workspace::write_files(dir, files).unwrap();
}
