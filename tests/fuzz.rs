//! Fuzzing, with proptest and a fixed seed (CI sees the same cases every run): the Rhai → GLSL
//! translator (`Script::load`/`ScriptSet::load`: compile, sandboxed run, translation) and the
//! shader preprocessor (includes, defines, the driver-log parser and its line map).
//!
//! Properties, for every case: no panic; bounded work, counted rather than timed (no Rhai
//! call of a loaded script used more than [`MAX_OPERATIONS`], no surface's GLSL with its
//! calls inlined over [`MAX_INLINED_BYTES`], measured on the text too, no assembled shader
//! over [`shader_pp::MAX_LINES`] lines), with a watchdog that aborts the run as a hang,
//! naming the case, if one has not returned after [`HANG`]; an error is one
//! line that starts with `file:line:col: error: ` (scripts) or `file:line: ` (includes); a
//! script that loads translates to GLSL the driver compiles; an assembled shader maps every
//! line back to the line it came from. Valid scripts still load, and reformatting them
//! (blanks, comments) changes neither their GLSL nor their values.
//!
//! `cargo test --test fuzz -- --nocapture` prints each property's case count and time.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use relief::gpu::headless::Headless;
use relief::gpu::program::StageSource;
use relief::gpu::{Program, Stage};
use relief::script::translate::MAX_INLINED_BYTES;
use relief::script::{Script, ScriptError, ScriptSet, MAX_OPERATIONS};
use relief::shader_pp::{self, Assembled, Columns, Loader, PpError};
use std::collections::HashMap;
use std::fmt::Debug;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A case still running after this is a hang: the watchdog aborts the whole run. Generous
/// (the slowest case takes well under a second): it is there for hangs, not for speed, which
/// the properties bound by counting work instead.
const HANG: Duration = Duration::from_secs(60);

const SURFACES: &str = include_str!("../scripts/surfaces.rhai");
const CORPUS: &str = include_str!("scripts/corpus.rhai");

// ---------------------------------------------------------------------------------------
// The runner: a fixed ChaCha seed per property, no failure files, a watchdog for hangs.

/// The case being run, for the watchdog: (started, property, description).
type Current = Arc<Mutex<Option<(Instant, String)>>>;

fn watchdog(name: &'static str, current: Current, done: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        while !done.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(200));
            if let Ok(c) = current.lock() {
                if let Some((t, case)) = c.as_ref() {
                    if t.elapsed() > HANG {
                        eprintln!(
                            "fuzz: {name}: a case has run for {:?}, a hang; its input:\n{case}",
                            t.elapsed()
                        );
                        std::process::abort();
                    }
                }
            }
        }
    });
}

/// Runs `f` on a thread with the stack of a main thread (8 MiB), where relief loads scripts
/// and shaders, rather than a test thread's 2 MiB: the deepest inputs the sandbox admits
/// fit the former (and are fuzzed), not always the latter in a debug build.
fn on_main_sized_stack(f: impl FnOnce() + Send) {
    std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .stack_size(8 << 20)
            .spawn_scoped(scope, f)
            .unwrap();
        if let Err(panic) = worker.join() {
            std::panic::resume_unwind(panic);
        }
    });
}

/// Runs `cases` cases of `strategy` through `test`, deterministically.
fn fuzz<S>(
    name: &'static str,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S: Strategy,
    S::Value: Debug,
{
    let mut seed = *b"relief fuzz: same cases each run";
    for (i, b) in name.bytes().enumerate() {
        seed[i % 32] = seed[i % 32].wrapping_mul(31).wrapping_add(b);
    }
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 512,
        max_shrink_time: 60_000,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed));
    let current: Current = Arc::default();
    let done = Arc::new(AtomicBool::new(false));
    watchdog(name, current.clone(), done.clone());
    let ran = AtomicUsize::new(0);
    let slowest = Mutex::new(Duration::ZERO);
    let started = Instant::now();
    let result = runner.run(&strategy, |value| {
        let mut case = format!("{value:?}");
        if case.len() > 4000 {
            let mut end = 4000;
            while !case.is_char_boundary(end) {
                end -= 1;
            }
            case.truncate(end);
            case.push('…');
        }
        if let Ok(mut c) = current.lock() {
            *c = Some((Instant::now(), case));
        }
        let t = Instant::now();
        let outcome = test(value);
        let took = t.elapsed();
        ran.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut s) = slowest.lock() {
            *s = (*s).max(took);
        }
        outcome
    });
    done.store(true, Ordering::Relaxed);
    eprintln!(
        "fuzz: {name}: {} cases in {:.2} s (slowest {:.1} ms)",
        ran.load(Ordering::Relaxed),
        started.elapsed().as_secs_f64(),
        slowest.lock().map(|s| s.as_secs_f64() * 1e3).unwrap_or(0.0)
    );
    if let Err(e) = result {
        panic!("fuzz: {name}: {e}");
    }
}

// ---------------------------------------------------------------------------------------
// Script inputs.

