//! Live reload: what a watcher batch touched, and the refresh it triggers on the GL thread.
//!
//! The window, the reload tests and the latency benchmark all go through [`Live`], so "a save
//! goes live" means one thing everywhere. Errors never replace what is on screen: the last
//! good programs and textures stay, and [`Status`] carries the messages until the next good
//! build dismisses them.

use crate::build::{Builder, Refresh};
use crate::gpu::Gpu;
use crate::render::{Kind, Renderer};
use crate::script::ScriptSet;
use crate::textures::{self, TextureImage};
use crate::watch::{Batch, Debounce, WatchError, Watcher};
use crate::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

pub use crate::panels::Status;

/// What a batch or a forced reload changed.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// The new scripts after a good script reload: the one way a new set reaches the session
    /// (its surfaces, params, bound keys and timeline).
    pub scripts: Option<Arc<ScriptSet>>,
    pub shaders: Option<Refresh>,
    pub shaders_failed: bool,
    /// A script failed to load (its error is in [`Status::script_errors`]).
    pub scripts_failed: bool,
    /// The new texture cycle, decoded and checked against the driver, when it changed: the
    /// renderer has it already; the session's CPU copies and the scene's count follow it.
    pub textures: Option<Vec<TextureImage>>,
}

impl Outcome {
    /// Nothing changed, and nothing failed.
    pub fn is_nothing(&self) -> bool {
        self.shaders.is_none() && self.nothing_but_shaders()
    }

    /// A save that has only started building in the background, and nothing else.
    pub fn only_started_building(&self) -> bool {
        self.shaders == Some(Refresh::Building) && self.nothing_but_shaders()
    }

    /// No script, texture or failure news (whatever the shaders did).
    fn nothing_but_shaders(&self) -> bool {
        let Outcome {
            scripts,
            shaders: _,
            shaders_failed,
            scripts_failed,
            textures,
        } = self;
        scripts.is_none() && !shaders_failed && !scripts_failed && textures.is_none()
    }
}

pub struct Live {
    paths: Watched,
    /// The programs a reload links before it goes live (the others link on first use; see
    /// `Builder::refresh_for`): all of them, unless the window says otherwise.
    link_now: Vec<Kind>,
    pub status: Status,
}

fn compiling(builder: &Builder) -> Option<(String, std::time::Duration)> {
    builder
        .building()
        .map(|(label, time)| (label.to_string(), time))
}

fn canonical(p: &Path) -> PathBuf {
    p.canonicalize().unwrap_or_else(|_| p.to_path_buf())
}

/// The files a reload reads, by folder: what a watcher batch is sorted by. A clone shares the
/// include folders, which change as the shaders do: the watcher's filter has one.
#[derive(Clone)]
struct Watched {
    shader_dir: Option<PathBuf>,
    texture_dir: Option<PathBuf>,
    script_dir: Option<PathBuf>,
    /// The SCRIPT argument, which reloads like scripts/.
    script_file: Option<PathBuf>,
    /// Folders of included files outside shaders/ (includes may use sub-folders).
    include_dirs: Arc<Mutex<Vec<PathBuf>>>,
}

impl Watched {
    fn is_script_path(&self, p: &Path) -> bool {
        let in_dir = self.script_dir.is_some()
            && p.parent().map(canonical) == self.script_dir
            && p.extension().is_some_and(|e| e == "rhai");
        in_dir
            || self
                .script_file
                .as_ref()
                .is_some_and(|f| canonical(p) == *f)
    }

    /// A file in shaders/ or any folder below it (watched recursively), or in an include
    /// folder elsewhere.
    fn is_shader_path(&self, p: &Path) -> bool {
        let Some(parent) = p.parent().map(canonical) else {
            return false;
        };
        self.shader_dir
            .as_ref()
            .is_some_and(|dir| parent.starts_with(dir))
            || self.lock_include_dirs().contains(&parent)
    }

    fn is_texture_path(&self, p: &Path) -> bool {
        self.texture_dir.is_some() && p.parent().map(canonical) == self.texture_dir
    }

    fn lock_include_dirs(&self) -> std::sync::MutexGuard<'_, Vec<PathBuf>> {
        self.include_dirs.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn matters(&self, p: &Path) -> bool {
        self.is_script_path(p) || self.is_shader_path(p) || self.is_texture_path(p)
    }
}

impl Live {
    pub fn new(workspace: &Workspace, renderer: &Renderer) -> Live {
        let mut live = Live {
            paths: Watched {
                shader_dir: workspace.shader_dir().map(|d| canonical(&d)),
                texture_dir: workspace.texture_dir().map(|d| canonical(&d)),
                script_dir: workspace.script_dir().map(|d| canonical(&d)),
                script_file: workspace.script().map(canonical),
                include_dirs: Arc::default(),
            },
            link_now: Kind::ALL.to_vec(),
            status: Status {
                last_compile_ms: Some(renderer.compile_ms),
                ..Status::default()
            },
        };
        live.track(renderer);
        live
    }

