//! Rhai scenes (in progress): a sandboxed engine, `surface(name, f)` registrations, the
//! CPU evaluation of each surface, and its GLSL translation ([`translate`]).
//!
//! Scripts are data producers: this module never touches GL.

pub mod api;
pub mod player;
pub mod timeline;
pub mod translate;

use crate::scene::{Effect, Key, Scene};
use api::{Host, Link, Reply, Request, Session, Slot};
use rhai::{Dynamic, Engine, EvalAltResult, FnPtr, OptimizationLevel, Position, Scope, AST};
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, RwLock};
use timeline::{Action, Timeline};
use translate::{TranslateError, Translator};

/// Per-call operation budget: an infinite loop stops long before 100 ms.
pub const MAX_OPERATIONS: u64 = 200_000;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: error: {message}", place(file, *line, *col))]
pub struct ScriptError {
    pub file: String,
    pub line: usize,
    pub col: usize,
    pub message: String,
}

/// `file:line:col`, or just `file` for errors that have no position (a file not found).
fn place(file: &str, line: usize, col: usize) -> String {
    if line == 0 {
        file.to_string()
    } else {
        format!("{file}:{line}:{col}")
    }
}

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

impl std::fmt::Debug for Script {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Script")
            .field("file", &self.file)
            .field("surfaces", &self.surfaces)
            .finish()
    }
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

/// The error inside nested function calls: its position is where the problem is.
fn innermost(e: &EvalAltResult) -> &EvalAltResult {
    match e {
        EvalAltResult::ErrorInFunctionCall(_, _, inner, _) => innermost(inner),
        other => other,
    }
}

