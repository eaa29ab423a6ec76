//! The sandboxed engine and its math built-ins, and how Rhai's errors become one-line
//! [`ScriptError`]s at a script position.

use super::Values;
use rhai::{Dynamic, Engine, EvalAltResult, OptimizationLevel, Position};

/// Per-call operation budget: an infinite loop stops long before 100 ms.
pub const MAX_OPERATIONS: u64 = 200_000;
/// How deep script calls may nest (also what stops endless recursion).
pub const MAX_CALL_LEVELS: usize = 32;
/// The largest string (characters), array or BLOB (items) and map (entries) a script makes.
pub const MAX_STRING: usize = 10_000;
pub const MAX_ARRAY: usize = 10_000;
pub const MAX_MAP: usize = 1_000;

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

/// The error inside nested function calls: its position is where the problem is.
pub(super) fn innermost(e: &EvalAltResult) -> &EvalAltResult {
    match e {
        EvalAltResult::ErrorInFunctionCall(_, _, inner, _) => innermost(inner),
        other => other,
    }
}

pub(super) fn message(e: &EvalAltResult) -> String {
    let e = innermost(e);
    if let EvalAltResult::ErrorTooManyOperations(_) = e {
        return format!(
            "too many operations (more than {MAX_OPERATIONS} in one call): an endless loop?"
        );
    }
    if let EvalAltResult::ErrorStackOverflow(_) = e {
        return format!(
            "calls nest deeper than {MAX_CALL_LEVELS}: a function that calls itself without end?"
        );
    }
    if let EvalAltResult::ErrorDataTooLarge(what, _) = e {
        let limit = match what.as_str() {
            w if w.starts_with("Length of string") => format!("{MAX_STRING} characters"),
            w if w.starts_with("Size of object map") => format!("{MAX_MAP} entries"),
            _ => format!("{MAX_ARRAY} items"),
        };
        return format!("{what} too large: scripts are limited to {limit}");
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
    e.set_max_call_levels(MAX_CALL_LEVELS);
    e.set_max_expr_depths(64, 32);
    e.set_max_string_size(MAX_STRING);
    e.set_max_array_size(MAX_ARRAY);
    e.set_max_map_size(MAX_MAP);
    e.disable_symbol("eval");
    // stdout belongs to the verbs (a grading run's child reports on it): a script's print
    // and debug go to stderr, where they cannot pass for relief's own lines.
    e.on_print(|text| eprintln!("{text}"));
    e.on_debug(|text, _, pos| eprintln!("relief: debug at {pos}: {text}"));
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
