//! Shader programs going live (ARCHITECTURE.md, "Flow"): a refresh re-reads the sources and
//! rebuilds what changed, here and now or, in the window, in the background (`background`);
//! each program is installed in the [`Renderer`] only once it linked, and a failed rebuild
//! leaves the live one in place. The baked variants that window frames draw with (`baked`)
//! are made here too, and a test run's keep of programs swapped out. The renderer only draws
//! with what it is given.

mod background;
mod baked;

use crate::gpu::share::SharedContext;
use crate::gpu::{Gpu, GpuError, Target};
use crate::render::{Kind, Linked, LiveProgram, RenderError, Renderer, Sources};
use crate::scene::{Scene, View};
use crate::shader_pp::Loader;
use background::{Background, Slot};
use baked::Baked;
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

/// What a shader refresh did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Refresh {
    /// The assembled sources are the ones already live: nothing was compiled.
    Unchanged,
    /// New programs are live: `linked` of them new (linked in `compile_ms`, or to be linked
    /// on first use), the others kept from before ([`Builder::keep_programs`]).
    Rebuilt { compile_ms: f64, linked: usize },
    /// The changed programs are building in the background
    /// ([`Builder::build_in_background`]); [`Builder::poll`] says when they are live.
    Building,
}

/// Whether the window builds its saves on its own thread: `RELIEF_BUILD=inline`, the hitch
/// bench's baseline (docs/performance.md), read only in a build with the `bench` feature.
pub fn inline_for_bench() -> bool {
    cfg!(feature = "bench") && std::env::var_os("RELIEF_BUILD").is_some_and(|v| v == "inline")
}

/// What makes a renderer's programs: owns the background builds, the baked variants and the
/// save still building, and installs each program in the renderer once it is ready.
#[derive(Default)]
pub struct Builder {
    /// Baked variants of the colour surface program, and when frames use them.
    baked: Baked,
    /// The window's background builds, once [`Builder::build_in_background`] asked.
    background: Option<Background>,
    /// The save building in the background.
    pending: Option<Pending>,
    /// Programs swapped out by a refresh here and now, the newest last, kept for their
    /// sources' return ([`Builder::keep_programs`]): a grading run goes back and forth
    /// between the texts of its requirements (`lab::graded`).
    kept: Vec<(Kind, LiveProgram)>,
    /// How many it keeps: none unless asked (a window keeps only its live programs).
    keep: usize,
}

/// A save building in the background: what it compiles (for the HUD), since when, what it
/// swaps in once the programs linked now are all back, and their time so far.
struct Pending {
    /// The programs it changes, by their sources' hashes.
    changes: Vec<(Kind, u64)>,
    label: String,
    started: Instant,
    later: Vec<(Kind, Arc<Sources>)>,
    compile_ms: f64,
    /// The programs the save compiles.
    linked: usize,
}

impl Builder {
    /// From now on, a refresh compiles, links and warms up the programs it links now on
    /// worker threads with contexts from `share` (in this context's share group), and so do
    /// the baked variants: [`Builder::refresh_for`] returns [`Refresh::Building`], and
    /// [`Builder::poll`] installs each program when it is ready. `wake` is called from the
    /// worker when one is. If no worker can make its context current, the builder goes back
    /// to building on its own thread (logged once).
    pub fn build_in_background(
        &mut self,
        share: impl Fn() -> Result<SharedContext, GpuError> + 'static,
        wake: impl Fn() + Send + Sync + 'static,
    ) {
        self.background = Some(Background::new(Box::new(share), Arc::new(wake)));
    }

    /// What the save building in the background compiles, and for how long it has.
    pub fn building(&self) -> Option<(&str, std::time::Duration)> {
        self.pending
            .as_ref()
            .map(|p| (p.label.as_str(), p.started.elapsed()))
    }

    /// Re-reads the shader files and rebuilds `renderer`'s programs whose assembled source
    /// changed (all of them with `force`). On any error nothing is swapped: the last good
    /// programs stay live and the error comes back.
    pub fn refresh(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        loader: &dyn Loader,
        force: bool,
    ) -> Result<Refresh, RenderError> {
        self.refresh_for(gpu, renderer, loader, force, &Kind::ALL)
    }