fn message(e: &EvalAltResult) -> String {
    let e = innermost(e);
    if let EvalAltResult::ErrorTooManyOperations(_) = e {
        return format!(
            "too many operations (more than {MAX_OPERATIONS} in one call): an endless loop?"
        );
    }
    // Rhai appends " (line L, position C)"; the position is reported separately.
    let text = e.to_string();
    let text = match text.rfind(" (line ") {
        Some(i) => text[..i].to_string(),
        None => text,
    };
    // Errors from relief's own functions and `throw` need no "Runtime error" label, and an
    // error is one line, even when a thrown string has line breaks.
    let text = text.strip_prefix("Runtime error: ").unwrap_or(&text);
    text.split(['\n', '\r'])
        .filter(|l| !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join(" / ")
}

pub(crate) fn position_error(file: &str, pos: Position, message: String) -> ScriptError {
    ScriptError {
        file: file.to_string(),
        line: pos.line().unwrap_or(0),
        col: pos.position().unwrap_or(0),
        message,
    }
}

pub(crate) fn number(v: &Dynamic) -> Result<f64, Box<EvalAltResult>> {
    v.as_float()
        .or_else(|_| v.as_int().map(|i| i as f64))
        .map_err(|t| format!("expected a number, got {t}").into())
}

/// A sandboxed engine: no modules, no eval, bounded operations, depth and sizes, and the
/// math built-ins with GLSL's float semantics (so CPU and GPU agree).
pub fn engine(values: Values) -> Engine {
    let mut e = Engine::new();
    e.set_optimization_level(OptimizationLevel::None);
    e.set_max_operations(MAX_OPERATIONS);
    e.set_max_call_levels(32);
    e.set_max_expr_depths(64, 32);
    e.set_max_string_size(10_000);
    e.set_max_array_size(10_000);
    e.set_max_map_size(1_000);
    e.disable_symbol("eval");
    // Registered operators must win over the built-in integer ones.
    e.set_fast_operators(false);
    // Integer literals are floats in GLSL: make integer division and powers float too.
    e.register_fn("/", |a: i64, b: i64| a as f64 / b as f64);
    e.register_fn("**", |a: i64, b: i64| (a as f64).powf(b as f64));
    macro_rules! unary {
        ($($name:literal => $f:expr),* $(,)?) => {$(
            e.register_fn($name, |a: Dynamic| -> Result<f64, Box<EvalAltResult>> {
                let f: fn(f64) -> f64 = $f;
                Ok(f(number(&a)?))
            });
        )*};
    }
    unary! {
        "sin" => f64::sin, "cos" => f64::cos, "tan" => f64::tan, "asin" => f64::asin,
        "acos" => f64::acos, "atan" => f64::atan, "sinh" => f64::sinh, "cosh" => f64::cosh,
        "tanh" => f64::tanh, "exp" => f64::exp, "ln" => f64::ln, "log" => f64::log10,
        "sqrt" => f64::sqrt, "abs" => f64::abs,
        "sign" => |v| if v > 0.0 { 1.0 } else if v < 0.0 { -1.0 } else { 0.0 },
        "floor" => f64::floor, "ceil" => f64::ceil, "fract" => |v| v - v.floor(),
    }
    macro_rules! binary {
        ($($name:literal => $f:expr),* $(,)?) => {$(
            e.register_fn($name, |a: Dynamic, b: Dynamic| -> Result<f64, Box<EvalAltResult>> {
                let f: fn(f64, f64) -> f64 = $f;
                Ok(f(number(&a)?, number(&b)?))
            });
        )*};
    }
    binary! {
        "atan" => f64::atan2, "atan2" => f64::atan2, "min" => f64::min, "max" => f64::max,
        "pow" => f64::powf, "step" => |edge, v| if v < edge { 0.0 } else { 1.0 },
    }
    macro_rules! ternary {
        ($($name:literal => $f:expr),* $(,)?) => {$(
            e.register_fn($name, |a: Dynamic, b: Dynamic, c: Dynamic| -> Result<f64, Box<EvalAltResult>> {
                let f: fn(f64, f64, f64) -> f64 = $f;
                Ok(f(number(&a)?, number(&b)?, number(&c)?))
            });
        )*};
    }
    ternary! {
        "clamp" => |v, lo, hi| v.max(lo).min(hi),
        "mix" => |a, b, t| a + (b - a) * t,
        "smoothstep" => |e0, e1, v| { let t = ((v - e0) / (e1 - e0)).clamp(0.0, 1.0); t * t * (3.0 - 2.0 * t) },
    }
    // Volatile in name only (stable in 1.27): resolves the names every surface may read.
    #[allow(deprecated)]
    e.on_var(move |name, _, _| {
        Ok(match name {
            "PI" => Some(Dynamic::from_float(std::f64::consts::PI)),
            "E" => Some(Dynamic::from_float(std::f64::consts::E)),
            _ => values
                .read()
                .ok()
                .and_then(|v| v.get(name).copied())
                .map(Dynamic::from_float),
        })
    });
    e
}

impl Script {
    /// Compiles and runs a script, collecting its surfaces and translating them to GLSL.
    pub fn load(file: &str, source: &str) -> Result<Script, ScriptError> {
        Self::load_with_prefix(file, source, "", &[], &Arc::default())
    }

    /// [`Script::load`], and the most Rhai operations one call of the load used, also when
    /// it failed (the sandbox stops a call at [`MAX_OPERATIONS`]).
    pub fn load_counted(file: &str, source: &str) -> (Result<Script, ScriptError>, u64) {
        let operations: Arc<AtomicU64> = Arc::default();
        let result = Self::load_with_prefix(file, source, "", &[], &operations);
        (result, operations.load(Ordering::Relaxed))
    }

    /// The most Rhai operations one call of this script has used so far: the load's run,
    /// a CPU evaluation, a closure (never more than [`MAX_OPERATIONS`]).
    pub fn peak_operations(&self) -> u64 {
        self.operations.load(Ordering::Relaxed)
    }

    /// `known` are the params of the scripts loaded before this one.
    fn load_with_prefix(
        file: &str,
        source: &str,
        prefix: &str,
        known: &[Param],
        operations: &Arc<AtomicU64>,
    ) -> Result<Script, ScriptError> {
        let values: Values = Arc::default();
        if let Ok(mut v) = values.write() {
            v.insert("time".into(), 0.0);
            for p in known {
                v.insert(p.name.clone(), p.default);
            }
        }
        let mut engine = engine(values.clone());
        // The sandbox stops a call at MAX_OPERATIONS; the peak shows what calls really use.
        let operations = operations.clone();
        let peak = operations.clone();
        engine.on_progress(move |ops| {
            peak.fetch_max(ops, Ordering::Relaxed);
            None
        });
        let params: Arc<Mutex<Vec<Param>>> = Arc::default();
        let (param_sink, param_values) = (params.clone(), values.clone());
        engine.register_fn(
            "param",
            move |name: &str,
                  default: Dynamic,
                  min: Dynamic,
                  max: Dynamic|
                  -> Result<f64, Box<EvalAltResult>> {
                let (default, min, max) = (number(&default)?, number(&min)?, number(&max)?);
                let valid = name
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                    && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                if !valid {
                    return Err(
                        format!("param {name:?}: a name of letters, digits and _ please").into(),
                    );
                }
                if !(min <= default && default <= max) {
                    return Err(format!(
                        "param {name:?}: the default {default} is outside [{min}, {max}]"
                    )
                    .into());
                }
                if let Ok(mut list) = param_sink.lock() {
                    if !list.iter().any(|p| p.name == name) {
                        list.push(Param {
                            name: name.to_string(),
                            default,
                            min,
                            max,
                        });
                    }
                }
                if let Ok(mut v) = param_values.write() {
                    v.insert(name.to_string(), default);
                }
                Ok(default)
            },
        );
        let slot: Slot = Arc::default();
        let recorder: api::Recorder = Arc::default();
        api::register(&mut engine, &slot, &recorder);
        let binds: Arc<Mutex<Vec<(String, FnPtr, Position)>>> = Arc::default();
        let bind_sink = binds.clone();
        engine.register_fn(
            "bind",
            move |ctx: rhai::NativeCallContext, key: &str, f: FnPtr| {
                if let Ok(mut list) = bind_sink.lock() {
                    list.push((key.to_string(), f, ctx.call_position()));
                }
            },
        );
        let found: Arc<Mutex<Vec<(String, FnPtr, Position)>>> = Arc::default();
        let sink = found.clone();
        engine.register_fn(
            "surface",
            move |ctx: rhai::NativeCallContext, name: &str, f: FnPtr| {
                if let Ok(mut list) = sink.lock() {
                    list.push((name.to_string(), f, ctx.call_position()));
                }
            },
        );
        let ast = engine.compile(source).map_err(|e| {
            position_error(
                file,
                e.position(),
                e.to_string()
                    .split(" (line ")
                    .next()
                    .unwrap_or_default()
                    .to_string(),
            )
        })?;
        engine
            .run_ast(&ast)
            .map_err(|e| position_error(file, innermost(&e).position(), message(&e)))?;
        let found = found.lock().map(|l| l.clone()).unwrap_or_default();
        let params = params.lock().map(|l| l.clone()).unwrap_or_default();
        let names = known.iter().chain(&params).map(|p| p.name.clone());
        let mut translator = Translator::new(&ast, prefix, names);
        let mut surfaces = Vec::new();
        for (name, f, pos) in found {
            if f.is_curried() {
                return Err(position_error(file, pos, format!("surface {name:?}: a closure that captures variables can't be translated to GLSL")));
            }
            let glsl = translator.function(f.fn_name(), 2, pos).map_err(
                |TranslateError { line, col, message }| ScriptError {
                    file: file.to_string(),
                    line,
                    col,
                    message,
                },
            )?;
            surfaces.push(Surface {
                name,
                function: f.fn_name().to_string(),
                inlined_bytes: translator.inlined_bytes(&glsl),
                glsl,
            });
        }
        let mut bindings = Vec::new();
        let mut warnings = Vec::new();
        for (name, f, pos) in binds.lock().map(|l| l.clone()).unwrap_or_default() {
            let key = Key::parse_bindable(&name).ok_or_else(|| {
                position_error(file, pos, format!("bind({name:?}): not a key (a letter, a digit or a key name such as PAGEUP)"))
            })?;
            if key.in_table() {
                warnings.push(format!(
                    "{file}:{}:{}: warning: bind({name:?}) shadows the key table's {:?} (the binding wins)",
                    pos.line().unwrap_or(0),
                    pos.position().unwrap_or(0),
                    key.to_string()
                ));
            }
            bindings.push(Binding { key, f });
        }
        let functions = translator.source();
        let timeline = recorder.lock().map(|t| t.clone()).unwrap_or_default();
        Ok(Script {
            timeline,
            file: file.to_string(),
            glsl: format!(
                "{}{}\n{functions}",
                translate::PRELUDE,
                uniform_declarations(&params)
            ),
            functions,
            operations,
            engine,
            values,
            slot,
            bindings,
            warnings,
            params,
            ast,
            surfaces,
        })
    }

    /// Calls a closure of this script on `scene`, all or nothing. With a `host`, the closure
    /// runs on a helper thread while this (the GL) thread answers its `probe`/`height` calls.
    pub fn call(
        &self,
        f: &FnPtr,
        scene: &mut Scene,
        host: Option<&mut dyn Host>,
    ) -> Result<Called, ScriptError> {
        let run = || {
            f.call::<Dynamic>(&self.engine, &self.ast, ())
                .map_err(|e| position_error(&self.file, innermost(&e).position(), message(&e)))
        };
        let mut session = Session {
            scene: scene.clone(),
            effects: Vec::new(),
            actions: Vec::new(),
            asserts: 0,
            link: None,
        };
        let result = match host {
            None => {
                self.open(session);
                run()
            }
            Some(host) => {
                let (requests, served) = std::sync::mpsc::channel();
                let (answer, replies) = std::sync::mpsc::channel();
                session.link = Some(Link {
                    requests: requests.clone(),
                    replies,
                });
                self.open(session);
                std::thread::scope(|threads| {
                    let worker = threads.spawn(move || {
                        // Done is sent however the closure ends, so this thread never waits
                        // on a worker that is gone.
                        struct Finish(std::sync::mpsc::Sender<Request>);
                        impl Drop for Finish {
                            fn drop(&mut self) {
                                let _ = self.0.send(Request::Done);
                            }
                        }
                        let _finish = Finish(requests);
                        run()
                    });
                    while let Ok(request) = served.recv() {
                        let reply = match request {
                            Request::Probe(scene, px, py) => {
                                Reply::Probe(host.probe(&scene, px, py))
                            }
                            Request::Height(scene, x, y) => {
                                Reply::Height(host.height(&scene, x, y))
                            }
                            Request::Done => break,
                        };
                        if answer.send(reply).is_err() {
                            break;
                        }
                    }
                    worker.join().unwrap_or_else(|_| {
                        Err(position_error(
                            &self.file,
                            Position::NONE,
                            "the script thread failed".into(),
                        ))
                    })
                })
            }
        };
        let finished = self.slot.lock().ok().and_then(|mut s| s.take());
        let _ = result?;
        Ok(match finished {
            Some(session) => {
                *scene = session.scene;
                Called {
                    effects: session.effects,
                    actions: session.actions,
                    asserts: session.asserts,
                }
            }
            None => Called::default(),
        })
    }

    fn open(&self, session: Session) {
        if let Ok(mut slot) = self.slot.lock() {
            *slot = Some(session);
        }
    }

    /// Sets a value that surfaces read by name (a param, or `time`).
    pub fn set_value(&self, name: &str, value: f64) {
        if let Ok(mut v) = self.values.write() {
            v.insert(name.to_string(), value);
        }
    }

    /// Evaluates surface `index` at (x, y) on the CPU, with the Rhai interpreter.
    pub fn eval(&self, index: usize, x: f64, y: f64) -> Result<f64, ScriptError> {
        let Some(s) = self.surfaces.get(index) else {
            return Err(position_error(
                &self.file,
                Position::NONE,
                format!(
                    "no surface {index} (the script has {})",
                    self.surfaces.len()
                ),
            ));
        };
        let v: Dynamic = self
            .engine
            // The top-level statements ran once at load; don't re-run them for every call.
            .call_fn_with_options(
                rhai::CallFnOptions::new().eval_ast(false),
                &mut Scope::new(),
                &self.ast,
                &s.function,
                (x, y),
            )
            .map_err(|e| position_error(&self.file, innermost(&e).position(), message(&e)))?;
        number(&v).map_err(|e| position_error(&self.file, Position::NONE, message(&e)))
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

/// `uniform float rp_NAME;` for each param.
fn uniform_declarations(params: &[Param]) -> String {
    params
        .iter()
        .map(|p| {
            format!(
                "uniform float {};\n",
                crate::uniforms::param_uniform(&p.name)
            )
        })
        .collect()
}

/// All the surfaces of a workspace's scripts, in order, as one GLSL include.
#[derive(Debug)]
pub struct ScriptSet {
    /// `names[0]` is the flat surface; `names[i]` is `Fct(i, p)`.
    pub names: Vec<String>,
    /// `surfaces.glsl`: the translated functions and `float Fct(int index, vec2 p)`.
    pub glsl: String,
    pub scripts: Vec<Script>,
    /// Every script's params, first declaration of a name wins.
    pub params: Vec<Param>,
}

impl ScriptSet {
    /// The default scene of `width`×`height` with these scripts' surfaces, params and
    /// bindings, knowing `texture_count` textures.
    pub fn scene(&self, width: u32, height: u32, texture_count: usize) -> Scene {
        use crate::scene::Command;
        let mut scene = Scene::default();
        scene.apply(Command::Surfaces(self.names.clone()));
        scene.apply(Command::Params(self.param_values()));
        scene.apply(Command::Bindings(self.bound_keys()));
        scene.apply(Command::Resize { width, height });
        scene.apply(Command::TextureCount(texture_count));
        scene
    }

    /// The frame size the scripts ask for with `size(w, h)` (the last one wins).
    pub fn size(&self) -> Option<(u32, u32)> {
        self.scripts.iter().rev().find_map(|s| s.timeline.size)
    }

    /// The params as the scene holds them, at their defaults.
    pub fn param_values(&self) -> Vec<crate::scene::ParamValue> {
        self.params
            .iter()
            .map(|p| crate::scene::ParamValue {
                name: p.name.clone(),
                value: p.default,
                min: p.min,
                max: p.max,
            })
            .collect()
    }

    /// Loads `(file, source)` scripts in order; the first error stops it.
    pub fn load(files: &[(String, String)]) -> Result<ScriptSet, ScriptError> {
        let mut names = vec!["flat".to_string()];
        let mut glsl = String::from(
            "// Generated by relief from the workspace's scripts: do not edit.\nuniform float uTime;\n",
        );
        glsl.push_str(translate::PRELUDE);
        let mut cases = String::new();
        let mut scripts = Vec::new();
        let mut params: Vec<Param> = Vec::new();
        for (i, (file, source)) in files.iter().enumerate() {
            let script =
                Script::load_with_prefix(file, source, &i.to_string(), &params, &Arc::default())?;
            for p in &script.params {
                if !params.iter().any(|q| q.name == p.name) {
                    params.push(p.clone());
                }
            }
            glsl.push_str(&format!("\n// from {file}\n{}", script.functions));
            for s in &script.surfaces {
                cases.push_str(&format!(
                    "    if (index == {}) return {}(p.x, p.y);\n",
                    names.len(),
                    s.glsl
                ));
                names.push(s.name.clone());
            }
            scripts.push(script);
        }
        glsl.push_str(&format!(
            "\nfloat Fct(int index, vec2 p) {{\n{cases}    return 0.0;\n}}\n"
        ));
        let uniforms = uniform_declarations(&params);
        let glsl = glsl.replacen(
            "uniform float uTime;\n",
            &format!("uniform float uTime;\n{uniforms}"),
            1,
        );
        Ok(ScriptSet {
            names,
            glsl,
            scripts,
            params,
        })
    }

    /// Sets a param (or `time`) for the CPU evaluation of every script.
    pub fn set_value(&self, name: &str, value: f64) {
        for s in &self.scripts {
            s.set_value(name, value);
        }
    }

    /// Every key some script binds.
    pub fn bound_keys(&self) -> Vec<Key> {
        self.scripts
            .iter()
            .flat_map(|s| s.bindings.iter().map(|b| b.key))
            .collect()
    }

    /// Warnings of every script (bindings that shadow the key table).
    pub fn warnings(&self) -> Vec<String> {
        self.scripts
            .iter()
            .flat_map(|s| s.warnings.iter().cloned())
            .collect()
    }

    /// A key press: the last script that binds `key` runs it (all or nothing: an error
    /// leaves the scene unchanged), else the key table does.
    pub fn press(&self, key: Key, scene: &mut Scene) -> Result<Vec<Effect>, ScriptError> {
        self.press_with(key, scene, None)
    }

    /// [`ScriptSet::press`] with a renderer for the binding's `probe`/`height`.
    pub fn press_with(
        &self,
        key: Key,
        scene: &mut Scene,
        host: Option<&mut dyn Host>,
    ) -> Result<Vec<Effect>, ScriptError> {
        for s in self.scripts.iter().rev() {
            if let Some(binding) = s.bindings.iter().rev().find(|b| b.key == key) {
                return s.call(&binding.f, scene, host).map(|done| done.effects);
            }
        }
        Ok(vec![scene.apply(crate::scene::Command::Key(key))])
    }

    /// Evaluates surface `index` (as `Fct(index, p)` numbers them) on the CPU.
    pub fn eval(&self, index: usize, x: f64, y: f64) -> Result<f64, ScriptError> {
        if index == 0 {
            return Ok(0.0);
        }
        let mut k = index - 1;
        for script in &self.scripts {
            if k < script.surfaces.len() {
                return script.eval(k, x, y);
            }
            k -= script.surfaces.len();
        }
        Ok(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::functions;

    const SURFACES: &str = include_str!("../../scripts/surfaces.rhai");

    #[test]
    fn the_course_functions_evaluate_as_the_reference_does() {
        let s = Script::load("scripts/surfaces.rhai", SURFACES).unwrap_or_else(|e| panic!("{e}"));
        let names: Vec<&str> = s.surfaces.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, &functions::NAMES[1..]);
        for (i, _) in names.iter().enumerate() {
            for &(x, y) in &[
                (0.3, -0.7),
                (1.5, 1.2),
                (-1.9, 0.4),
                (0.0, 0.0),
                (2.0, -2.0),
            ] {
                let cpu = s.eval(i, x, y).unwrap();
                let reference = functions::eval(i + 1, x as f32, y as f32) as f64;
                assert!(
                    (cpu - reference).abs() < 1e-5,
                    "{} at ({x}, {y}): {cpu} vs {reference}",
                    names[i]
                );
            }
        }
        assert!(
            s.glsl.contains("float rf_saddle_2(float r_x, float r_y)"),
            "{}",
            s.glsl
        );
    }

    fn error_of(src: &str) -> ScriptError {
        match Script::load("t.rhai", src) {
            Ok(_) => panic!("expected an error for:\n{src}"),
            Err(e) => e,
        }
    }

    #[test]
    fn untranslatable_code_is_an_error_at_its_position() {
        let e = error_of("fn f(x, y) { let s = \"ab\"; s.len() }\nsurface(\"s\", f);");
        assert_eq!((e.line, e.col), (1, 22), "{e}");
        assert!(e.message.contains("strings can't be translated"), "{e}");
        let e = error_of("fn f(x, y) {\n    let s = x;\n    s.len()\n}\nsurface(\"s\", f);");
        assert_eq!(
            e.to_string(),
            "t.rhai:3:6: error: `s.len()` can't be translated to GLSL"
        );
        let e = error_of("fn f(x, y) {\n    f(y, x)\n}\nsurface(\"r\", f);");
        assert_eq!(e.line, 2, "{e}");
        assert!(e.message.contains("recursion"), "{e}");
        let e = error_of("fn f(x, y) {\n  let a = [1, 2];\n  x\n}\nsurface(\"a\", f);");
        assert_eq!((e.line, e.message.contains("arrays")), (2, true), "{e}");
        let e = error_of("fn f(x, y) { x +* y }");
        assert_eq!(e.line, 1, "a syntax error has a position: {e}");
        // An endless loop stops with the line of the call that ran it (rhai 1.27 counts
        // operations per call, not per statement inside it).
        let e = error_of("fn f(x, y) { let i = 0; loop { i += 1; } }\nf(1.0, 2.0);");
        assert!(e.message.contains("an endless loop?"), "{e}");
        assert_eq!(e.line, 2, "{e}");
        let e = error_of("let i = 0;\nloop { i += 1; }");
        assert_eq!((e.line, e.col), (2, 13), "{e}");
    }

    #[test]
    fn the_sandbox_refuses_and_bounds() {
        let e = error_of("let a = [];\nfor i in 0..100000 { a.push(i); }");
        assert_eq!(e.line, 2, "{e}");
        assert!(e.message.contains("Size of array"), "{e}");
        let e = error_of("let s = \"x\";\nfor i in 0..20 { s += s; }");
        assert!(e.message.contains("Length of string"), "{e}");
        let e = error_of("surface(\"s\", |x, y| x);\nthrow \"boom\";");
        assert_eq!((e.line, e.message.as_str()), (2, "boom"), "{e}");
        let e = error_of("let v = nothing_here(1);");
        assert_eq!(e.line, 1, "{e}");
        assert!(e.message.contains("nothing_here"), "{e}");
        let e = error_of("let v = eval(\"1 + 1\");");
        assert!(e.message.contains("eval"), "{e}");
        let e = error_of("import \"os\" as os;");
        assert_eq!(e.line, 1, "{e}");
        let e = error_of("fn f(n) { f(n + 1) }\nf(0);");
        assert!(
            e.message.contains("Stack overflow") || e.message.contains("call"),
            "{e}"
        );
    }

    #[test]
    fn params_are_uniforms_on_the_gpu_and_values_on_the_cpu() {
        let src = "param(\"height\", 0.5, 0, 2);\nsurface(\"p\", |x, y| height * x);";
        let set =
            ScriptSet::load(&[("p.rhai".into(), src.into())]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            set.params,
            vec![Param {
                name: "height".into(),
                default: 0.5,
                min: 0.0,
                max: 2.0
            }]
        );
        assert!(
            set.glsl.contains("uniform float rp_height;"),
            "{}",
            set.glsl
        );
        assert!(set.glsl.contains("(rp_height * r_x)"), "{}", set.glsl);
        assert_eq!(set.eval(1, 2.0, 0.0).unwrap(), 1.0);
        set.set_value("height", 1.5);
        assert_eq!(set.eval(1, 2.0, 0.0).unwrap(), 3.0);
        let e = error_of("param(\"h\", 5, 0, 1);");
        assert!(e.message.contains("outside [0, 1]"), "{e}");
        assert_eq!(e.line, 1);
        let e = error_of("param(\"two words\", 0, 0, 1);");
        assert!(e.message.contains("letters, digits"), "{e}");
    }

    #[test]
    fn bindings_press_set_get_and_move_the_camera() {
        let src = "bind(\"b\", || {\n    press(\"f\");\n    set(\"z_scale\", get(\"z_scale\") * 2);\n    camera(10, 45, 12);\n});\nbind(\"g\", || press(\"x\"));\nbind(\"m\", || set(\"tess_inner\", 99));\n";
        let set =
            ScriptSet::load(&[("k.rhai".into(), src.into())]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            set.bound_keys(),
            vec![Key::Char('b'), Key::Char('g'), Key::Char('m')]
        );
        assert_eq!(
            set.warnings(),
            vec![
                "k.rhai:6:1: warning: bind(\"g\") shadows the key table's \"g\" (the binding wins)"
                    .to_string()
            ]
        );
        let mut scene = Scene::default();
        set.press(Key::Char('b'), &mut scene).unwrap();
        assert_eq!((scene.function, scene.z_scale), (2, 2.0));
        assert_eq!(
            (scene.camera.theta, scene.camera.phi, scene.camera.dist),
            (10.0, 45.0, 12.0)
        );
        set.press(Key::Char('g'), &mut scene).unwrap();
        assert!(
            !scene.axes && !scene.wireframe,
            "g runs the binding (axes off), not wireframe"
        );
        let before = scene.clone();
        let e = set.press(Key::Char('m'), &mut scene).unwrap_err();
        assert!(
            e.to_string().starts_with("k.rhai:7:") && e.message.contains("out of range"),
            "{e}"
        );
        assert_eq!(scene, before, "a failing binding changes nothing");
        set.press(Key::Char('f'), &mut scene).unwrap();
        assert_eq!(scene.function, 3, "unbound keys use the table");
        let e = error_of("bind(\"??\", || 1);");
        assert!(e.message.contains("not a key"), "{e}");
        let e = error_of("get(\"z_scale\");");
        assert!(e.message.contains("inside at() and bind()"), "{e}");
    }

    #[test]
    fn closures_loops_and_branches_translate() {
        let src = r#"
            fn bump(v) { if v > 0.0 { v * v } else { 0.0 } }
            surface("loop", |x, y| {
                let s = 0.0;
                for i in 0..4 { s += bump(x - i / 2) * 0.25; }
                let t = if y < 0 { -y } else { y };
                s + min(t, 1) + sign(x) * PI / 10
            });
        "#;
        let s = Script::load("t.rhai", src).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.surfaces.len(), 1);
        // i / 2 is a float division, as in GLSL.
        let (x, y) = (1.3f64, -0.4f64);
        let bump = |v: f64| if v > 0.0 { v * v } else { 0.0 };
        let expected: f64 = (0..4).map(|i| bump(x - i as f64 / 2.0) * 0.25).sum::<f64>()
            + 0.4
            + std::f64::consts::PI / 10.0;
        assert!((s.eval(0, x, y).unwrap() - expected).abs() < 1e-12);
        assert!(s.glsl.contains("for (int"), "{}", s.glsl);
    }
}
