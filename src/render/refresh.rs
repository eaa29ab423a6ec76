//! Shader programs going live: a refresh re-reads the sources and rebuilds what changed,
//! here and now or, in the window, in the background (`builds`); each program is swapped
//! in only once it linked, and a failed rebuild leaves the live one in place.

use super::programs::{self, Kind, LiveProgram, Sources};
use super::{builds, Refresh, RenderError, Renderer};
use crate::gpu::share::SharedContext;
use crate::gpu::{Gpu, GpuError};
use crate::shader_pp::Loader;
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

/// A save building in the background: what it compiles (for the HUD), since when, what it
/// swaps in once the programs linked now are all back, and their time so far.
pub(super) struct Pending {
    label: String,
    started: Instant,
    later: Vec<(Kind, Arc<Sources>)>,
    compile_ms: f64,
    /// The programs the save compiles.
    linked: usize,
}

impl Renderer {
    /// From now on, a refresh compiles, links and warms up the programs it links now on
    /// worker threads with contexts from `share` (in this context's share group), and so do
    /// the fixed-flags variants: `refresh_shaders_for` returns [`Refresh::Building`], and
    /// [`Renderer::poll_builds`] swaps each program in when it is ready. `wake` is called
    /// from the worker when one is. If no worker can make its context current, the
    /// renderer goes back to building on its own thread (logged once).
    pub fn build_in_background(
        &mut self,
        share: impl Fn() -> Result<SharedContext, GpuError> + 'static,
        wake: impl Fn() + Send + Sync + 'static,
    ) {
        *self.builds.get_mut() = Some(builds::Builds::new(Box::new(share), Arc::new(wake)));
    }

    /// What the save building in the background compiles, and for how long it has.
    pub fn building(&self) -> Option<(&str, std::time::Duration)> {
        self.pending
            .as_ref()
            .map(|p| (p.label.as_str(), p.started.elapsed()))
    }

    /// Re-reads the shader files and rebuilds the programs whose assembled source changed
    /// (all of them with `force`). On any error nothing is swapped: the last good programs
    /// stay live and the error comes back.
    pub fn refresh_shaders(
        &mut self,
        gpu: &Gpu,
        loader: &dyn Loader,
        force: bool,
    ) -> Result<Refresh, RenderError> {
        self.refresh_shaders_for(gpu, loader, force, &Kind::ALL)
    }

    /// [`Renderer::refresh_shaders`], linking now only the changed programs of `now` (their
    /// errors come back, and stop the swap); the other changed programs go live unlinked and
    /// link on the first frame that draws with them (a failure then is logged, and that pass
    /// draws nothing). The window passes the programs its frames draw with, so a save does
    /// not wait on the numeric outputs' variant, which only probes use.
    pub fn refresh_shaders_for(
        &mut self,
        gpu: &Gpu,
        loader: &dyn Loader,
        force: bool,
        now: &[Kind],
    ) -> Result<Refresh, RenderError> {
        let sources = Kind::ALL
            .iter()
            .map(|&kind| Sources::assemble(loader, kind))
            .collect::<Result<Vec<_>, _>>()?;
        let changed: Vec<bool> = sources
            .iter()
            .zip(&self.programs)
            .map(|(s, live)| force || s.hash != live.hash)
            .collect();
        // A save still building is superseded, or dropped below: so is its early variant.
        self.fixed.get_mut().drop_early();
        if !changed.contains(&true) {
            // Back to the live sources: a save still building is dropped.
            if self.pending.take().is_some() {
                if let Some(builds) = self.builds.get_mut() {
                    builds.take_request();
                }
            }
            return Ok(Refresh::Unchanged);
        }
        let label = changed_files(&sources, &self.programs, &changed);
        let sources: Vec<(Kind, Arc<Sources>)> = Kind::ALL
            .into_iter()
            .zip(sources)
            .zip(&changed)
            .filter(|(_, &changed)| changed)
            .map(|((kind, s), _)| (kind, Arc::new(s)))
            .collect();
        let (items, later): (Vec<_>, Vec<_>) = sources
            .into_iter()
            .partition(|(kind, _)| now.contains(kind));
        if let Some(builds) = self.builds.get_mut() {
            // What the next frame draws comes first: the variant of the state the window
            // draws with, made from the new surface sources (see `FixedPrograms`).
            let early = items
                .iter()
                .find(|(kind, _)| *kind == Kind::Surface)
                .and_then(|(_, s)| Some((self.fixed.get_mut().drawn()?, s)))
                .map(|(key, s)| (builds::Slot::Baked(key), Arc::new(key.apply(s))));
            let slots = early
                .into_iter()
                .chain(
                    items
                        .iter()
                        .map(|(kind, s)| (builds::Slot::Kind(*kind), s.clone())),
                )
                .collect();
            match builds.request(slots) {
                Ok(()) => {
                    self.pending = Some(Pending {
                        label,
                        started: Instant::now(),
                        linked: items.len(),
                        later,
                        compile_ms: 0.0,
                    });
                    return Ok(Refresh::Building);
                }
                Err(e) => self.stop_background(&e),
            }
        }
        self.pending = None;
        self.link_inline(gpu, items, later)
    }