/// Rhai's words and punctuation, the API, and numbers at the edges.
const TOKENS: &[&str] = &[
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

fn token_soup() -> impl Strategy<Value = String> {
    let soup = prop::collection::vec(prop::sample::select(TOKENS), 0..60).prop_map(|t| t.join(" "));
    (soup, 0..4usize).prop_map(|(body, wrap)| match wrap {
        0 => body,
        1 => format!("surface(\"s\", |x, y| {{\n{body}\n}});\n"),
        2 => format!("fn f(x, y) {{\n{body}\n}}\nsurface(\"f\", f);\n"),
        _ => format!("param(\"h\", 0.5, 0, 2);\nsurface(\"s\", |x, y| {body});\n"),
    })
}

fn random_text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..300)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        "[ -~\n\t]{0,300}",
        any::<String>(),
    ]
}

/// Numbers as a script may spell them, ordinary and extreme.
fn number() -> impl Strategy<Value = String> {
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
fn surface_script(body: &str, closure: bool) -> String {
    let surface = if closure {
        format!("surface(\"s\", |x, y| {{\n{body}}});\n")
    } else {
        format!("fn surf(x, y) {{\n{body}}}\nsurface(\"s\", surf);\n")
    };
    format!("param(\"h\", 0.5, 0, 2);\nfn g(a, b) {{ a * b + 1.0 }}\n{surface}")
}

/// A whole script: a param, a helper, a surface made of statements and a final expression.
fn grammar_script() -> impl Strategy<Value = String> {
    (prop::collection::vec(stmt(), 0..5), expr(), any::<bool>()).prop_map(|(stmts, e, closure)| {
        let body = format!("    let s = 0.0;\n    {}\n    {e}\n", stmts.join("\n    "));
        surface_script(&body, closure)
    })
}

/// Numbers a well-formed script may use, up to the edges of f32 and beyond.
fn typed_number() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (0u32..10).prop_map(|n| n.to_string()),
        8 => (-10.0f64..10.0).prop_map(|v| format!("{v:?}")),
        2 => (-1e30f64..1e30).prop_map(|v| format!("{v:e}")),
        2 => prop::sample::select(vec!["0.0", "-0.0", "1e-30", "16777217", "2147483647", "0.1"])
            .prop_map(str::to_string),
        1 => prop::sample::select(vec!["1e39", "1e308", "1e-50"]).prop_map(str::to_string),
    ]
}

/// Float expressions of (x, y) that type-check: right arities, conditions from comparisons.
fn typed_expr() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        3 => prop::sample::select(vec!["x", "y", "PI", "E", "time", "h"]).prop_map(str::to_string),
        2 => typed_number(),
    ];
    leaf.prop_recursive(4, 24, 3, |inner| {
        let cond = (
            inner.clone(),
            prop::sample::select(vec!["<", "<=", ">", ">=", "==", "!="]),
            inner.clone(),
            prop::sample::select(vec!["", "&& x < 1.0", "|| y > 0.5", "&& !(x > y)"]),
        )
            .prop_map(|(a, op, b, more)| format!("{a} {op} {b} {more}"));
        let call = prop::sample::select(
            relief::script::translate::BUILTINS
                .iter()
                .map(|(name, _, arity)| (*name, *arity))
                .chain([("g", 2)])
                .collect::<Vec<_>>(),
        );
        prop_oneof![
            4 => (inner.clone(), prop::sample::select(vec!["+", "-", "*", "/", "%", "**"]), inner.clone())
                .prop_map(|(a, op, b)| format!("({a} {op} {b})")),
            3 => (call, prop::collection::vec(inner.clone(), 3)).prop_map(|((f, n), args)| {
                format!("{f}({})", args[..n].join(", "))
            }),
            1 => inner.clone().prop_map(|a| format!("-({a})")),
            2 => (cond, inner.clone(), inner.clone())
                .prop_map(|(c, a, b)| format!("(if {c} {{ {a} }} else {{ {b} }})")),
        ]
    })
}

/// A script that should load: lets, assignments, loops (bounds at the edges too), branches.
fn typed_script() -> impl Strategy<Value = String> {
    let bounds = prop_oneof![
        6 => (-5i64..5, 0i64..8).prop_map(|(lo, n)| (lo, lo + n)),
        1 => prop::sample::select(vec![
            (-2147483648i64, -2147483640i64),
            (2147483640, 2147483647),
            (3000000000, 3000000004),
            (5000000000, 5000000004),
            (0, 4096),
        ]),
    ];
    let stmt = prop_oneof![
        3 => typed_expr().prop_map(|e| format!("let v = {e};")),
        2 => (prop::sample::select(vec!["=", "+=", "-=", "*=", "/="]), typed_expr())
            .prop_map(|(op, e)| format!("s {op} {e};")),
        2 => (bounds, any::<bool>(), typed_expr()).prop_map(|((lo, hi), inclusive, e)| {
            let range = if inclusive { "..=" } else { ".." };
            format!("for i in {lo}{range}{hi} {{ s += {e} * i; }}")
        }),
        2 => (typed_expr(), typed_expr(), typed_expr()).prop_map(|(a, b, e)| {
            format!("if {a} < {b} {{ s = {e}; }} else {{ s -= 1.0; }}")
        }),
    ];
    (
        prop::collection::vec(stmt, 0..5),
        typed_expr(),
        any::<bool>(),
    )
        .prop_map(|(stmts, e, closure)| {
            // Each `let v` in its own block: GLSL can't shadow in one.
            let body: String = stmts
                .iter()
                .map(|st| {
                    if st.starts_with("let v") {
                        format!("    {{ {st} s += v; }}\n")
                    } else {
                        format!("    {st}\n")
                    }
                })
                .collect();
            let body = format!("    let s = 0.0;\n{body}    s + {e}\n");
            surface_script(&body, closure)
        })
}

