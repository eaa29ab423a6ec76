//! GLSL emission: the spelling of names and literals, the built-ins' GLSL names, the prelude
//! of helpers the generated code calls, and the indented body being written.

use super::Ty;

/// Rhai built-in → (GLSL spelling, arity). `log` is base 10 in Rhai, natural in GLSL.
pub const BUILTINS: &[(&str, &str, usize)] = &[
    ("sin", "sin", 1),
    ("cos", "cos", 1),
    ("tan", "tan", 1),
    ("asin", "relief_asin", 1),
    ("acos", "relief_acos", 1),
    ("atan", "atan", 1),
    ("atan", "atan", 2),
    ("atan2", "atan", 2),
    ("sinh", "sinh", 1),
    ("cosh", "cosh", 1),
    ("tanh", "tanh", 1),
    ("exp", "exp", 1),
    ("ln", "log", 1),
    ("log", "relief_log10", 1),
    ("sqrt", "sqrt", 1),
    ("abs", "abs", 1),
    ("sign", "sign", 1),
    ("floor", "floor", 1),
    ("ceil", "ceil", 1),
    ("fract", "fract", 1),
    ("min", "min", 2),
    ("max", "max", 2),
    ("clamp", "clamp", 3),
    ("mix", "mix", 3),
    ("step", "step", 2),
    ("smoothstep", "smoothstep", 3),
    ("pow", "pow", 2),
];

/// GLSL helpers the generated code may call.
/// llvmpipe's asin/acos are approximations good to ~2e-4; these go through atan, which it
/// computes to float precision.
pub const PRELUDE: &str = "float relief_log10(float v) { return log(v) * 0.4342944819032518; }\n\
float relief_asin(float v) { return atan(v, sqrt(max(1.0 - v * v, 0.0))); }\n\
float relief_acos(float v) { return atan(sqrt(max(1.0 - v * v, 0.0)), v); }\n\
float relief_mod(float a, float b) { return a - b * trunc(a / b); }\n";

/// The GLSL name of a script identifier (prefixed, so no GLSL keyword or built-in clashes).
pub fn local_name(name: &str) -> String {
    format!("r_{name}")
}

/// The GLSL function generated for script function `name` with `arity` arguments.
/// Closures get generated names such as `anon$e224…`; GLSL identifiers take only
/// letters, digits and underscores.
pub fn function_name(prefix: &str, name: &str, arity: usize) -> String {
    let clean: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("rf{prefix}_{clean}_{arity}")
}

/// Literal spelling of a float that GLSL reads back exactly.
pub fn float_literal(v: f64) -> String {
    let v = v as f32;
    if v.is_finite() && v == v.trunc() && v.abs() < 1e7 {
        format!("{v:.1}")
    } else {
        format!("{v:e}")
    }
}

/// The body of the GLSL function being written, its scopes, and what the limits count.
pub(super) struct Body {
    pub(super) out: String,
    pub(super) indent: usize,
    /// Variables in scope, with their types (a stack of scopes).
    pub(super) scopes: Vec<Vec<(String, Ty)>>,
    pub(super) temps: usize,
    /// Runs of the loops around the current statement (1 outside any), and the most so far.
    pub(super) loop_scale: u64,
    pub(super) loop_runs: u64,
    /// The inlined size of the functions this body calls, one count per call site.
    pub(super) callees: u64,
}

impl Body {
    pub(super) fn line(&mut self, text: &str) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    pub(super) fn lookup(&self, name: &str) -> Option<Ty> {
        self.scopes
            .iter()
            .rev()
            .find_map(|s| s.iter().rev().find(|(n, _)| n == name).map(|(_, t)| *t))
    }

    pub(super) fn declare(&mut self, name: &str, ty: Ty) {
        if let Some(scope) = self.scopes.last_mut() {
            scope.push((name.to_string(), ty));
        }
    }

    pub(super) fn temp(&mut self) -> String {
        self.temps += 1;
        format!("r_tmp{}", self.temps)
    }
}
