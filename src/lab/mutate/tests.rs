use super::*;

/// The mutants of a one-line source, as (kind, resulting line).
fn of(line: &str) -> Vec<(Kind, String)> {
    mutants(line, 1, 1)
        .into_iter()
        .map(|m| (m.kind, m.to))
        .collect()
}

fn has(line: &str, kind: Kind, to: &str) -> bool {
    of(line).iter().any(|(k, t)| *k == kind && t == to)
}

/// The results of one kind only.
fn only(line: &str, kind: Kind) -> Vec<String> {
    of(line)
        .into_iter()
        .filter(|(k, _)| *k == kind)
        .map(|(_, t)| t)
        .collect()
}

#[test]
fn a_returned_product_gets_its_operator_and_its_sign_changed() {
    let line = "    return uZScale * Fct(uFunction, p);";
    assert!(has(
        line,
        Kind::Operator,
        "    return uZScale / Fct(uFunction, p);"
    ));
    assert!(has(
        line,
        Kind::SignFlipped,
        "    return -(uZScale * Fct(uFunction, p));"
    ));
    assert_eq!(
        only(line, Kind::TermDropped),
        ["    return Fct(uFunction, p);", "    return uZScale;"]
    );
}

#[test]
fn a_normal_loses_its_normalize_its_minus_and_its_constant() {
    let line = "vec3 n = normalize(vec3(dx, dy, -1.0));";
    assert!(has(line, Kind::CallDropped, "vec3 n = vec3(dx, dy, -1.0);"));
    assert!(has(
        line,
        Kind::SignFlipped,
        "vec3 n = normalize(vec3(dx, dy, 1.0));"
    ));
    assert!(has(
        line,
        Kind::Constant,
        "vec3 n = normalize(vec3(dx, dy, -2.0));"
    ));
    // The minus is unary: never an operator, never a term's separator.
    assert!(only(line, Kind::Operator).is_empty());
    assert!(only(line, Kind::TermDropped).is_empty());
}

#[test]
fn a_call_drops_to_each_argument_it_may_keep() {
    let line = "float d = max(dot(N, L), 0.0);";
    assert_eq!(
        only(line, Kind::CallDropped),
        ["float d = dot(N, L);", "float d = 0.0;"]
    );
    assert_eq!(
        only("x = clamp(min(a, b), 0.0, 1.0);", Kind::CallDropped),
        [
            "x = min(a, b);",
            "x = clamp(a, 0.0, 1.0);",
            "x = clamp(b, 0.0, 1.0);"
        ]
    );
    // An argument with operators keeps its parentheses where the call stood inside more.
    assert!(has(
        "y = 2.0 * abs(a - b);",
        Kind::CallDropped,
        "y = 2.0 * (a - b);"
    ));
    assert!(has("y = abs(a - b);", Kind::CallDropped, "y = a - b;"));
}

#[test]
fn each_term_of_a_sum_drops_at_its_own_level() {
    let line = "x = a + b * c - d;";
    let dropped = only(line, Kind::TermDropped);
    for to in [
        "x = b * c - d;",
        "x = a - d;",
        "x = a + b * c;",
        "x = a + c - d;",
        "x = a + b - d;",
    ] {
        assert!(dropped.contains(&to.to_string()), "{to} not in {dropped:?}");
    }
    // A first term before a minus leaves that minus as the sign.
    assert!(has("x = a - d;", Kind::TermDropped, "x = -d;"));
    // Inside parentheses, and never across a comparison or a comma.
    let line = "f((p + 2.0) / 4.0, q < r + s);";
    let dropped = only(line, Kind::TermDropped);
    assert!(dropped.contains(&"f((p) / 4.0, q < r + s);".to_string()));
    assert!(dropped.contains(&"f((2.0) / 4.0, q < r + s);".to_string()));
    assert!(dropped.contains(&"f((p + 2.0), q < r + s);".to_string()));
    assert!(dropped.contains(&"f((p + 2.0) / 4.0, q < r);".to_string()));
    assert!(!dropped
        .iter()
        .any(|t| t.contains("q + s") || t.contains("4.0 r")));
    // A dividend stays.
    assert!(!dropped.contains(&"f(4.0, q < r + s);".to_string()));
}

#[test]
fn operators_and_comparisons_swap_and_compounds_follow() {
    assert_eq!(
        only("if (a <= b && c != d) x += y;", Kind::Comparison),
        [
            "if (a >= b && c != d) x += y;",
            "if (a < b && c != d) x += y;",
            "if (a <= b || c != d) x += y;",
            "if (a <= b && c == d) x += y;",
        ]
    );
    assert_eq!(only("x += y;", Kind::Operator), ["x -= y;"]);
    // `++` and a unary minus are no binary operators.
    assert!(only("for (int i = 0; i < 2; ++i) y = -z;", Kind::Operator).is_empty());
}

#[test]
fn a_choice_swaps_its_branches_or_keeps_one() {
    let line = "    vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);";
    assert!(has(
        line,
        Kind::Comparison,
        "    vec3 V = uLocalViewer ? vec3(0.0, 0.0, 1.0) : toEye;"
    ));
    assert!(has(line, Kind::TermDropped, "    vec3 V = toEye;"));
    assert!(has(
        line,
        Kind::TermDropped,
        "    vec3 V = vec3(0.0, 0.0, 1.0);"
    ));
    // The condition reaches back to the `(`, the other branch forward to the `)`; a choice
    // inside a branch is its own.
    let line = "f(a < b ? c : d ? e : g, h);";
    assert_eq!(
        only(line, Kind::Comparison)[2..],
        [
            "f(a < b ? d ? e : g : c, h);",
            "f(a < b ? c : d ? g : e, h);"
        ]
    );
    let dropped = only(line, Kind::TermDropped);
    for to in [
        "f(c, h);",
        "f(d ? e : g, h);",
        "f(a < b ? c : e, h);",
        "f(a < b ? c : g, h);",
    ] {
        assert!(dropped.contains(&to.to_string()), "{to} not in {dropped:?}");
    }
}