/// Deep nesting of every kind the parser, the sandbox and the translator recurse on.
fn deep_script() -> impl Strategy<Value = String> {
    (0usize..11, 0usize..400).prop_map(|(kind, n)| match kind {
        0 => format!(
            "surface(\"s\", |x, y| {}x{});",
            "(".repeat(n),
            ")".repeat(n)
        ),
        1 => format!(
            "surface(\"s\", |x, y| {}x{});",
            "sin(".repeat(n),
            ")".repeat(n)
        ),
        2 => format!("surface(\"s\", |x, y| {}x);", "-".repeat(n)),
        3 => format!(
            "surface(\"s\", |x, y| {}x{});",
            "if x < y { ".repeat(n),
            " } else { y }".repeat(n)
        ),
        4 => format!(
            "surface(\"s\", |x, y| {{ let s = 0.0; {} s += x; {} s }});",
            "if x < y { ".repeat(n),
            "}".repeat(n)
        ),
        5 => format!(
            "surface(\"s\", |x, y| {{ let s = 0.0; {} s += x; {} s }});",
            "for i in 0..2 { ".repeat(n),
            "}".repeat(n)
        ),
        // A chain of helpers, each calling the next: the translator follows every call.
        6 => {
            let mut src: String = (0..n)
                .map(|i| format!("fn f{i}(x, y) {{ f{}(y, x) + 1.0 }}\n", i + 1))
                .collect();
            src.push_str(&format!("fn f{n}(x, y) {{ x * y }}\nsurface(\"s\", f0);\n"));
            src
        }
        // The deepest the translator goes: as many nested calls as the engine runs, each
        // inside nested calls as deep as the parser allows.
        8 => {
            let p = n % 16;
            let mut src: String = (0..31)
                .map(|i| {
                    let (open, close) = ("sin(".repeat(p), ")".repeat(p));
                    format!("fn f{i}(x, y) {{ {open}f{}(y, x){close} + 1.0 }}\n", i + 1)
                })
                .collect();
            src.push_str("fn f31(x, y) { x * y }\nsurface(\"s\", f0);\n");
            src
        }
        // Helpers that call the next one twice: the GLSL doubles with each level once calls
        // are inlined, and crosses the translator's bound near ten levels.
        10 => {
            let d = n % 21;
            let mut src: String = (0..d)
                .map(|i| format!("fn f{i}(x, y) {{ f{}(y, x) + f{}(x, y) }}\n", i + 1, i + 1))
                .collect();
            src.push_str(&format!("fn f{d}(x, y) {{ x * y }}\nsurface(\"s\", f0);\n"));
            src
        }
        // A long flat chain of operators: a deep tree that no parser limit sees.
        7 => format!("surface(\"s\", |x, y| x{});", " + x * y".repeat(n * 20)),
        _ => format!("surface(\"s\", |x, y| {}x);", "!".repeat(n)),
    })
}

/// A byte range of `text` snapped to char boundaries, from two raw indices.
fn span(text: &str, a: usize, b: usize) -> (usize, usize) {
    let snap = |i: usize| {
        let mut i = i % (text.len() + 1);
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let (a, b) = (snap(a), snap(b));
    (a.min(b), a.max(b))
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize, usize),
    Duplicate(usize, usize),
    Insert(usize, &'static str),
    Truncate(usize),
    /// Replaces the n-th number with another spelling.
    Number(usize, String),
}

fn mutate(source: &str, mutations: &[Mutation]) -> String {
    let mut s = source.to_string();
    for m in mutations {
        match m {
            Mutation::Delete(a, b) => {
                let (a, b) = span(&s, *a, *b);
                s.replace_range(a..b.min(a + 40), "");
            }
            Mutation::Duplicate(a, b) => {
                let (a, b) = span(&s, *a, *b);
                let copy = s[a..b.min(a + 200)].to_string();
                s.insert_str(a, &copy);
            }
            Mutation::Insert(a, token) => {
                let (a, _) = span(&s, *a, *a);
                s.insert_str(a, token);
            }
            Mutation::Truncate(a) => {
                let (a, _) = span(&s, *a, *a);
                s.truncate(a);
            }
            Mutation::Number(n, v) => {
                let starts: Vec<usize> = s
                    .char_indices()
                    .filter(|&(i, c)| {
                        c.is_ascii_digit()
                            && !s[..i].ends_with(|p: char| p.is_ascii_alphanumeric() || p == '.')
                    })
                    .map(|(i, _)| i)
                    .collect();
                if let Some(&at) = starts.get(n % starts.len().max(1)) {
                    let end = s[at..]
                        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
                        .map_or(s.len(), |e| at + e);
                    s.replace_range(at..end, v);
                }
            }
        }
    }
    s
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Delete(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Duplicate(a, b)),
        (any::<usize>(), prop::sample::select(TOKENS)).prop_map(|(a, t)| Mutation::Insert(a, t)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), number()).prop_map(|(n, v)| Mutation::Number(n, v)),
    ]
}

