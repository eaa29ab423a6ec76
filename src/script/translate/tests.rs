//! Unit tests of the translator's limits, each found by tests/fuzz/.

use super::*;

/// A chain of `n` helpers, each calling the next.
fn chain(n: usize) -> String {
    let mut src: String = (0..n)
        .map(|i| format!("fn f{i}(x, y) {{ f{}(y, x) + 1.0 }}\n", i + 1))
        .collect();
    src.push_str(&format!("fn f{n}(x, y) {{ x * y }}\n"));
    src
}

fn loop_error(range: &str) -> TranslateError {
    let src =
        format!("fn f(x, y) {{\n    let s = 0.0;\n    for i in {range} {{ s += x; }}\n    s\n}}");
    let ast = crate::script::engine(Default::default())
        .compile(src)
        .unwrap();
    Translator::new(&ast, "", [])
        .function("f", 2, Position::NONE)
        .unwrap_err()
}

#[test]
fn extreme_loop_bounds_are_an_error_not_an_overflow() {
    // Found by tests/fuzz/: `hi - lo` overflowed (a panic in debug builds; in release
    // it wrapped, and this loop passed the 4096 check).
    for range in [
        "-9223372036854775807..1",
        "-9223372036854775807..9223372036854775807",
        "-1..9223372036854775807",
    ] {
        let e = loop_error(range);
        assert_eq!(e.line, 3, "{range}: {e}");
        assert!(
            e.message.contains("at most 4096 times") || e.message.contains("32-bit"),
            "{range}: {e}"
        );
    }
    // Found by tests/fuzz/ too: GLSL ints are 32-bit, and f32 stops near 3.4e38.
    let e = loop_error("5000000000..5000000004");
    assert!(e.message.contains("must fit a 32-bit GLSL int"), "{e}");
    let e = crate::script::Script::load("t.rhai", "surface(\"s\", |x, y| x * 1e308);").unwrap_err();
    assert!(e.message.contains("beyond what a GLSL float holds"), "{e}");
}

#[test]
fn exponential_inlining_is_an_error_and_real_surfaces_are_far_below() {
    // Each helper calls the next twice: 2^n copies once a driver inlines them.
    let chain = |levels: usize| {
        let mut src = String::from("fn f0(x, y) { sin(x) * cos(y) + x * y }\n");
        for i in 1..=levels {
            src.push_str(&format!(
                "fn f{i}(x, y) {{ f{p}(y, x) + f{p}(x, y) }}\n",
                p = i - 1
            ));
        }
        src.push_str(&format!("surface(\"s\", f{levels});\n"));
        src
    };
    assert!(crate::script::Script::load("t.rhai", &chain(6)).is_ok());
    let e = crate::script::Script::load("t.rhai", &chain(14)).unwrap_err();
    assert!(e.message.contains("KB of GLSL"), "{e}");
    assert!(e.line >= 1, "{e}");
    for (file, src) in [
        (
            "surfaces.rhai",
            include_str!("../../../scripts/surfaces.rhai"),
        ),
        (
            "corpus.rhai",
            include_str!("../../../tests/scripts/corpus.rhai"),
        ),
    ] {
        let s = crate::script::Script::load(file, src).unwrap_or_else(|e| panic!("{e}"));
        assert!(!s.surfaces.is_empty());
    }
}

#[test]
fn nested_loops_are_bounded_in_all_helpers_included() {
    // Found by tests/fuzz/: 18 nested `for i in 0..2` (in a closure) translated, each
    // loop being short, and then the driver, unrolling them, took minutes to compile.
    let nest = |depth: usize| {
        format!(
            "let s = 0.0; {} s += x; {} s",
            "for i in 0..4 { ".repeat(depth),
            "}".repeat(depth)
        )
    };
    let translate = |src: &str| {
        let ast = crate::script::engine(Default::default())
            .compile(src)
            .unwrap();
        Translator::new(&ast, "", []).function("f", 2, Position::NONE)
    };
    // 4^6 = 4096 runs in all is the most.
    assert!(translate(&format!("fn f(x, y) {{ {} }}", nest(6))).is_ok());
    let e = translate(&format!("fn f(x, y) {{\n{}\n}}", nest(7))).unwrap_err();
    assert!(e.message.contains("at most 4096 times in all"), "{e}");
    assert_eq!(e.line, 2, "{e}");
    // Through a helper: its loops run as many times as the loops around the call.
    let src = format!(
        "fn g(x, y) {{ {} }}\nfn f(x, y) {{\n    let s = 0.0;\n    for i in 0..8 {{ s += g(x, y); }}\n    s\n}}",
        nest(5)
    );
    let e = translate(&src).unwrap_err();
    assert!(e.message.contains("at most 4096 times in all"), "{e}");
    assert_eq!(e.line, 4, "{e}");
    // One loop of 4096 that calls a helper without loops is fine.
    let src =
        "fn g(x, y) { x * y }\nfn f(x, y) { let s = 0.0; for i in 0..4096 { s += g(x, i); } s }";
    assert!(translate(src).is_ok());
}

#[test]
fn a_long_chain_of_calls_is_an_error_not_a_stack_overflow() {
    // Found by tests/fuzz/: the translator recursed once per call, so 200 helpers
    // overflowed a test thread's stack (an abort, not an error), and longer chains any.
    let ast = crate::script::engine(Default::default())
        .compile(chain(200))
        .unwrap();
    let e = Translator::new(&ast, "", [])
        .function("f0", 2, Position::new(7, 1))
        .unwrap_err();
    assert!(e.message.contains("nest deeper than 32"), "{e}");
    // The deepest chain the engine runs still translates.
    let ast = crate::script::engine(Default::default())
        .compile(chain(MAX_CALL_DEPTH - 1))
        .unwrap();
    let mut t = Translator::new(&ast, "", []);
    assert_eq!(t.function("f0", 2, Position::NONE).unwrap(), "rf_f0_2");
    assert!(t.source().contains("float rf_f31_2(float r_x, float r_y)"));
}
