//! Loading a script: the run of its top level, which collects its `param`, `bind` and
//! `surface` calls (and, through [`super::api`], its timeline), then translates the surfaces.

use super::api;
use super::sandbox::{engine, innermost, message, number, position_error};
use super::translate::{self, TranslateError, Translator};
use super::{Binding, Param, Script, ScriptError, Slot, Surface, Values};
use crate::scene::Key;
use rhai::{Dynamic, EvalAltResult, FnPtr, Position};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

impl Script {
    /// Compiles and runs a script, collecting its surfaces and translating them to GLSL.
    pub fn load(file: &str, source: &str) -> Result<Script, ScriptError> {
        Self::load_with_prefix(file, source, "", &[], &Arc::default())
    }

    /// [`Script::load`], and the most Rhai operations one call of the load used, also when
    /// it failed (the sandbox stops a call at [`super::MAX_OPERATIONS`]).
    pub fn load_counted(file: &str, source: &str) -> (Result<Script, ScriptError>, u64) {
        let operations: Arc<AtomicU64> = Arc::default();
        let result = Self::load_with_prefix(file, source, "", &[], &operations);
        (result, operations.load(Ordering::Relaxed))
    }

    /// `known` are the params of the scripts loaded before this one.
    pub(super) fn load_with_prefix(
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
        let params = register_param(&mut engine, &values);
        let slot: Slot = Arc::default();
        let recorder: api::TimelineSlot = Arc::default();
        api::register(&mut engine, &slot, &recorder);
        let binds = register_collector(&mut engine, "bind");
        let found = register_collector(&mut engine, "surface");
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
        let surfaces = translate_surfaces(file, &mut translator, found)?;
        let binds = binds.lock().map(|l| l.clone()).unwrap_or_default();
        let (bindings, warnings) = bindings(file, binds)?;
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
}

/// `uniform float rp_NAME;` for each param.
pub(super) fn uniform_declarations(params: &[Param]) -> String {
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

/// A call's name argument, the function it was given, and where it was called.
type Named = Vec<(String, FnPtr, Position)>;

/// `param(name, default, min, max)`: declares a slider, known to the scripts as a variable
/// from its call on (its value is the default while loading).
fn register_param(engine: &mut rhai::Engine, values: &Values) -> Arc<Mutex<Vec<Param>>> {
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
    params
}

/// `call(name, f)` (`bind` and `surface`): collected while the script loads, checked after.
fn register_collector(engine: &mut rhai::Engine, call: &str) -> Arc<Mutex<Named>> {
    let found: Arc<Mutex<Named>> = Arc::default();
    let sink = found.clone();
    engine.register_fn(
        call,
        move |ctx: rhai::NativeCallContext, name: &str, f: FnPtr| {
            if let Ok(mut list) = sink.lock() {
                list.push((name.to_string(), f, ctx.call_position()));
            }
        },
    );
    found
}

/// Each `surface(name, f)`, its function translated to GLSL.
fn translate_surfaces(
    file: &str,
    translator: &mut Translator,
    found: Named,
) -> Result<Vec<Surface>, ScriptError> {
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
    Ok(surfaces)
}

/// Each `bind(key, f)` with its key checked, and a warning for each that shadows the key
/// table.
fn bindings(file: &str, binds: Named) -> Result<(Vec<Binding>, Vec<String>), ScriptError> {
    let mut bindings = Vec::new();
    let mut warnings = Vec::new();
    for (name, f, pos) in binds {
        let key = Key::parse_bindable(&name).ok_or_else(|| {
            position_error(
                file,
                pos,
                format!(
                    "bind({name:?}): not a key (a letter, a digit or a key name such as PAGEUP)"
                ),
            )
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
    Ok((bindings, warnings))
}