/// One of the valid scripts, mutated a few times.
fn mutated_script() -> impl Strategy<Value = (&'static str, String)> {
    (
        prop::sample::select(vec![
            ("scripts/surfaces.rhai", SURFACES),
            ("tests/scripts/corpus.rhai", CORPUS),
        ]),
        prop::collection::vec(mutation(), 1..5),
    )
        .prop_map(|((file, source), ms)| (file, mutate(source, &ms)))
}

/// Top-level statements that run at load, in the sandbox: throws, limits, the scene API.
fn toplevel_script() -> impl Strategy<Value = String> {
    let stmt = prop::sample::select(vec![
        "throw \"two\\nlines\";",
        "throw \"boom\";",
        "throw 42;",
        "let a = [1]; let b = a[5];",
        "let a = []; for i in 0..20000 { a.push(i); }",
        "let s = \"x\"; loop { s += s; }",
        "loop { }",
        "let m = #{}; for i in 0..2000 { m[`k${i}`] = i; }",
        "param(\"h\", 5, 0, 1);",
        "param(\"\", 0, 0, 1);",
        "param(\"h\", 0.5, 0, 2); param(\"h\", 1.5, 0, 2);",
        "press(\"q\");",
        "set(\"z_scale\", 2);",
        "bind(\"b\", || 1);",
        "bind(\"??\", || 1);",
        "bind(\"q\", || press(\"x\"));",
        "surface(\"t\", |x, y| x);",
        "surface(\"t\", 42);",
        "let k = 1; surface(\"c\", |x, y| x + k);",
        "fn r(n) { r(n + 1) } r(0);",
        "let x = 1 / 0;",
        "let x = 9223372036854775807 + 1;",
        "let x = sqrt(-1.0) + ln(0.0);",
        "import \"m\" as m;",
        "eval(\"1\");",
    ]);
    prop::collection::vec(stmt, 1..4).prop_map(|s| s.join("\n") + "\n")
}

fn any_script() -> impl Strategy<Value = String> {
    prop_oneof![
        toplevel_script(),
        random_text(),
        token_soup(),
        grammar_script(),
        typed_script(),
        deep_script(),
        mutated_script().prop_map(|(_, s)| s),
    ]
}

// ---------------------------------------------------------------------------------------
// Script properties.

/// Errors whose position is unknown (line 0), counted for the report.
static NO_POSITION: AtomicUsize = AtomicUsize::new(0);

/// An error is one line, `file:line:col: error: message`, naming one of the loaded files.
fn check_error(files: &[&str], e: &ScriptError) -> Result<(), TestCaseError> {
    let text = e.to_string();
    let one_line = !text.contains('\n') && !text.contains('\r');
    prop_assert!(one_line, "the error is not one line: {text:?}");
    prop_assert!(files.contains(&e.file.as_str()), "unknown file in {text:?}");
    // Errors without a position (line 0) name just the file.
    let prefix = if e.line == 0 {
        format!("{}: error: ", e.file)
    } else {
        format!("{}:{}:{}: error: ", e.file, e.line, e.col)
    };
    prop_assert!(text.starts_with(&prefix), "{text:?}");
    prop_assert!(!e.message.trim().is_empty(), "an empty message: {text:?}");
    if e.line == 0 {
        NO_POSITION.fetch_add(1, Ordering::Relaxed);
    }
    Ok(())
}

/// Function `name`'s size in `glsl` with every call inlined, measured on the generated text
/// (its body plus, for each call, the callee's inlined size), so that a miscount in the
/// translator cannot hide a surface that would take a driver minutes to compile.
fn inlined_from_text(glsl: &str, name: &str, memo: &mut HashMap<String, u64>) -> u64 {
    if let Some(&n) = memo.get(name) {
        return n;
    }
    // `float NAME(args) {\n` BODY `}\n`
    let Some(start) = glsl.find(&format!("float {name}(")) else {
        return 0;
    };
    let Some(open) = glsl[start..].find(") {\n").map(|i| start + i + 4) else {
        return 0;
    };
    let close = glsl[open..]
        .find("\n}\n")
        .map_or(glsl.len(), |e| open + e + 1);
    let body = &glsl[open..close];
    memo.insert(name.to_string(), 0); // translated GLSL has no recursion; this guards anyway
    let mut total = body.len() as u64;
    let mut rest = body;
    while let Some(i) = rest.find("rf_") {
        let tail = &rest[i..];
        let len = tail
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(tail.len());
        if tail[len..].starts_with('(') {
            total = total.saturating_add(inlined_from_text(glsl, &tail[..len], memo));
        }
        rest = &tail[len..];
    }
    memo.insert(name.to_string(), total);
    total
}

