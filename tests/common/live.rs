//! A live-reload rig for the reload and soak tests: a workspace, a headless renderer on its
//! shaders, the real watcher feeding a channel, and a square scene.

use relief::capture::Offscreen;
use relief::live::Live;
use relief::scene::{Command, Scene};
use relief::watch::{Batch, Debounce, Watcher};
use relief::workspace::Workspace;
use std::path::Path;
use std::sync::mpsc;

pub struct Rig {
    pub ws: Workspace,
    pub o: Offscreen,
    pub live: Live,
    pub rx: mpsc::Receiver<Batch>,
    pub scene: Scene,
    pub watcher: Watcher,
}

/// Starts on the workspace in `dir` (its files already written), with a `size`² scene,
/// the watcher debounced as the window's is.
#[allow(dead_code)]
pub fn start(dir: &Path, size: u32) -> Rig {
    start_timed(dir, size, Debounce::EDITOR)
}

/// [`start`] with the watcher debounced with `debounce`.
pub fn start_timed(dir: &Path, size: u32, debounce: Debounce) -> Rig {
    let mut ws = Workspace::open(dir).unwrap();
    ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (images, bad) = ws.load_textures();
    assert!(bad.is_empty());
    // The window's programs, linked up front and at each reload as the window links them.
    let window = relief::render::Kind::WINDOW;
    let headless = relief::gpu::headless::Headless::new().unwrap_or_else(|e| panic!("{e}"));
    let (o, _) = Offscreen::on(headless, &ws, &images, &window)
        .unwrap_or_else(|e| panic!("no headless GL: {e}"));
    let live = Live::new(&ws, &o.renderer).linking_now(&window);
    let (tx, rx) = mpsc::channel();
    let watcher = live
        .watch(debounce, move |b| {
            let _ = tx.send(b);
        })
        .unwrap();
    let mut scene = Scene::default();
    scene.apply(Command::Resize {
        width: size,
        height: size,
    });
    scene.apply(Command::TextureCount(o.renderer.texture_count()));
    Rig {
        ws,
        o,
        live,
        rx,
        scene,
        watcher,
    }
}
