//! The CPU evaluation of a script's surfaces, with the values they read by name.

use super::sandbox::{innermost, message, number, position_error};
use super::{Script, ScriptError};
use rhai::{Dynamic, Position, Scope};

impl Script {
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