    /// Links `items` here and now, and swaps them in with `later` (linked on first use) if
    /// all of them linked.
    fn link_inline(
        &mut self,
        gpu: &Gpu,
        items: Vec<(Kind, Arc<Sources>)>,
        later: Vec<(Kind, Arc<Sources>)>,
    ) -> Result<Refresh, RenderError> {
        let started = Instant::now();
        // A kept program whose text came back is swapped in as it is, once every program
        // asked for has linked: a failed refresh leaves the keep as it was.
        let kept = |r: &Renderer, kind: Kind, s: &Sources| {
            r.kept.iter().any(|(k, p)| *k == kind && p.hash == s.hash)
        };
        let mut linked = Vec::new();
        let mut reused = Vec::new();
        for (kind, sources) in items {
            if kept(self, kind, &sources) {
                reused.push((kind, sources.hash));
                continue;
            }
            let program = sources.link(gpu)?;
            linked.push((kind, sources, programs::Linked::now(program)));
        }
        let compile_ms = started.elapsed().as_secs_f64() * 1e3;
        // Everything asked for linked: swap the new programs in.
        for (kind, sources) in later {
            if kept(self, kind, &sources) {
                reused.push((kind, sources.hash));
            } else {
                let program = programs::Linked::later(gpu, sources.clone());
                linked.push((kind, sources, program));
            }
        }
        let count = linked.len();
        // Out of the keep before the swaps below push to it (and may drop its oldest).
        let reused: Vec<(Kind, LiveProgram)> = reused
            .into_iter()
            .filter_map(|(kind, hash)| Some((kind, self.take_kept(kind, hash)?)))
            .collect();
        for (kind, sources, program) in linked {
            self.swap(kind, sources, program);
        }
        for (kind, live) in reused {
            self.swap_live(kind, live);
        }
        Ok(Refresh::Rebuilt {
            compile_ms,
            linked: count,
        })
    }

    /// A kept program of `kind` linked from the sources of `hash`, taken out of the keep.
    fn take_kept(&mut self, kind: Kind, hash: u64) -> Option<LiveProgram> {
        let at = self
            .kept
            .iter()
            .position(|(k, p)| *k == kind && p.hash == hash)?;
        Some(self.kept.remove(at).1)
    }

    fn swap(&mut self, kind: Kind, sources: Arc<Sources>, program: programs::Linked) {
        let live = LiveProgram {
            program,
            hash: sources.hash,
            files: sources.files(),
            sources,
        };
        self.swap_live(kind, live);
    }

    /// From now on, keeps the newest `n` programs that a refresh here and now swaps out, and
    /// swaps one back in instead of compiling when its text returns (what a test run asks,
    /// whose scripts each compile their requirement's text).
    pub fn keep_programs(&mut self, n: usize) {
        self.keep = n;
        let over = self.kept.len().saturating_sub(n);
        self.kept.drain(..over);
    }

    /// `live` goes live; the program it replaces is kept, if programs are (the oldest kept
    /// one goes past the number kept).
    fn swap_live(&mut self, kind: Kind, live: LiveProgram) {
        let old = std::mem::replace(&mut self.programs[kind as usize], live);
        if self.keep > 0 {
            self.kept.push((kind, old));
            if self.kept.len() > self.keep {
                self.kept.remove(0);
            }
        }
        // Variants of the old sources are stale (but for the one the save made first).
        if kind == Kind::Surface {
            self.fixed.get_mut().renew();
        }
    }