/// A loaded script translated every surface within the GLSL size bound, evaluating them on
/// the CPU returns, and no call used more operations than the sandbox allows.
fn check_loaded(s: &Script) -> Result<(), TestCaseError> {
    let mut memo = HashMap::new();
    for (i, surface) in s.surfaces.iter().enumerate() {
        prop_assert!(
            s.glsl.contains(&format!("float {}(float r_", surface.glsl)),
            "surface {} has no GLSL function in\n{}",
            surface.name,
            s.glsl
        );
        let measured = inlined_from_text(&s.glsl, &surface.glsl, &mut memo);
        prop_assert!(
            measured <= MAX_INLINED_BYTES,
            "surface {}: {measured} bytes of GLSL once inlined (at most {MAX_INLINED_BYTES})",
            surface.name
        );
        prop_assert_eq!(
            measured,
            surface.inlined_bytes,
            "surface {}: the text's inlined size against the translator's count",
            &surface.name
        );
        for (x, y) in [(0.3, -0.7), (2.0, 2.0)] {
            if let Err(e) = s.eval(i, x, y) {
                check_error(&[s.file.as_str()], &e)?;
            }
        }
    }
    let ops = s.peak_operations();
    prop_assert!(
        ops <= MAX_OPERATIONS,
        "a call used {ops} Rhai operations (the sandbox allows {MAX_OPERATIONS})"
    );
    Ok(())
}

fn load_checked(file: &str, source: &str) -> Result<Option<Script>, TestCaseError> {
    let (loaded, ops) = Script::load_counted(file, source);
    prop_assert!(
        ops <= MAX_OPERATIONS,
        "loading used {ops} Rhai operations in one call (the sandbox allows {MAX_OPERATIONS})"
    );
    match loaded {
        Ok(s) => {
            check_loaded(&s)?;
            Ok(Some(s))
        }
        Err(e) => {
            check_error(&[file], &e)?;
            Ok(None)
        }
    }
}

#[test]
fn scripts_never_panic_or_hang_and_errors_are_one_located_line() {
    on_main_sized_stack(|| {
        let loaded = AtomicUsize::new(0);
        fuzz("script: any input", 1500, any_script(), |source| {
            if load_checked("fuzz.rhai", &source)?.is_some() {
                loaded.fetch_add(1, Ordering::Relaxed);
            }
            Ok(())
        });
        eprintln!(
            "fuzz: script: {} loaded, {} errors without a position",
            loaded.load(Ordering::Relaxed),
            NO_POSITION.load(Ordering::Relaxed),
        );
    });
}

#[test]
fn mutated_scripts_never_panic_and_name_their_file() {
    on_main_sized_stack(|| {
        fuzz(
            "script: mutations of the valid scripts",
            400,
            mutated_script(),
            |(file, source)| {
                load_checked(file, &source)?;
                Ok(())
            },
        );
    });
}

#[test]
fn script_sets_report_the_file_at_fault() {
    on_main_sized_stack(|| {
        let files = prop::collection::vec(
            prop_oneof![
                token_soup(),
                grammar_script(),
                Just(SURFACES.to_string()),
                mutated_script().prop_map(|(_, s)| s),
            ],
            1..4,
        );
        fuzz("script set: several files", 200, files, |sources| {
            let named: Vec<(String, String)> = sources
                .iter()
                .enumerate()
                .map(|(i, s)| (format!("scripts/{i}.rhai"), s.clone()))
                .collect();
            match ScriptSet::load(&named) {
                Ok(set) => {
                    prop_assert_eq!(
                        set.names.len(),
                        1 + set.scripts.iter().map(|s| s.surfaces.len()).sum::<usize>()
                    );
                    prop_assert!(set.glsl.contains("float Fct(int index, vec2 p)"));
                }
                Err(e) => {
                    let names: Vec<&str> = named.iter().map(|(n, _)| n.as_str()).collect();
                    check_error(&names, &e)?;
                    // The first file that fails on its own is the one named (the others load).
                    let at = names.iter().position(|n| *n == e.file).unwrap();
                    prop_assert!(ScriptSet::load(&named[..at]).is_ok());
                }
            }
            Ok(())
        });
    });
}