    /// Links only `kinds` at each reload, the rest on first use (the window: the programs
    /// its frames draw with).
    pub fn linking_now(mut self, kinds: &[Kind]) -> Live {
        self.link_now = kinds.to_vec();
        self
    }

    fn track(&mut self, renderer: &Renderer) {
        let mut dirs: Vec<PathBuf> = renderer
            .shader_files()
            .iter()
            .filter_map(|f| Path::new(f).parent().map(canonical))
            // shaders/ is watched with its subfolders: only folders outside it count here.
            .filter(|d| {
                !self
                    .paths
                    .shader_dir
                    .as_ref()
                    .is_some_and(|s| d.starts_with(s))
            })
            .collect();
        dirs.sort();
        dirs.dedup();
        *self.paths.lock_include_dirs() = dirs;
    }

    /// The folders to watch: shaders/ and any include folders, textures/, scripts/.
    pub fn watch_dirs(&self) -> Vec<PathBuf> {
        let paths = &self.paths;
        let mut dirs: Vec<PathBuf> = paths
            .shader_dir
            .iter()
            .chain(paths.lock_include_dirs().iter())
            .cloned()
            .collect();
        dirs.extend(paths.texture_dir.iter().cloned());
        dirs.extend(paths.script_dir.iter().cloned());
        if let Some(dir) = paths.script_file.as_ref().and_then(|f| f.parent()) {
            if !dirs.iter().any(|d| d == dir) {
                dirs.push(dir.to_path_buf());
            }
        }
        dirs
    }

    /// Starts a watcher on [`Self::watch_dirs`] that hands each batch to `sink`. Only the
    /// files a reload reads make a batch: another file written in a watched folder (a
    /// recording's frames, a log beside the SCRIPT argument) neither reloads nor holds a
    /// save back until the debounce's longest wait. The window debounces with
    /// [`Debounce::EDITOR`].
    pub fn watch(
        &self,
        debounce: Debounce,
        sink: impl Fn(Batch) + Send + 'static,
    ) -> Result<Watcher, WatchError> {
        // shaders/ with its subfolders, so an include from a folder made after start-up
        // (`#include "lib/noise.glsl"` before lib/ exists) is seen once it appears.
        let recursive: Vec<PathBuf> = self.paths.shader_dir.iter().cloned().collect();
        let paths = self.paths.clone();
        let matters = move |p: &Path| paths.matters(p);
        Watcher::start(self.watch_dirs(), &recursive, debounce, matters, sink)
    }

    /// Adds to `watcher` the folders a rebuild started to include from (outside shaders/,
    /// which is watched with its subfolders): the window calls it after each reload.
    pub fn follow(&self, watcher: &mut Watcher) -> Vec<WatchError> {
        self.paths
            .lock_include_dirs()
            .iter()
            .filter_map(|dir| watcher.add(dir).err())
            .collect()
    }

    /// Reacts to one watcher batch.
    pub fn on_batch(
        &mut self,
        batch: &Batch,
        gpu: &Gpu,
        (builder, renderer): (&mut Builder, &mut Renderer),
        workspace: &mut Workspace,
    ) -> Outcome {
        let scripts = batch.paths.iter().any(|p| self.paths.is_script_path(p));
        let shaders = batch.paths.iter().any(|p| self.paths.is_shader_path(p));
        let textures = batch.paths.iter().any(|p| self.paths.is_texture_path(p));
        self.reload(
            gpu,
            (builder, renderer),
            workspace,
            [scripts, shaders, textures],
            false,
        )
    }

    /// Key `v`: re-read and rebuild everything now, changed or not.
    pub fn force(
        &mut self,
        gpu: &Gpu,
        (builder, renderer): (&mut Builder, &mut Renderer),
        workspace: &mut Workspace,
    ) -> Outcome {
        self.reload(gpu, (builder, renderer), workspace, [true; 3], true)
    }