    /// [`Builder::refresh`], linking now only the changed programs of `now` (their
    /// errors come back, and stop the swap); the other changed programs go live unlinked and
    /// link on the first frame that draws with them (a failure then is logged, and that pass
    /// draws nothing). The window passes the programs its frames draw with, so a save does
    /// not wait on the numeric outputs' variant, which only probes use.
    pub fn refresh_for(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        loader: &dyn Loader,
        force: bool,
        now: &[Kind],
    ) -> Result<Refresh, RenderError> {
        let sources = Kind::ALL
            .iter()
            .map(|&kind| Sources::assemble(loader, kind))
            .collect::<Result<Vec<_>, _>>()?;
        let live: Vec<&LiveProgram> = Kind::ALL.iter().map(|&k| renderer.live(k)).collect();
        let changed: Vec<bool> = sources
            .iter()
            .zip(&live)
            .map(|(s, live)| force || s.hash != live.hash)
            .collect();
        let changes: Vec<(Kind, u64)> = Kind::ALL
            .into_iter()
            .zip(&sources)
            .zip(&changed)
            .filter(|(_, &changed)| changed)
            .map(|((kind, s), _)| (kind, s.hash))
            .collect();
        // The save building already has these very sources (a save that reaches the window
        // in two batches): it goes on rather than starting over on a new worker.
        if !force && self.pending.as_ref().is_some_and(|p| p.changes == changes) {
            log::debug!("the save building has these sources already");
            return Ok(Refresh::Building);
        }
        // A save still building is superseded, or dropped below: so is its early variant.
        self.baked.drop_early();
        if !changed.contains(&true) {
            // Back to the live sources: a save still building is dropped.
            if self.pending.take().is_some() {
                if let Some(background) = &mut self.background {
                    background.take_request();
                }
            }
            return Ok(Refresh::Unchanged);
        }
        let label = changed_files(&sources, &live, &changed);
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
        let pending = Pending {
            changes,
            label,
            started: Instant::now(),
            linked: items.len(),
            later,
            compile_ms: 0.0,
        };
        match self.build_in_the_background(&items, pending) {
            Ok(()) => Ok(Refresh::Building),
            Err(pending) => self.link_inline(gpu, renderer, items, pending.later),
        }
    }

    /// Asks the background builds for `items`, the variant of the state on screen first;
    /// `pending` is the save building from then on. Without background builds (or when they
    /// fail), `pending` comes back for the refresh to link here and now.
    fn build_in_the_background(
        &mut self,
        items: &[(Kind, Arc<Sources>)],
        pending: Pending,
    ) -> Result<(), Pending> {
        self.pending = None;
        let Some(background) = &mut self.background else {
            return Err(pending);
        };
        // What the next frame draws comes first: the variant of the state the window draws
        // with, made from the new surface sources (see `Baked`).
        let early = items
            .iter()
            .find(|(kind, _)| *kind == Kind::Surface)
            .and_then(|(_, s)| Some((self.baked.drawn()?, s)))
            .map(|(key, s)| (Slot::Baked(key), Arc::new(key.apply(s))));
        let slots = early
            .into_iter()
            .chain(items.iter().map(|(kind, s)| (Slot::Kind(*kind), s.clone())))
            .collect();
        match background.request(slots) {
            Ok(()) => {
                self.pending = Some(pending);
                Ok(())
            }
            Err(e) => {
                self.stop_background(&e);
                Err(pending)
            }
        }
    }

