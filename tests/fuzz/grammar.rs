//! Script inputs from tokens and the grammar: Rhai's words and punctuation, numbers at
//! the edges, expressions and statements of the translatable subset and just outside it.

use super::*;

/// Rhai's words and punctuation, the API, and numbers at the edges.
pub(crate) const TOKENS: &[&str] = &[
    "fn",
    "let",
    "const",
    "loop",
    "while",
    "do",
    "until",
    "for",
    "in",
    "if",
    "else",
    "return",
    "break",
    "continue",
    "switch",
    "throw",
    "try",
    "catch",
    "import",
    "export",
    "as",
    "private",
    "this",
    "global",
    "Fn",
    "call",
    "curry",
    "eval",
    "true",
    "false",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    "#{",
    ",",
    ";",
    ":",
    "::",
    ".",
    "?.",
    "?[",
    "??",
    "|x, y|",
    "||",
    "|",
    "=>",
    "->",
    "x",
    "y",
    "z",
    "t",
    "s",
    "i",
    "f",
    "g",
    "PI",
    "E",
    "time",
    "h",
    "surface",
    "surface(\"s\",",
    "param",
    "param(\"h\", 0.5, 0, 2);",
    "bind",
    "bind(\"b\",",
    "press",
    "set",
    "get",
    "camera",
    "sin",
    "cos",
    "atan",
    "atan2",
    "exp",
    "ln",
    "log",
    "sqrt",
    "abs",
    "min",
    "max",
    "clamp",
    "mix",
    "step",
    "smoothstep",
    "pow",
    "floor",
    "fract",
    "len",
    "push",
    "+",
    "-",
    "*",
    "/",
    "%",
    "**",
    "==",
    "!=",
    "<",
    "<=",
    ">",
    ">=",
    "&&",
    "&",
    "^",
    "!",
    "=",
    "+=",
    "-=",
    "*=",
    "/=",
    "%=",
    "**=",
    "<<",
    ">>",
    "..",
    "..=",
    "0",
    "1",
    "2",
    "0.5",
    "1.0",
    "-1",
    "1e308",
    "1e309",
    "-1e309",
    "1e-320",
    "0.0 / 0.0",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "4294967296",
    "2147483648",
    "0x7fffffffffffffff",
    "0b1",
    "0o7",
    "1_000",
    "1.",
    ".5",
    "NaN",
    "inf",
    "\"s\"",
    "\"\"",
    "'c'",
    "`t ${x}`",
    "\"a\\nb\"",
    "throw \"two\\nlines\";",
    "//",
    "/*",
    "*/",
    "\n",
    "\t",
    "\\",
    "#",
    "@",
    "$",
    "?",
];

pub(crate) fn token_soup() -> impl Strategy<Value = String> {
    let soup = prop::collection::vec(prop::sample::select(TOKENS), 0..60).prop_map(|t| t.join(" "));
    (soup, 0..4usize).prop_map(|(body, wrap)| match wrap {
        0 => body,
        1 => format!("surface(\"s\", |x, y| {{\n{body}\n}});\n"),
        2 => format!("fn f(x, y) {{\n{body}\n}}\nsurface(\"f\", f);\n"),
        _ => format!("param(\"h\", 0.5, 0, 2);\nsurface(\"s\", |x, y| {body});\n"),
    })
}

pub(crate) fn random_text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..300)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        "[ -~\n\t]{0,300}",
        any::<String>(),
    ]
}

/// Numbers as a script may spell them, ordinary and extreme.
pub(crate) fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0u32..100).prop_map(|n| n.to_string()),
        4 => (-100.0f64..100.0).prop_map(|v| format!("{v:?}")),
        1 => any::<i64>().prop_map(|n| n.to_string()),
        1 => any::<f64>().prop_map(|v| format!("{v:?}")),
        1 => prop::sample::select(vec![
            "1e308", "1e309", "1e-320", "0.0", "-0.0", "9223372036854775807", "4294967296",
            "2147483647", "2147483648", "1e38", "3.4028236e38", "0.000001", "1_000_000",
        ])
        .prop_map(str::to_string),
    ]
}