/// A tiny program that calls surface `index`: the translated GLSL must compile and link.
fn compiles(h: &Headless, script: &Script, index: usize) -> Result<(), String> {
    struct Files(HashMap<&'static str, String>);
    impl Loader for Files {
        fn load(&self, name: &str) -> Result<(String, String), PpError> {
            self.0
                .get(name)
                .map(|t| (t.clone(), format!("<fuzz>/{name}")))
                .ok_or_else(|| PpError::Read {
                    file: name.into(),
                    reason: "missing".into(),
                })
        }
    }
    let frag = format!(
        "#version 410 core\nuniform float uTime;\n#include \"gen.glsl\"\nout vec4 o;\nvoid main() {{\n    o = vec4({}(gl_FragCoord.x, gl_FragCoord.y));\n}}\n",
        script.surfaces[index].glsl
    );
    let files = Files(HashMap::from([
        (
            "f.vert",
            "#version 410 core\nvoid main() { gl_Position = vec4(0.0); }\n".to_string(),
        ),
        ("f.frag", frag),
        ("gen.glsl", script.glsl.clone()),
    ]));
    let vs = shader_pp::assemble(&files, "f.vert", &[]).map_err(|e| e.to_string())?;
    let fs = shader_pp::assemble(&files, "f.frag", &[]).map_err(|e| e.to_string())?;
    Program::new(
        &h.gpu,
        &[
            StageSource {
                stage: Stage::Vertex,
                source: &vs,
                file: "f.vert",
            },
            StageSource {
                stage: Stage::Fragment,
                source: &fs,
                file: "f.frag",
            },
        ],
    )
    .map(drop)
    .map_err(|e| e.to_string())
}

/// Translations that do not compile for a known reason (none left: literals beyond f32 and
/// loop bounds beyond 32 bits are translation errors now).
const KNOWN: &[&str] = &[];

#[test]
fn every_script_that_loads_compiles_on_the_gpu() {
    on_main_sized_stack(|| {
        let h = Headless::new().unwrap_or_else(|e| panic!("no headless GL: {e}"));
        let (compiled, known) = (AtomicUsize::new(0), AtomicUsize::new(0));
        fuzz(
            "script: translated GLSL compiles",
            300,
            prop_oneof![6 => typed_script(), 1 => grammar_script(), 1 => deep_script()],
            |source| {
                if let Some(script) = load_checked("fuzz.rhai", &source)? {
                    for i in 0..script.surfaces.len() {
                        if let Err(e) = compiles(&h, &script, i) {
                            if KNOWN.iter().any(|k| e.contains(k)) {
                                known.fetch_add(1, Ordering::Relaxed);
                                continue;
                            }
                            return Err(TestCaseError::fail(format!(
                                "the translation does not compile:\n{e}\n{}",
                                script.glsl
                            )));
                        }
                        compiled.fetch_add(1, Ordering::Relaxed);
                    }
                }
                Ok(())
            },
        );
        eprintln!(
            "fuzz: script: {} translated surfaces compiled, {} hit a known issue",
            compiled.load(Ordering::Relaxed),
            known.load(Ordering::Relaxed)
        );
    });
}

/// Generated function names hold a hash of the closure (`rf_anon_…_2`): set them aside.
fn without_closure_hashes(glsl: &str) -> String {
    let mut out = String::new();
    let mut rest = glsl;
    while let Some(i) = rest.find("anon_") {
        out.push_str(&rest[..i + 5]);
        rest = rest[i + 5..].trim_start_matches(|c: char| c.is_ascii_alphanumeric());
    }
    out.push_str(rest);
    out
}

/// Blanks and comments to put where a script has one space.
fn padding() -> impl Strategy<Value = String> {
    prop::collection::vec(
        // A comment opens after a blank: `x / y` must not become `x //**/y`.
        prop::sample::select(vec![" ", "  ", "\t", " /* pad */ ", " /**/ ", " \t "]),
        1..3,
    )
    .prop_map(|p| p.concat())
}

#[test]
fn valid_scripts_round_trip() {
    on_main_sized_stack(|| {
        let originals: Vec<(&str, Script)> = [
            ("scripts/surfaces.rhai", SURFACES),
            ("tests/scripts/corpus.rhai", CORPUS),
        ]
        .iter()
        .map(|(f, s)| (*f, Script::load(f, s).unwrap_or_else(|e| panic!("{e}"))))
        .collect();
        for (_, s) in &originals {
            assert!(!s.surfaces.is_empty());
            check_loaded(s).unwrap();
        }
        let sources = [SURFACES, CORPUS];
        fuzz(
            "script: valid scripts, reformatted",
            60,
            (0..2usize, prop::collection::vec(padding(), 64)),
            |(which, pads)| {
                let (file, original) = &originals[which];
                // Every single space outside strings becomes some other run of blanks/comments.
                let mut source = String::new();
                let (mut k, mut in_string) = (0, false);
                for c in sources[which].chars() {
                    if c == '"' {
                        in_string = !in_string;
                    }
                    if c == ' ' && !in_string {
                        source.push_str(&pads[k % pads.len()]);
                        k += 1;
                    } else {
                        source.push(c);
                    }
                }
                let s =
                    Script::load(file, &source).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let names = |s: &Script| {
                    s.surfaces
                        .iter()
                        .map(|s| s.name.clone())
                        .collect::<Vec<_>>()
                };
                prop_assert_eq!(names(&s), names(original));
                prop_assert_eq!(
                    without_closure_hashes(&s.glsl),
                    without_closure_hashes(&original.glsl)
                );
                for i in 0..s.surfaces.len() {
                    for (x, y) in [(0.3, -0.7), (-1.5, 1.1)] {
                        prop_assert_eq!(s.eval(i, x, y).ok(), original.eval(i, x, y).ok());
                    }
                }
                Ok(())
            },
        );
    });
}

// ---------------------------------------------------------------------------------------
// The preprocessor.

const POOL: &[&str] = &["main.glsl", "a.glsl", "b.glsl", "c.glsl", "d.glsl"];

/// Files by name; a name that is not there is a missing file.
#[derive(Clone, Debug)]
struct Files(Vec<(String, String)>);

impl Files {
    fn text(&self, display: &str) -> Option<&str> {
        let name = display.strip_prefix("shaders/")?;
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.as_str())
    }
}

impl Loader for Files {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        let display = format!("shaders/{name}");
        self.text(&display)
            .map(|t| (t.to_string(), display.clone()))
            .ok_or(PpError::Read {
                file: display,
                reason: "No such file or directory".into(),
            })
    }
}