    fn stop_background(&mut self, why: &GpuError) {
        log::warn!("building shaders on the window's thread: {why}");
        *self.builds.get_mut() = None;
    }

    /// Once the window has shown its first frame: readies the background builds' context
    /// for the first save (see `Builds::prime`). Failing, the first save finds out.
    pub fn prime_builds(&mut self) {
        let sources = &self.programs[Kind::Surface as usize].sources;
        if let Some(builds) = self.builds.get_mut() {
            if let Err(e) = builds.prime(sources) {
                log::debug!("no build context yet: {e}");
            }
        }
    }

    /// Swaps in the programs the background builds finished since the last call. Some when
    /// the save building is done: every program live ([`Refresh::Rebuilt`], with the time
    /// they took on the worker), or the first one's errors (the others stay as they were).
    pub fn poll_builds(&mut self, gpu: &Gpu) -> Option<Result<Refresh, RenderError>> {
        let builds = self.builds.get_mut().as_mut()?;
        let built = match builds.poll(gpu) {
            Ok(built) => built,
            Err(e) => {
                let items = builds.take_request();
                self.stop_background(&e);
                self.fixed.get_mut().drop_early();
                let pending = self.pending.take()?;
                let items = items
                    .into_iter()
                    .filter_map(|(slot, s)| match slot {
                        builds::Slot::Kind(kind) => Some((kind, s)),
                        builds::Slot::Baked(_) => None,
                    })
                    .collect();
                return Some(self.link_inline(gpu, items, pending.later));
            }
        };
        let mut finished = None;
        for b in built {
            match (b.slot, b.program) {
                (builds::Slot::Baked(key), program) => {
                    let program = program
                        .map_err(|e| log::info!("no fixed variant for {key:?}: {e}"))
                        .ok()
                        .map(Rc::new);
                    if b.for_save {
                        log::debug!("{key:?}, the save's first program, built in {:.1} ms", b.ms);
                        self.fixed.get_mut().early(key, program);
                    } else {
                        self.fixed.get_mut().insert(key, program);
                    }
                }
                (builds::Slot::Kind(kind), Ok(program)) => {
                    log::debug!("{kind:?} built in {:.1} ms", b.ms);
                    if let Some(p) = &mut self.pending {
                        p.compile_ms += b.ms;
                    }
                    self.swap(kind, b.sources, programs::Linked::now(program));
                }
                (builds::Slot::Kind(_), Err(e)) => {
                    self.pending = None;
                    self.fixed.get_mut().drop_early();
                    finished = Some(Err(e));
                }
            }
        }
        let busy = self.builds.get_mut().as_ref().is_some_and(|b| b.busy());
        if let (false, Some(pending)) = (busy, &self.pending) {
            let (compile_ms, linked) = (pending.compile_ms, pending.linked);
            let later = self.pending.take().map(|p| p.later).unwrap_or_default();
            let count = later.len();
            for (kind, sources) in later {
                self.swap(kind, sources.clone(), programs::Linked::later(gpu, sources));
            }
            finished = Some(Ok(Refresh::Rebuilt {
                compile_ms,
                linked: linked + count,
            }));
        }
        finished
    }

    /// Lets a background worker go, joined if it ends within `wait` (the window, quitting).
    pub fn end_builds(&mut self, wait: std::time::Duration) {
        if let Some(builds) = self.builds.get_mut() {
            builds.end(wait);
        }
    }
}

/// The files of the stages whose text changed, for "compiling surface.frag…" (all of a
/// program's files when it is rebuilt unchanged, by key v).
fn changed_files(sources: &[Sources], live: &[LiveProgram], changed: &[bool]) -> String {
    let mut files: Vec<String> = Vec::new();
    for ((new, old), _) in sources.iter().zip(live).zip(changed).filter(|(_, &c)| c) {
        for ((_, a, file), (_, b, _)) in new.stages.iter().zip(&old.sources.stages) {
            let name = std::path::Path::new(file)
                .file_name()
                .map_or_else(|| file.clone(), |n| n.to_string_lossy().into_owned());
            if a.source != b.source && !files.contains(&name) {
                files.push(name);
            }
        }
    }
    if files.is_empty() {
        "shaders".to_string()
    } else {
        files.join(", ")
    }
}
