//! Rhai scenes: a script declares surfaces (`surface(name, f)`), params, key bindings and a
//! timeline; relief evaluates its surfaces on the CPU and translates them to GLSL
//! ([`translate`]). Scripts are data producers: this module never touches GL (the renderer's
//! answers to `probe`/`height` come through [`bridge`]).
//!
//! - [`sandbox`]: the bounded engine, its math built-ins, and one-line errors;
//! - [`load`](Script::load): running a script's top level and collecting what it declares;
//! - [`api`]: the scene and timeline built-ins (`press`, `set`, `at`, `screenshot`, ...);
//! - [`bridge`]: running a closure on a helper thread while the GL thread answers it;
//! - `eval`: the CPU evaluation of surfaces; [`ScriptSet`]: every script of a workspace;
//! - [`timeline`] and [`player`]: what a script schedules, and the clock that plays it.

pub mod api;
pub mod bridge;
mod eval;
mod load;
pub mod player;
pub mod requirement;
pub mod sandbox;
mod set;
pub mod timeline;
pub mod translate;

pub(crate) use api::Slot;
pub use sandbox::{engine, ScriptError, MAX_OPERATIONS};
pub(crate) use sandbox::{number, position_error};
pub use set::ScriptSet;

use crate::scene::{Effect, Key};
use rhai::{Engine, FnPtr, Position, AST};
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, RwLock};
use timeline::{Action, Timeline};

/// A `param(name, default, min, max)`: a uniform that surfaces read by name.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: String,
    pub default: f64,
    pub min: f64,
    pub max: f64,
}

/// The values surfaces read by name on the CPU (params and `time`), shared with the engine.
pub type Values = Arc<RwLock<HashMap<String, f64>>>;

/// One `surface(name, f)` of a script.
#[derive(Debug, Clone)]
pub struct Surface {
    pub name: String,
    /// The Rhai function behind it (a named function or a closure's generated name).
    pub function: String,
    pub glsl: String,
    /// Its GLSL size with every call inlined, as drivers compile it (at most
    /// [`translate::MAX_INLINED_BYTES`]).
    pub inlined_bytes: u64,
}

/// One `bind(key, f)`.
#[derive(Debug, Clone)]
pub struct Binding {
    pub key: Key,
    f: FnPtr,
}

/// A loaded script: its surfaces, translated, and what the CPU needs to evaluate them; its
/// params, bindings and timeline.
pub struct Script {
    pub file: String,
    engine: Engine,
    values: Values,
    slot: Slot,
    pub params: Vec<Param>,
    pub bindings: Vec<Binding>,
    /// Non-fatal notes, e.g. a binding that shadows a key of the table.
    pub warnings: Vec<String>,
    ast: AST,
    pub surfaces: Vec<Surface>,
    pub timeline: Timeline,
    /// Self-contained GLSL: the prelude, this script's param uniforms, and every translated
    /// function (what `relief transpile` prints).
    pub glsl: String,
    /// Only the translated functions (what a [`ScriptSet`] joins into `surfaces.glsl`).
    functions: String,
    /// The most operations one Rhai call of this script has used so far (load included).
    operations: Arc<AtomicU64>,
}

impl std::fmt::Debug for Script {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Script")
            .field("file", &self.file)
            .field("surfaces", &self.surfaces)
            .finish()
    }
}

impl Script {
    /// The most Rhai operations one call of this script has used so far: the load's run,
    /// a CPU evaluation, a closure (never more than [`MAX_OPERATIONS`]).
    pub fn peak_operations(&self) -> u64 {
        self.operations.load(Ordering::Relaxed)
    }
}

/// What a closure did besides changing the scene.
#[derive(Debug, Default)]
pub struct Called {
    pub effects: Vec<Effect>,
    /// Timeline actions it asked for: (seconds from now, action, position).
    pub actions: Vec<(f64, Action, Position)>,
    /// Asserts that ran and held.
    pub asserts: usize,
}

#[cfg(test)]
mod tests;
