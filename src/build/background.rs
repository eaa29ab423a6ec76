//! The window's programs built in the background (ARCHITECTURE.md, "Contexts and threads"):
//! a save is compiled, linked and warmed up by one small draw on a worker whose context
//! shares objects with the window's (`gpu::share`), while the window keeps drawing the last
//! good programs. Each program goes live on the first frame after it is ready, the one the
//! next frame draws with first. A newer save supersedes one still building: the worker skips
//! what is left of it and its results are dropped. A worker stuck in a compile that a newer
//! save superseded is abandoned, and a new one takes the newer save.

use crate::gpu::share::{SharedContext, SharedProgram, Worker};
use crate::gpu::{Gpu, GpuError, Program};
use crate::render::{warm_up, BakedFlags, Kind, Output, RenderError, Sources};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A worker still in a superseded compile after this long is abandoned for a new one.
const ABANDON_AFTER: Duration = Duration::from_millis(300);
/// Abandoned workers still in their compiles, at most: each holds a context and whatever
/// memory its compile takes, so beyond this a newer save waits for one of them to end.
const MAX_ABANDONED: usize = 2;

/// What a background build makes: one of the renderer's programs, or a baked variant of the
/// colour surface program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Slot {
    Kind(Kind),
    Baked(BakedFlags),
}

/// One program from the worker, adopted by the window's context.
pub(super) struct Built {
    pub slot: Slot,
    pub sources: Arc<Sources>,
    pub program: Result<Program, RenderError>,
    /// Compile, link and warm-up, on the worker.
    pub ms: f64,
    /// One of the newest save's programs (not a baked variant asked on its own).
    pub for_save: bool,
}

struct Done {
    epoch: u64,
    slot: Slot,
    sources: Arc<Sources>,
    program: Result<SharedProgram, RenderError>,
    ms: f64,
}

/// The programs the newest save rebuilds, kept until they are all back (a new worker is
/// given them again if the old one is abandoned).
struct Request {
    epoch: u64,
    items: Vec<(Slot, Arc<Sources>)>,
    job: Option<u64>,
    /// Set when the request moves to a new worker: the old one, once it is out of its
    /// stuck compile, skips its copy rather than building the same programs again.
    moved: Arc<AtomicBool>,
}

pub(super) struct Background {
    share: Box<dyn Fn() -> Result<SharedContext, GpuError>>,
    wake: Arc<dyn Fn() + Send + Sync>,
    worker: Option<Worker>,
    /// Workers left in a superseded compile, until they end.
    abandoned: Vec<Worker>,
    /// The newest save's number: a job of an older one stops before its next program.
    epoch: Arc<AtomicU64>,
    sent: mpsc::Sender<Done>,
    done: mpsc::Receiver<Done>,
    request: Option<Request>,
    primed: bool,
}

impl Background {
    /// Builds on workers with contexts from `share`; `wake` is called from the worker when
    /// a program is ready (the window then polls).
    pub(super) fn new(
        share: Box<dyn Fn() -> Result<SharedContext, GpuError>>,
        wake: Arc<dyn Fn() + Send + Sync>,
    ) -> Background {
        let (sent, done) = mpsc::channel();
        Background {
            share,
            wake,
            worker: None,
            abandoned: Vec::new(),
            epoch: Arc::new(AtomicU64::new(0)),
            sent,
            done,
            request: None,
            primed: false,
        }
    }

    /// Once: makes the worker, which links and warms up `sources` (the live surface program)
    /// and drops it. A context's first link and draw take several times as long as later
    /// ones (llvmpipe compiles its own code for that context, and the stages' code the
    /// window's context has), which the first save would otherwise wait for.
    pub(super) fn prime(&mut self, sources: &Arc<Sources>) -> Result<(), GpuError> {
        if std::mem::replace(&mut self.primed, true) {
            return Ok(());
        }
        let sources = sources.clone();
        self.worker()?.run(Box::new(move |gpu: &Gpu| {
            let started = Instant::now();
            if let Ok(program) = sources.link(gpu) {
                warm(gpu, &program, Slot::Kind(Kind::Surface));
            }
            log::debug!(
                "build context primed in {:.1} ms",
                started.elapsed().as_secs_f64() * 1e3
            );
        }));
        Ok(())
    }

    /// Builds `items` (in this order) for a new save, superseding any save still building.
    /// A baked variant among them that fails to link does not end the save.
    pub(super) fn request(&mut self, items: Vec<(Slot, Arc<Sources>)>) -> Result<(), GpuError> {
        let epoch = self.epoch.fetch_add(1, Ordering::SeqCst) + 1;
        self.request = Some(Request {
            epoch,
            items,
            job: None,
            moved: Arc::default(),
        });
        self.send()
    }

    /// A baked variant, built after whatever the worker has queued; dropped if a save comes
    /// first.
    pub(super) fn variant(
        &mut self,
        key: BakedFlags,
        sources: Arc<Sources>,
    ) -> Result<(), GpuError> {
        let epoch = self.epoch.load(Ordering::SeqCst);
        let job = self.job(epoch, vec![(Slot::Baked(key), sources)], Arc::default());
        self.worker()?.run(job);
        Ok(())
    }

    /// Whether a save is still building.
    pub(super) fn busy(&self) -> bool {
        self.request.is_some()
    }

    fn worker(&mut self) -> Result<&Worker, GpuError> {
        if let Some(why) = self.worker.as_ref().and_then(Worker::failed) {
            return Err(GpuError::Context(why));
        }
        if self.worker.is_none() {
            self.worker = Some(Worker::start((self.share)()?, "relief-build")?);
        }
        Ok(self.worker.as_ref().expect("a worker was just made"))
    }