#[test]
fn constants_change_value_and_keep_their_form() {
    for (from, to) in [
        ("0.5", "1.0"),
        ("0.0", "1.0"),
        ("0.01", "0.02"),
        ("30.0", "60.0"),
        ("2.", "4."),
        (".5", "1.0"),
        ("1e-3", "2e-3"),
        ("1.5E+2f", "3.0E+2f"),
        ("2", "3"),
        ("7u", "8u"),
        ("0x1F", "0x20"),
    ] {
        assert_eq!(changed_number(from, false).as_deref(), Some(to), "{from}");
    }
    assert_eq!(changed_number("07", false), None);
    assert_eq!(changed_number("1.0u", false), None);
    // An index moves to its neighbour that exists.
    assert!(has(
        "gl_ClipDistance[0] = d;",
        Kind::Constant,
        "gl_ClipDistance[1] = d;"
    ));
    assert!(has(
        "gl_TessLevelOuter[3] = o;",
        Kind::Constant,
        "gl_TessLevelOuter[2] = o;"
    ));
    // The digits of a name are no constant.
    assert!(only("c = vLightEye0;", Kind::Constant).is_empty());
}

#[test]
fn swizzles_change_a_component_or_swap_the_first_two() {
    assert_eq!(
        only("v = (m * p).xy + t.rgb + q.w + light.xyz;", Kind::Swizzle),
        [
            "v = (m * p).yx + t.rgb + q.w + light.xyz;",
            "v = (m * p).xy + t.grb + q.w + light.xyz;",
            "v = (m * p).xy + t.rgb + q.x + light.xyz;",
            "v = (m * p).xy + t.rgb + q.w + light.yxz;",
        ]
    );
    // A member that is no swizzle, a mixed one and a repeated first component stay.
    assert!(only("v = s.length() + t.xr + u.xxy + 1.0;", Kind::Swizzle).is_empty());
}

#[test]
fn comments_preprocessor_lines_and_marks_are_never_mutated() {
    let source = "#define K (a + 1)\n//@lab E1 a * b\nx = 1; // a * b - 2.0\n/* c + d\n e * (f */ y = 2; /* g / h */\n";
    let all = mutants(source, 1, 5);
    assert!(all.iter().all(|m| m.line == 3 || m.line == 5), "{all:#?}");
    for m in &all {
        let kept = match m.line {
            3 => m.to.ends_with("; // a * b - 2.0"),
            // The block comment opened on line 4 still hides the start of line 5.
            _ => m.to.starts_with(" e * (f */ y = ") && m.to.ends_with("; /* g / h */"),
        };
        assert!(kept, "{m:#?}");
    }
    assert!(all.iter().any(|m| m.line == 5));
}

#[test]
fn no_mutant_repeats_or_equals_its_line() {
    let source = "    float a = b * b + b * b;\n    v = v.xx + max(c, c);\n";
    let all = mutants(source, 1, 2);
    let mut seen = HashSet::new();
    for m in &all {
        assert_ne!(m.to, m.from);
        assert!(seen.insert((m.line, m.to.clone())), "twice: {m:?}");
        // The indentation and the end of the line are kept.
        assert!(m.to.starts_with("    ") && m.to.ends_with(';'), "{m:?}");
    }
    assert!(!all.is_empty());
}

#[test]
fn pick_spreads_over_the_kinds_and_respects_max() {
    let line = "    return uZScale * (t.r + t.g + t.b) / 30.0;";
    let all = mutants(line, 1, 1);
    assert!(pick(&all, 0).is_empty());
    let kinds: HashSet<Kind> = all.iter().map(|m| m.kind).collect();
    let few = pick(&all, kinds.len());
    assert_eq!(few.len(), kinds.len());
    assert_eq!(few.iter().map(|m| m.kind).collect::<HashSet<_>>(), kinds);
    // The first of each kind, in `all`'s order.
    for m in &few {
        assert_eq!(all.iter().find(|a| a.kind == m.kind), Some(m));
    }
    let positions: Vec<usize> = few
        .iter()
        .map(|m| all.iter().position(|a| a == m).unwrap())
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(pick(&all, all.len() + 3), all);
    assert_eq!(pick(&all, kinds.len() + 1).len(), kinds.len() + 1);
}

#[test]
fn every_marked_part_of_the_reference_has_mutants_that_keep_their_brackets() {
    let mut counts = Vec::new();
    let mut wrong = Vec::new();
    for (name, text) in crate::workspace::SHADERS {
        let (_, parts) = crate::lab::starter(text).unwrap();
        for part in parts {
            let all = mutants(text, part.first, part.last);
            counts.push(format!(
                "{name} {} {}-{}: {}",
                part.requirement,
                part.first,
                part.last,
                all.len()
            ));
            if all.len() < 5 {
                wrong.push(format!(
                    "{name} {}: only {} mutants",
                    part.requirement,
                    all.len()
                ));
            }
            for m in all {
                let (depth, lowest) = balance(&tokenize(&m.to, false).0);
                if (depth, lowest) != (0, 0) || !(part.first..=part.last).contains(&m.line) {
                    wrong.push(format!("{name}:{}: {:?} {}", m.line, m.kind, m.to));
                }
            }
        }
    }
    assert!(counts.len() >= 10, "too few parts: {counts:#?}");
    assert!(
        wrong.is_empty(),
        "{wrong:#?}\ncounts:\n{}",
        counts.join("\n")
    );
}