    /// Links `items` here and now, and swaps them in with `later` (linked on first use) if
    /// all of them linked.
    fn link_inline(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        items: Vec<(Kind, Arc<Sources>)>,
        later: Vec<(Kind, Arc<Sources>)>,
    ) -> Result<Refresh, RenderError> {
        let started = Instant::now();
        // A kept program whose text came back is swapped in as it is, once every program
        // asked for has linked: a failed refresh leaves the keep as it was.
        let kept = |b: &Builder, kind: Kind, s: &Sources| {
            b.kept.iter().any(|(k, p)| *k == kind && p.hash == s.hash)
        };
        let mut linked = Vec::new();
        let mut reused = Vec::new();
        for (kind, sources) in items {
            if kept(self, kind, &sources) {
                reused.push((kind, sources.hash));
                continue;
            }
            let program = sources.link(gpu)?;
            linked.push((kind, sources, Linked::now(program)));
        }
        let compile_ms = started.elapsed().as_secs_f64() * 1e3;
        // Everything asked for linked: swap the new programs in.
        for (kind, sources) in later {
            if kept(self, kind, &sources) {
                reused.push((kind, sources.hash));
            } else {
                let program = Linked::later(gpu, sources.clone());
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
            self.swap(renderer, kind, sources, program);
        }
        for (kind, live) in reused {
            self.swap_live(renderer, kind, live);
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

    fn swap(
        &mut self,
        renderer: &mut Renderer,
        kind: Kind,
        sources: Arc<Sources>,
        program: Linked,
    ) {
        let live = LiveProgram {
            program,
            hash: sources.hash,
            files: sources.files(),
            sources,
        };
        self.swap_live(renderer, kind, live);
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
    fn swap_live(&mut self, renderer: &mut Renderer, kind: Kind, live: LiveProgram) {
        let old = renderer.install(kind, live);
        if self.keep > 0 {
            self.kept.push((kind, old));
            if self.kept.len() > self.keep {
                self.kept.remove(0);
            }
        }
        // Variants of the old sources are stale (but for the one the save made first).
        if kind == Kind::Surface {
            self.baked.renew();
        }
    }

    fn stop_background(&mut self, why: &GpuError) {
        log::warn!("building shaders on the window's thread: {why}");
        self.background = None;
    }

    /// Once the window has shown its first frame: readies the background builds' context
    /// for the first save (see `Background::prime`). Failing, the first save finds out.
    pub fn prime(&mut self, renderer: &Renderer) {
        let sources = &renderer.live(Kind::Surface).sources;
        if let Some(background) = &mut self.background {
            if let Err(e) = background.prime(sources) {
                log::debug!("no build context yet: {e}");
            }
        }
    }

    /// Installs the programs the background builds finished since the last call. Some when
    /// the save building is done: every program live ([`Refresh::Rebuilt`], with the time
    /// they took on the worker), or the first one's errors (the others stay as they were).
    pub fn poll(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
    ) -> Option<Result<Refresh, RenderError>> {
        let background = self.background.as_mut()?;
        let built = match background.poll(gpu) {
            Ok(built) => built,
            Err(e) => {
                let items = background.take_request();
                self.stop_background(&e);
                self.baked.drop_early();
                let pending = self.pending.take()?;
                let items = items
                    .into_iter()
                    .filter_map(|(slot, s)| match slot {
                        Slot::Kind(kind) => Some((kind, s)),
                        Slot::Baked(_) => None,
                    })
                    .collect();
                return Some(self.link_inline(gpu, renderer, items, pending.later));
            }
        };
        let mut finished = None;
        for b in built {
            match (b.slot, b.program) {
                (Slot::Baked(key), program) => {
                    let program = program
                        .map_err(|e| log::info!("no baked variant for {key:?}: {e}"))
                        .ok()
                        .map(Rc::new);
                    if b.for_save {
                        log::debug!("{key:?}, the save's first program, built in {:.1} ms", b.ms);
                        self.baked.early(key, program);
                    } else {
                        self.baked.insert(key, program);
                    }
                }
                (Slot::Kind(kind), Ok(program)) => {
                    log::debug!("{kind:?} built in {:.1} ms", b.ms);
                    if let Some(p) = &mut self.pending {
                        p.compile_ms += b.ms;
                    }
                    self.swap(renderer, kind, b.sources, Linked::now(program));
                }
                (Slot::Kind(_), Err(e)) => {
                    self.pending = None;
                    self.baked.drop_early();
                    finished = Some(Err(e));
                }
            }
        }
        let busy = self.background.as_ref().is_some_and(|b| b.busy());
        if let (false, Some(pending)) = (busy, &self.pending) {
            let (compile_ms, linked) = (pending.compile_ms, pending.linked);
            let later = self.pending.take().map(|p| p.later).unwrap_or_default();
            let count = later.len();
            for (kind, sources) in later {
                self.swap(renderer, kind, sources.clone(), Linked::later(gpu, sources));
            }
            finished = Some(Ok(Refresh::Rebuilt {
                compile_ms,
                linked: linked + count,
            }));
        }
        finished
    }

    /// Lets a background worker go, joined if it ends within `wait` (the window, quitting).
    pub fn end(&mut self, wait: std::time::Duration) {
        if let Some(background) = &mut self.background {
            background.end(wait);
        }
    }

    /// Before a colour frame of `scene` into `target`: installs in `renderer` the baked
    /// variant of the scene's state that the frame draws with, once the state has held for
    /// a few frames (built in the background when the window builds there), or at once with
    /// [`Baking::Always`](crate::render::Baking). Frames that draw no baked variant (other
    /// targets) leave it as it is; the heat view holds no state.
    pub fn prepare(&mut self, gpu: &Gpu, renderer: &mut Renderer, scene: &Scene, target: &Target) {
        if !renderer.bakes(target) {
            return;
        }
        if scene.view == View::Heat {
            self.baked.not_drawn();
            return;
        }
        let key = renderer.baked_flags(scene);
        let general = &renderer.live(Kind::Surface).sources;
        let now = renderer.bakes_everything();
        let program = self
            .baked
            .get(gpu, key, general, self.background.as_mut(), now);
        renderer.set_baked(program.map(|p| (key, p)));
    }

    /// How many baked variants are linked and ready to draw.
    pub fn baked_variants(&self) -> usize {
        self.baked.linked()
    }
}

/// The files of the stages whose text changed, for "compiling surface.frag…" (all of a
/// program's files when it is rebuilt unchanged, by key v).
fn changed_files(sources: &[Sources], live: &[&LiveProgram], changed: &[bool]) -> String {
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
