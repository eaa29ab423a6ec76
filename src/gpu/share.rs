//! Building GL objects off the drawing thread: a second context in the window's share group,
//! current on a worker thread of its own (ARCHITECTURE.md, "Contexts and threads").
//!
//! Programs are shared between the contexts of a group, so a program linked here is the
//! window's to draw with once the worker has finished it (`glFinish`) and handed over its
//! name ([`Program::share`], then [`Program::adopt`] on the window's thread). A compile can't
//! be cancelled: a worker stuck in one is abandoned ([`Worker`] dropped), it ends once that
//! call returns, and a new worker on a new shared context takes the next job.

use super::{Gpu, GpuError, Program};
use std::num::NonZeroU32;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A context made in the window's share group, not current anywhere yet: it becomes current
/// on the thread that calls [`SharedContext::make_current`].
pub struct SharedContext {
    make: Box<dyn FnOnce() -> Result<Gpu, GpuError> + Send>,
}

impl SharedContext {
    pub(super) fn new(make: impl FnOnce() -> Result<Gpu, GpuError> + Send + 'static) -> Self {
        SharedContext {
            make: Box::new(make),
        }
    }

    /// Makes the context current on this thread, with no surface (frames go to FBOs).
    pub fn make_current(self) -> Result<Gpu, GpuError> {
        (self.make)()
    }
}

/// A program linked and finished on another context of the share group, on its way to the
/// thread that will draw with it. Whoever receives one adopts it ([`Program::adopt`]), even
/// to drop it: that deletes its name; a `SharedProgram` dropped unadopted leaks the name.
#[derive(Debug)]
pub struct SharedProgram {
    pub(super) raw: NonZeroU32,
}

impl Program {
    /// Finishes every command of this context (so the link is complete for every context
    /// of the group) and hands the program's name over; this wrapper no longer deletes it.
    pub fn share(mut self) -> SharedProgram {
        // SAFETY: glFinish on the current context, which made this program.
        unsafe { glow::HasContext::finish(&**self.gl) };
        self.handed_over = true;
        SharedProgram { raw: self.raw.0 }
    }

    /// Takes over a program another context of `gpu`'s share group linked and shared.
    pub fn adopt(gpu: &Gpu, shared: SharedProgram) -> Program {
        Program::wrap(gpu, glow::NativeProgram(shared.raw))
    }
}

/// One job for the worker's context.
pub type Job = Box<dyn FnOnce(&Gpu) + Send>;

/// What the worker is doing: the job it runs and since when.
#[derive(Default)]
struct Running {
    job: Option<(u64, Instant)>,
    failed: Option<String>,
}

/// A thread with a [`SharedContext`] current on it, running jobs in order. Dropping it
/// abandons the thread: it ends after the job it is in, whenever that returns.
pub struct Worker {
    jobs: mpsc::Sender<(u64, Job)>,
    next: AtomicU64,
    running: Arc<Mutex<Running>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread, which makes `context` current on itself. It does not wait for
    /// that: on macOS making a context current asks the main thread (AppKit), which is the
    /// caller's. If it fails, [`Worker::failed`] says why and no job runs; the caller then
    /// builds on its own thread.
    pub fn start(context: SharedContext, name: &str) -> Result<Worker, GpuError> {
        let (jobs, queue) = mpsc::channel::<(u64, Job)>();
        let running = Arc::new(Mutex::new(Running::default()));
        let state = running.clone();
        let thread = std::thread::Builder::new()
            .name(name.to_string())
            .spawn(move || {
                let set = |f: &mut dyn FnMut(&mut Running)| {
                    f(&mut state.lock().unwrap_or_else(|e| e.into_inner()))
                };
                let gpu = match context.make_current() {
                    Ok(gpu) => gpu,
                    Err(e) => {
                        set(&mut |r| r.failed = Some(e.to_string()));
                        return;
                    }
                };
                for (id, job) in queue {
                    set(&mut |r| r.job = Some((id, Instant::now())));
                    job(&gpu);
                    set(&mut |r| r.job = None);
                }
            })
            .map_err(|e| GpuError::Context(format!("cannot start a build thread: {e}")))?;
        Ok(Worker {
            jobs,
            next: AtomicU64::new(1),
            running,
            thread: Some(thread),
        })
    }

    /// Why the thread could not make its context current (then it has ended).
    pub fn failed(&self) -> Option<String> {
        let state = self.running.lock().unwrap_or_else(|e| e.into_inner());
        state.failed.clone()
    }

    /// Queues `job`; returns its number (see [`Worker::running`]), or None when the thread
    /// is gone.
    pub fn run(&self, job: Job) -> Option<u64> {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        self.jobs.send((id, job)).ok().map(|_| id)
    }

    /// The job running now and for how long.
    pub fn running(&self) -> Option<(u64, Duration)> {
        let state = self.running.lock().unwrap_or_else(|e| e.into_inner());
        state.job.map(|(id, since)| (id, since.elapsed()))
    }

    /// Whether the thread has ended.
    pub fn finished(&self) -> bool {
        self.thread.as_ref().is_none_or(|t| t.is_finished())
    }

    /// Lets the thread end by itself: after the job it runs, if any. Waits for it up to
    /// `wait`, so that a worker that ends at once is joined (on Windows a context that
    /// outlives the process's driver teardown can crash the exit).
    pub fn end(mut self, wait: Duration) {
        let Some(thread) = self.thread.take() else {
            return;
        };
        drop(self);
        let deadline = Instant::now() + wait;
        while !thread.is_finished() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(5));
        }
        if thread.is_finished() {
            let _ = thread.join();
        }
    }
}
