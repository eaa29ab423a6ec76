//! The soak rig: a workspace, the real watcher, `Live` and the renderer, and the GL object
//! counts, relief's and the driver's.

use super::*;

/// GL objects as relief counts them and as the driver reports them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Objects {
    pub(crate) programs: usize,
    pub(crate) shaders: usize,
    pub(crate) textures: usize,
    pub(crate) driver_programs: usize,
    pub(crate) driver_shaders: usize,
    pub(crate) driver_textures: usize,
}

pub(crate) struct Harness {
    pub(crate) dir: PathBuf,
    pub(crate) ws: Workspace,
    pub(crate) o: Offscreen,
    pub(crate) live: Live,
    pub(crate) rx: mpsc::Receiver<Batch>,
    pub(crate) scene: Scene,
    /// Per batch: first event → batch received (the debounce), and `on_batch` (reads,
    /// compiles, links, uploads); per frame: draw and readback.
    pub(crate) debounce: Vec<Duration>,
    pub(crate) handle: Vec<Duration>,
    pub(crate) frames: std::cell::RefCell<Vec<Duration>>,
    pub(crate) _watcher: Watcher,
}

impl Harness {
    pub(crate) fn new(cycles: usize) -> Harness {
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
        } = common::live::start_timed(&dir, SIZE, Debounce::NO_RAPID_FIRE);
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

    pub(crate) fn pixel(&self) -> Rgb {
        let t = Instant::now();
        let img = self.o.color(&self.scene).unwrap();
        self.frames.borrow_mut().push(t.elapsed());
        let p = img.get_pixel(PIXEL.0, PIXEL.1);
        [p[0], p[1], p[2]]
    }

    /// Handles watcher batches, as the window's event loop does, until `done` says the save
    /// has been handled. Returns how many batches that took.
    pub(crate) fn handle_until(
        &mut self,
        what: &str,
        done: impl Fn(&Outcome, &Live) -> bool,
    ) -> usize {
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
            let outcome = self.live.on_batch(
                &batch,
                gpu,
                (&mut self.o.builder, &mut self.o.renderer),
                &mut self.ws,
            );
            self.handle.push(received.elapsed());
            if done(&outcome, &self.live) {
                return batches;
            }
        }
    }

    pub(crate) fn objects(&self) -> Objects {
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

    pub(crate) fn surface_hash_on_disk(&self) -> u64 {
        Sources::assemble(&self.ws, Kind::Surface).unwrap().hash
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
