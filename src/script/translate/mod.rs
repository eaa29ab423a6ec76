//! Rhai → GLSL: translates a script function of (x, y) into a GLSL function by walking the
//! Rhai AST (the `internals` feature). Everything is float; comparisons and logic are bool.
//!
//! Supported: float arithmetic (integer literals and loop counters become floats), unary
//! minus, comparisons, `&&` `||` `!`, if/else as statement and as expression, `let`,
//! assignment and compound assignment, the math built-ins of [`BUILTINS`], `PI`, `E`, `time`,
//! the script's params by name, calls to other script functions (no recursion), and `for`
//! loops over constant integer ranges. Anything else is an error at its line:col, never a
//! wrong shader.

mod calls;
mod expr;
mod glsl;
mod stmt;

pub use glsl::{float_literal, function_name, local_name, BUILTINS, PRELUDE};

use rhai::{Position, AST};
use std::collections::{BTreeMap, HashMap, HashSet};

/// How deep calls between script functions may nest, as the engine allows them on the CPU
/// (`set_max_call_levels` in [`crate::script::engine`]). The translator recurses once per
/// level, so a longer chain of helpers must be an error, not a stack overflow.
pub const MAX_CALL_DEPTH: usize = 32;

/// How many times nested `for` loops may run in all, loops in called helpers included. GLSL
/// compilers unroll short loops, so each nested level doubles the compile: deep nests take
/// a driver minutes. The bound keeps a surface's compile short.
pub const MAX_LOOP_RUNS: u64 = 4096;

/// How much GLSL a surface may become once every call is inlined (bytes of function bodies,
/// each call counting its callee's whole inlined size). Drivers inline every call: helpers
/// that each call the next twice double the code per level, and a dozen levels take a
/// driver many seconds to compile. Real surfaces stay far below the bound (the test
/// corpus's surfaces together are a third of it).
pub const MAX_INLINED_BYTES: u64 = 32 * 1024;

/// A translation error at a script position.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{line}:{col}: {message}")]
pub struct TranslateError {
    pub line: usize,
    pub col: usize,
    pub message: String,
}

fn err(pos: Position, message: impl Into<String>) -> TranslateError {
    TranslateError {
        line: pos.line().unwrap_or(0),
        col: pos.position().unwrap_or(0),
        message: message.into(),
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ty {
    Float,
    Bool,
}

impl Ty {
    fn glsl(self) -> &'static str {
        match self {
            Ty::Float => "float",
            Ty::Bool => "bool",
        }
    }
}

/// Translates script functions into GLSL, following calls between them.
pub struct Translator<'a> {
    ast: &'a AST,
    /// Keeps the functions of different scripts apart in one shader.
    prefix: String,
    params: HashSet<String>,
    /// Finished functions, by GLSL name, in dependency order of completion.
    done: BTreeMap<String, (usize, String)>,
    order: usize,
    /// Functions being translated (for recursion detection).
    stack: Vec<String>,
    /// How many times the loops of each finished function run, nested ones multiplied.
    loop_runs: HashMap<String, u64>,
    /// The size of each finished function with every call inlined.
    inlined: HashMap<String, u64>,
}

impl<'a> Translator<'a> {
    pub fn new(
        ast: &'a AST,
        prefix: &str,
        params: impl IntoIterator<Item = String>,
    ) -> Translator<'a> {
        Translator {
            ast,
            prefix: prefix.to_string(),
            params: params.into_iter().collect(),
            done: BTreeMap::new(),
            order: 0,
            stack: Vec::new(),
            loop_runs: HashMap::new(),
            inlined: HashMap::new(),
        }
    }

    /// The size of finished function `glsl` with every call inlined (0 if unknown).
    pub fn inlined_bytes(&self, glsl: &str) -> u64 {
        self.inlined.get(glsl).copied().unwrap_or(0)
    }

    /// All translated functions, callees before callers.
    pub fn source(&self) -> String {
        let mut fns: Vec<&(usize, String)> = self.done.values().collect();
        fns.sort_by_key(|(o, _)| *o);
        fns.iter()
            .map(|(_, t)| t.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }
}

#[cfg(test)]
mod tests;
