//! Scripts that should load (typed expressions, loops with bounds at the edges), deep
//! nesting, mutations of the valid scripts, top-level statements, and `any_script`.

use super::*;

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
pub(crate) fn typed_script() -> impl Strategy<Value = String> {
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
pub(crate) fn deep_script() -> impl Strategy<Value = String> {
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
pub(crate) fn mutated_script() -> impl Strategy<Value = (&'static str, String)> {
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

pub(crate) fn any_script() -> impl Strategy<Value = String> {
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