fn include_line() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        4 => prop::sample::select(POOL).prop_map(str::to_string),
        1 => prop::sample::select(vec!["missing.glsl", "", "a.glsl\"", "../a.glsl", "sub/a.glsl", "é.glsl"])
            .prop_map(str::to_string),
    ];
    (name, 0..12usize).prop_map(|(n, form)| match form {
        0..=5 => format!("#include \"{n}\""),
        6 => format!("  #include \"{n}\" // why"),
        7 => format!("#include <{n}>"),
        8 => format!("#include \"{n}"),
        9 => format!("#include\"{n}\"x"),
        10 => format!("#include \"{n}\" // \"{n}\""),
        _ => format!("#include {n}"),
    })
}

fn shader_line() -> impl Strategy<Value = String> {
    prop_oneof![
        2 => include_line(),
        1 => "[A-Z_]{1,6} [ -~]{0,8}".prop_map(|d| format!("#define {d}")),
        1 => Just("#version 410 core".to_string()),
        1 => Just("#version".to_string()),
        3 => "[ -~\t]{0,40}",
        1 => ".{0,20}",
        1 => Just(String::new()),
    ]
}

fn shader_file() -> impl Strategy<Value = String> {
    (prop::collection::vec(shader_line(), 0..12), 0..3usize).prop_map(|(lines, ending)| {
        let sep = if ending == 1 { "\r\n" } else { "\n" };
        let mut text = lines.join(sep);
        if ending != 2 {
            text.push_str(sep);
        }
        text
    })
}

/// Most of the pool, each file present or (one time in six) missing.
fn random_files() -> impl Strategy<Value = Files> {
    prop::collection::vec(prop::option::weighted(0.85, shader_file()), POOL.len()).prop_map(|f| {
        Files(
            POOL.iter()
                .zip(f)
                .filter_map(|(n, t)| Some((n.to_string(), t?)))
                .collect(),
        )
    })
}

/// Files of the pool that include only files after them: no cycle, so most assemble.
fn acyclic_files() -> impl Strategy<Value = Files> {
    random_files().prop_map(|Files(files)| {
        let rank = |name: &str| POOL.iter().position(|p| *p == name);
        let files = files
            .iter()
            .map(|(name, text)| {
                let me = rank(name).unwrap();
                let mut text = text.clone();
                let later = POOL.len() - me - 1;
                if later == 0 {
                    // The last file can only point back: it loses its includes.
                    text = text.replace("#include", "// (include)");
                }
                for (j, earlier) in POOL.iter().enumerate().take(me + 1).filter(|_| later > 0) {
                    let to = POOL[me + 1 + j % later];
                    text = text.replace(&format!("\"{earlier}"), &format!("\"{to}"));
                }
                (name.clone(), text)
            })
            .collect();
        Files(files)
    })
}

/// A chain of files each including the next `fan` times (a "diamond" nest of includes).
fn include_chain() -> impl Strategy<Value = Files> {
    (2usize..16, 1usize..5).prop_map(|(depth, fan)| {
        Files(
            (0..depth)
                .map(|i| {
                    let mut text = format!("// level {i}\n");
                    if i + 1 < depth {
                        for _ in 0..fan {
                            text.push_str(&format!("#include \"l{}.glsl\"\n", i + 1));
                        }
                    }
                    (format!("l{i}.glsl"), text)
                })
                .collect(),
        )
    })
}

fn defines() -> impl Strategy<Value = Vec<(String, String)>> {
    prop::collection::vec(("[A-Z_]{1,8}", "[ -~]{0,10}"), 0..4)
}

/// `shaders/a.glsl:3` → (its text's line 3), when it is one.
/// The text at `file:line:col`, from the column on.
fn line_at<'f>(files: &'f Files, at: &str) -> Option<&'f str> {
    let (at, col) = at.rsplit_once(':')?;
    let (file, line) = at.rsplit_once(':')?;
    let (line, col): (usize, usize) = (line.parse().ok()?, col.parse().ok()?);
    let text = files.text(file)?.lines().nth(line.checked_sub(1)?)?;
    text.char_indices()
        .nth(col.checked_sub(1)?)
        .map(|(i, _)| &text[i..])
}

fn check_assembled(
    files: &Files,
    defs: &[(String, String)],
    a: &Assembled,
) -> Result<(), TestCaseError> {
    let lines: Vec<&str> = a.source.split_terminator('\n').collect();
    prop_assert_eq!(lines.len(), a.origins.len(), "one origin per line");
    prop_assert!(
        lines.len() <= shader_pp::MAX_LINES,
        "{} assembled lines (at most {})",
        lines.len(),
        shader_pp::MAX_LINES
    );
    prop_assert_eq!(a.source.matches('\n').count(), a.origins.len());
    for (i, (line, o)) in lines.iter().zip(&a.origins).enumerate() {
        if o.file == "<defines>" {
            let (k, v) = &defs[o.line as usize - 1];
            prop_assert_eq!(*line, format!("#define {k} {v}"));
            continue;
        }
        let text = files.text(&o.file);
        prop_assert!(
            text.is_some(),
            "line {} maps to unknown {:?}",
            i + 1,
            o.file
        );
        let original = text
            .unwrap()
            .lines()
            .nth(o.line as usize - 1)
            .unwrap_or_else(|| panic!("{}:{} is past the end", o.file, o.line));
        if original.trim_start().starts_with("#include") {
            prop_assert_eq!(*line, format!("// {original}"));
        } else {
            prop_assert_eq!(*line, original, "line {} of the assembly", i + 1);
        }
    }
    Ok(())
}