    fn send(&mut self) -> Result<(), GpuError> {
        let Some(request) = &self.request else {
            return Ok(());
        };
        let job = self.job(request.epoch, request.items.clone(), request.moved.clone());
        let id = self.worker()?.run(job);
        if let Some(request) = &mut self.request {
            request.job = id;
        }
        Ok(())
    }

    /// The worker's side: link, warm up and hand over each program in turn, unless a newer
    /// save has come meanwhile; the first failure ends the job.
    fn job(
        &self,
        epoch: u64,
        items: Vec<(Slot, Arc<Sources>)>,
        moved: Arc<AtomicBool>,
    ) -> crate::gpu::share::Job {
        let (current, sent, wake) = (self.epoch.clone(), self.sent.clone(), self.wake.clone());
        Box::new(move |gpu: &Gpu| {
            for (slot, sources) in items {
                if current.load(Ordering::SeqCst) != epoch || moved.load(Ordering::SeqCst) {
                    return;
                }
                let started = Instant::now();
                let program = sources.link(gpu).map(|p| {
                    let linked = started.elapsed();
                    warm(gpu, &p, slot);
                    let p = p.share();
                    log::debug!(
                        "{slot:?}: linked in {:.1} ms, warmed up and finished in {:.1} ms",
                        linked.as_secs_f64() * 1e3,
                        (started.elapsed() - linked).as_secs_f64() * 1e3
                    );
                    p
                });
                let failed = program.is_err();
                let ms = started.elapsed().as_secs_f64() * 1e3;
                let done = Done {
                    epoch,
                    slot,
                    sources,
                    program,
                    ms,
                };
                if sent.send(done).is_err() {
                    return;
                }
                wake();
                // A baked variant that fails leaves the general program to draw; the
                // save's own failure is that program's.
                if failed && matches!(slot, Slot::Kind(_)) {
                    return;
                }
            }
        })
    }

    /// The programs that came back since the last poll, for the newest save (older ones are
    /// adopted and dropped, which deletes them). Abandons a worker stuck in a superseded
    /// compile. Err: no worker can build here (the caller builds on its own thread).
    pub(super) fn poll(&mut self, gpu: &Gpu) -> Result<Vec<Built>, GpuError> {
        let epoch = self.epoch.load(Ordering::SeqCst);
        let mut built = Vec::new();
        while let Ok(done) = self.done.try_recv() {
            let program = done.program.map(|p| Program::adopt(gpu, p));
            if done.epoch != epoch {
                log::debug!("a superseded build of {:?} came back: dropped", done.slot);
                continue;
            }
            let mut for_save = false;
            if let Some(request) = &mut self.request {
                let before = request.items.len();
                request.items.retain(|(slot, _)| *slot != done.slot);
                for_save = request.items.len() < before;
                let failed = program.is_err() && matches!(done.slot, Slot::Kind(_));
                if for_save && (failed || request.items.is_empty()) {
                    self.request = None;
                }
            }
            built.push(Built {
                slot: done.slot,
                sources: done.sources,
                program,
                ms: done.ms,
                for_save,
            });
        }
        self.unstick()?;
        Ok(built)
    }

    /// A worker still in an older save's job while the newest waits behind it.
    fn unstick(&mut self) -> Result<(), GpuError> {
        let (Some(request), Some(worker)) = (&self.request, &self.worker) else {
            return Ok(());
        };
        if let Some(why) = worker.failed() {
            return Err(GpuError::Context(why));
        }
        let stuck = worker
            .running()
            .is_some_and(|(id, busy)| Some(id) < request.job && busy >= ABANDON_AFTER);
        self.abandoned.retain(|w| !w.finished());
        if stuck && self.abandoned.len() < MAX_ABANDONED {
            log::info!("a superseded compile is still running: building on a new context");
            if let Some(request) = &mut self.request {
                request.moved.store(true, Ordering::SeqCst);
                request.moved = Arc::default();
            }
            self.abandoned.extend(self.worker.take());
            self.send()?;
        }
        Ok(())
    }

    /// Lets the worker go: joined if it ends within `wait` (see [`Worker::end`]).
    pub(super) fn end(&mut self, wait: Duration) {
        if let Some(worker) = self.worker.take() {
            worker.end(wait);
        }
        // Still compiling, most likely: not waited for.
        for worker in self.abandoned.drain(..) {
            worker.end(Duration::ZERO);
        }
    }

    /// The items of the newest save still building, to build on the caller's thread.
    pub(super) fn take_request(&mut self) -> Vec<(Slot, Arc<Sources>)> {
        self.epoch.fetch_add(1, Ordering::SeqCst);
        self.request.take().map(|r| r.items).unwrap_or_default()
    }
}

/// The warm-up draw of a program just linked on the worker (see [`warm_up`]): the output and
/// view its slot draws.
fn warm(gpu: &Gpu, program: &Program, slot: Slot) {
    let (output, heat) = match slot {
        Slot::Kind(Kind::Surface) | Slot::Baked(_) => (Output::Color, false),
        Slot::Kind(Kind::SurfaceHeat) => (Output::Color, true),
        Slot::Kind(Kind::SurfaceAov) => (Output::Position, false),
        Slot::Kind(Kind::Deco | Kind::DecoWide) => return,
    };
    warm_up(gpu, program, output, heat);
}