const BUILTIN_NAMES: &[&str] = &[
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "sinh",
    "cosh",
    "tanh",
    "exp",
    "ln",
    "log",
    "sqrt",
    "abs",
    "sign",
    "floor",
    "ceil",
    "fract",
    "min",
    "max",
    "clamp",
    "mix",
    "step",
    "smoothstep",
    "pow",
    "g",
    "len",
    "nothing",
];

/// Expressions of (x, y) from the translatable subset and just outside it.
fn expr() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        3 => prop::sample::select(vec!["x", "y", "PI", "E", "time", "h", "x", "y", "q", "true"])
            .prop_map(str::to_string),
        3 => number(),
    ];
    leaf.prop_recursive(8, 64, 4, |inner| {
        let ops = vec![
            "+", "-", "*", "/", "%", "**", "+", "*", "<", "<=", ">", ">=", "==", "!=", "&&", "||",
        ];
        prop_oneof![
            4 => (inner.clone(), prop::sample::select(ops), inner.clone())
                .prop_map(|(a, op, b)| format!("({a} {op} {b})")),
            3 => (prop::sample::select(BUILTIN_NAMES), prop::collection::vec(inner.clone(), 0..4))
                .prop_map(|(f, args)| format!("{f}({})", args.join(", "))),
            1 => inner.clone().prop_map(|a| format!("-{a}")),
            1 => inner.clone().prop_map(|a| format!("!({a} > 0)")),
            2 => (inner.clone(), inner.clone(), inner.clone(), inner.clone()).prop_map(
                |(a, b, c, d)| format!("if {a} < {b} {{ {c} }} else {{ {d} }}")
            ),
            1 => (inner.clone(), inner.clone())
                .prop_map(|(a, b)| format!("{{ let t = {a}; t * {b} }}")),
        ]
    })
}

/// Statements of a surface body: lets, assignments, loops, branches.
fn stmt() -> impl Strategy<Value = String> {
    let bound = prop_oneof![
        4 => (-10i64..10).prop_map(|n| n.to_string()),
        1 => any::<i64>().prop_map(|n| n.to_string()),
        1 => prop::sample::select(vec![
            "9223372036854775807", "-9223372036854775807", "4096", "4097", "-2147483648",
            "2147483647", "3000000000", "x", "1.5",
        ])
        .prop_map(str::to_string),
    ];
    prop_oneof![
        3 => expr().prop_map(|e| format!("let a = {e};")),
        2 => (prop::sample::select(vec!["=", "+=", "-=", "*=", "/=", "%=", "**="]), expr())
            .prop_map(|(op, e)| format!("s {op} {e};")),
        2 => (bound.clone(), prop::sample::select(vec!["..", "..="]), bound, expr())
            .prop_map(|(lo, r, hi, e)| format!("for i in {lo}{r}{hi} {{ s += {e}; }}")),
        2 => (expr(), expr()).prop_map(|(c, e)| format!("if {c} {{ s = {e}; }}")),
        1 => expr().prop_map(|e| format!("return {e};")),
        1 => Just("let s = 1;".to_string()),
    ]
}

/// A param, a helper and a surface with `body`, as a closure or a named function.
pub(crate) fn surface_script(body: &str, closure: bool) -> String {
    let surface = if closure {
        format!("surface(\"s\", |x, y| {{\n{body}}});\n")
    } else {
        format!("fn surf(x, y) {{\n{body}}}\nsurface(\"s\", surf);\n")
    };
    format!("param(\"h\", 0.5, 0, 2);\nfn g(a, b) {{ a * b + 1.0 }}\n{surface}")
}

/// A whole script: a param, a helper, a surface made of statements and a final expression.
pub(crate) fn grammar_script() -> impl Strategy<Value = String> {
    (prop::collection::vec(stmt(), 0..5), expr(), any::<bool>()).prop_map(|(stmts, e, closure)| {
        let body = format!("    let s = 0.0;\n    {}\n    {e}\n", stmts.join("\n    "));
        surface_script(&body, closure)
    })
}