fn check_pp_error(files: &Files, entry: &str, e: &PpError) -> Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert!(!text.contains('\n'), "the error is not one line: {text:?}");
    match e {
        PpError::Read { file, .. } => {
            prop_assert_eq!(file, &format!("shaders/{entry}"));
            prop_assert!(text.starts_with(&format!("{file}: ")), "{text:?}");
        }
        PpError::Include { at, .. } | PpError::Syntax { at } => {
            prop_assert!(text.starts_with(&format!("{at}: ")), "{text:?}");
            let line = line_at(files, at);
            prop_assert!(
                line.is_some_and(|l| l.starts_with("#include")),
                "{at} is not an #include line: {line:?}"
            );
        }
    }
    Ok(())
}

#[test]
fn the_preprocessor_never_panics_or_hangs_and_maps_every_line() {
    on_main_sized_stack(|| {
        let entry = || {
            prop_oneof![
                6 => prop::sample::select(POOL).prop_map(str::to_string),
                1 => Just("missing.glsl".to_string()),
            ]
        };
        let strategy = prop_oneof![
            6 => (random_files(), entry(), defines()),
            6 => (acyclic_files(), entry(), defines()),
            1 => (include_chain(), Just("l0.glsl".to_string()), defines()),
        ];
        let (ok, failed) = (AtomicUsize::new(0), AtomicUsize::new(0));
        fuzz(
            "preprocessor: includes and defines",
            1000,
            strategy,
            |(files, entry, defs)| {
                match shader_pp::assemble(&files, &entry, &defs) {
                    Ok(a) => {
                        ok.fetch_add(1, Ordering::Relaxed);
                        check_assembled(&files, &defs, &a)?;
                    }
                    Err(e) => {
                        failed.fetch_add(1, Ordering::Relaxed);
                        check_pp_error(&files, &entry, &e)?;
                    }
                }
                Ok(())
            },
        );
        eprintln!(
            "fuzz: preprocessor: {} assembled, {} errors",
            ok.load(Ordering::Relaxed),
            failed.load(Ordering::Relaxed)
        );
    });
}

/// Driver log lines: Mesa, NVIDIA and AMD shapes with numbers at the edges, and garbage.
fn log_line() -> impl Strategy<Value = String> {
    let n = prop_oneof![
        4 => (0u64..40).prop_map(|v| v.to_string()),
        1 => any::<u64>().prop_map(|v| v.to_string()),
        1 => prop::sample::select(vec!["4294967295", "4294967296", "-1", "", " 3", "99999999999999999999", "x"])
            .prop_map(str::to_string),
    ];
    let msg = "[ -~]{0,30}";
    prop_oneof![
        (
            n.clone(),
            n.clone(),
            prop::sample::select(vec!["error", "warning", "ERROR", ""]),
            msg
        )
            .prop_map(|(l, c, s, m)| format!("0:{l}({c}): {s}: {m}")),
        (n.clone(), msg).prop_map(|(l, m)| format!("0({l}) : error C0000: {m}")),
        (
            n,
            prop::sample::select(vec!["ERROR", "WARNING", "INFO"]),
            msg
        )
            .prop_map(|(l, s, m)| format!("{s}: 0:{l}: {m}")),
        "[ -~]{0,40}",
        ".{0,20}",
        Just(String::new()),
    ]
}

#[test]
fn driver_logs_never_panic_and_map_to_one_line_each() {
    on_main_sized_stack(|| {
        let strategy = (
            random_files(),
            prop::collection::vec(log_line(), 0..8),
            any::<bool>(),
            "[ -~]{0,40}",
            0u32..80,
        );
        fuzz(
            "preprocessor: driver logs",
            1000,
            strategy,
            |(files, log, collapsed, text, col)| {
                let a = shader_pp::assemble(&files, "main.glsl", &[]).unwrap_or_default();
                let columns = if collapsed {
                    Columns::CollapsedBlanks
                } else {
                    Columns::Exact
                };
                let log = log.join("\n");
                let d = a.diagnostics(&log, "shaders/main.glsl", columns);
                prop_assert_eq!(
                    d.len(),
                    log.lines().filter(|l| !l.trim().is_empty()).count()
                );
                for diag in &d {
                    let shown = diag.to_string();
                    prop_assert!(!shown.contains('\n'), "{shown:?}");
                    prop_assert!(shown.starts_with(&diag.file), "{shown:?}");
                    let located = match (diag.line, diag.col) {
                        (Some(l), Some(c)) => format!("{}:{l}:{c}: ", diag.file),
                        (Some(l), None) => format!("{}:{l}: ", diag.file),
                        _ => format!("{}: ", diag.file),
                    };
                    prop_assert!(shown.starts_with(&located), "{shown:?}");
                    prop_assert!(
                        diag.file == "shaders/main.glsl"
                            || diag.file == "<defines>"
                            || files.text(&diag.file).is_some(),
                        "{shown:?}"
                    );
                }
                let real = shader_pp::real_column(&text, col);
                prop_assert!(real >= 1);
                prop_assert!(real >= col.min(text.chars().count() as u32));
                Ok(())
            },
        );
    });
}