    fn reload(
        &mut self,
        gpu: &Gpu,
        (builder, renderer): (&mut Builder, &mut Renderer),
        workspace: &mut Workspace,
        [scripts, shaders, textures]: [bool; 3],
        force: bool,
    ) -> Outcome {
        let mut outcome = Outcome::default();
        let mut shaders = shaders;
        if scripts {
            match workspace.load_scripts_all() {
                Ok(set) => {
                    self.status.script_errors.clear();
                    // Its warnings are the mode's to show (`ScriptSet::warnings`).
                    outcome.scripts = Some(set);
                    // The surfaces are shader code: rebuild what changed.
                    shaders = true;
                }
                Err(errors) => {
                    self.status.script_errors = errors.iter().map(|e| e.to_string()).collect();
                    outcome.scripts_failed = true;
                }
            }
        }
        let workspace: &Workspace = workspace;
        if shaders {
            let result = builder.refresh_for(gpu, renderer, workspace, force, &self.link_now);
            self.built(result, builder, renderer, &mut outcome);
        }
        if textures {
            if let Some(dir) = &self.paths.texture_dir {
                let (images, changed, errors) = reread(gpu, dir, &renderer.images());
                self.status.texture_errors = errors;
                if changed {
                    renderer.set_textures(gpu, &images);
                    outcome.textures = Some(images);
                }
            }
        }
        outcome
    }

    /// A shader refresh's result, in the status and the outcome. A build in the background
    /// leaves the errors shown until it is done ([`Live::poll`]).
    fn built(
        &mut self,
        result: Result<Refresh, crate::render::RenderError>,
        builder: &Builder,
        renderer: &Renderer,
        outcome: &mut Outcome,
    ) {
        if let Ok(refresh) = &result {
            outcome.shaders = Some(*refresh);
        }
        self.status.compiling = compiling(builder);
        match result {
            Ok(Refresh::Building) => {}
            Ok(refresh) => {
                if let Refresh::Rebuilt { compile_ms, .. } = refresh {
                    self.status.compiles += 1;
                    self.status.last_compile_ms = Some(compile_ms);
                    self.status.last_reload = Some(Instant::now());
                    self.track(renderer);
                }
                // A good build (or sources back to the live ones) dismisses the error.
                self.status.shader_errors.clear();
            }
            Err(e) => {
                self.status.shader_errors = crate::panels::error_lines(&e.to_string());
                outcome.shaders_failed = true;
            }
        }
    }

    /// The background builds' news (see `Builder::build_in_background`): Some when the
    /// save building is done, live or failed, like a reload's outcome.
    pub fn poll(
        &mut self,
        gpu: &Gpu,
        (builder, renderer): (&mut Builder, &mut Renderer),
    ) -> Option<Outcome> {
        let result = builder.poll(gpu, renderer);
        self.status.compiling = compiling(builder);
        let result = result?;
        let mut outcome = Outcome::default();
        self.built(result, builder, renderer, &mut outcome);
        Some(outcome)
    }
}

/// Re-reads a textures/ folder against the cycle's `previous` images: a file whose bytes did
/// not change keeps its image, a changed one is decoded (once: the renderer and the session
/// share it) and checked against the driver, and a file that fails keeps its previous
/// version. Returns the new cycle, whether it changed, and one line per problem.
fn reread(
    gpu: &Gpu,
    dir: &Path,
    previous: &[TextureImage],
) -> (Vec<TextureImage>, bool, Vec<String>) {
    let files = match textures::list_dir(dir) {
        Ok(f) => f,
        Err(e) => return (previous.to_vec(), false, vec![e.to_string()]),
    };
    let mut old: std::collections::HashMap<&str, &TextureImage> =
        previous.iter().map(|t| (t.name.as_str(), t)).collect();
    let (mut changed, mut errors, mut next) = (false, Vec::new(), Vec::new());
    for path in files {
        let name = crate::paths::shown(&path);
        let before = old.remove(name.as_str());
        // As at start-up (textures::load_all): a link out of textures/ is never read.
        let inside = crate::confine::within(&path, dir)
            .then_some(())
            .ok_or_else(|| format!("{name}: a link that leads outside textures/"));
        let loaded = inside
            .and_then(|()| std::fs::read(&path).map_err(|e| format!("{name}: {e}")))
            .and_then(|bytes| {
                let hash = textures::hash_bytes(&bytes);
                if before.is_some_and(|p| p.hash == hash) {
                    return Ok(None);
                }
                let mut image = textures::load_bytes(&name, &bytes).map_err(|e| e.to_string())?;
                image.hash = hash;
                crate::gpu::texture::Texture::fits(gpu, &image)?;
                Ok(Some(image))
            });
        match (loaded, before) {
            (Ok(None), Some(prev)) => next.push(prev.clone()),
            (Ok(Some(fresh)), _) => {
                changed = true;
                next.push(fresh);
            }
            (Err(e), Some(prev)) => {
                errors.push(format!("{e} (the previous version stays)"));
                next.push(prev.clone());
            }
            (Err(e), None) => errors.push(format!("{e} (skipped)")),
            (Ok(None), None) => {}
        }
    }
    changed |= !old.is_empty();
    (next, changed, errors)
}
