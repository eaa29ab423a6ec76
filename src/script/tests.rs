//! Unit tests of loading, translating, evaluating and binding scripts.

use super::*;
use crate::scene::functions;
use crate::scene::Scene;

const SURFACES: &str = include_str!("../../scripts/surfaces.rhai");

#[test]
fn the_course_functions_evaluate_as_the_reference_does() {
    let s = Script::load("scripts/surfaces.rhai", SURFACES).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = s.surfaces.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, &functions::NAMES[1..]);
    for (i, _) in names.iter().enumerate() {
        for &(x, y) in &[
            (0.3, -0.7),
            (1.5, 1.2),
            (-1.9, 0.4),
            (0.0, 0.0),
            (2.0, -2.0),
        ] {
            let cpu = s.eval(i, x, y).unwrap();
            let reference = functions::eval(i + 1, x as f32, y as f32) as f64;
            assert!(
                (cpu - reference).abs() < 1e-5,
                "{} at ({x}, {y}): {cpu} vs {reference}",
                names[i]
            );
        }
    }
    assert!(
        s.glsl.contains("float rf_saddle_2(float r_x, float r_y)"),
        "{}",
        s.glsl
    );
}

fn error_of(src: &str) -> ScriptError {
    match Script::load("t.rhai", src) {
        Ok(_) => panic!("expected an error for:\n{src}"),
        Err(e) => e,
    }
}

#[test]
fn untranslatable_code_is_an_error_at_its_position() {
    let e = error_of("fn f(x, y) { let s = \"ab\"; s.len() }\nsurface(\"s\", f);");
    assert_eq!((e.line, e.col), (1, 22), "{e}");
    assert!(e.message.contains("strings can't be translated"), "{e}");
    let e = error_of("fn f(x, y) {\n    let s = x;\n    s.len()\n}\nsurface(\"s\", f);");
    assert_eq!(
        e.to_string(),
        "t.rhai:3:6: error: `s.len()` can't be translated to GLSL"
    );
    let e = error_of("fn f(x, y) {\n    f(y, x)\n}\nsurface(\"r\", f);");
    assert_eq!(e.line, 2, "{e}");
    assert!(e.message.contains("recursion"), "{e}");
    let e = error_of("fn f(x, y) {\n  let a = [1, 2];\n  x\n}\nsurface(\"a\", f);");
    assert_eq!((e.line, e.message.contains("arrays")), (2, true), "{e}");
    let e = error_of("fn f(x, y) { x +* y }");
    assert_eq!(e.line, 1, "a syntax error has a position: {e}");
    // An endless loop stops with the line of the call that ran it (rhai 1.27 counts
    // operations per call, not per statement inside it).
    let e = error_of("fn f(x, y) { let i = 0; loop { i += 1; } }\nf(1.0, 2.0);");
    assert!(e.message.contains("an endless loop?"), "{e}");
    assert_eq!(e.line, 2, "{e}");
    let e = error_of("let i = 0;\nloop { i += 1; }");
    assert_eq!((e.line, e.col), (2, 13), "{e}");
}

#[test]
fn the_sandbox_refuses_and_bounds() {
    let e = error_of("let a = [];\nfor i in 0..100000 { a.push(i); }");
    assert_eq!(e.line, 2, "{e}");
    assert!(e.message.contains("Size of array"), "{e}");
    let e = error_of("let s = \"x\";\nfor i in 0..20 { s += s; }");
    assert!(e.message.contains("Length of string"), "{e}");
    let e = error_of("surface(\"s\", |x, y| x);\nthrow \"boom\";");
    assert_eq!((e.line, e.message.as_str()), (2, "boom"), "{e}");
    let e = error_of("let v = nothing_here(1);");
    assert_eq!(e.line, 1, "{e}");
    assert!(e.message.contains("nothing_here"), "{e}");
    let e = error_of("let v = eval(\"1 + 1\");");
    assert!(e.message.contains("eval"), "{e}");
    let e = error_of("import \"os\" as os;");
    assert_eq!(e.line, 1, "{e}");
    let e = error_of("fn f(n) { f(n + 1) }\nf(0);");
    assert!(
        e.message.contains("Stack overflow") || e.message.contains("call"),
        "{e}"
    );
}

#[test]
fn params_are_uniforms_on_the_gpu_and_values_on_the_cpu() {
    let src = "param(\"height\", 0.5, 0, 2);\nsurface(\"p\", |x, y| height * x);";
    let set = ScriptSet::load(&[("p.rhai".into(), src.into())]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        set.params,
        vec![Param {
            name: "height".into(),
            default: 0.5,
            min: 0.0,
            max: 2.0
        }]
    );
    assert!(
        set.glsl.contains("uniform float rp_height;"),
        "{}",
        set.glsl
    );
    assert!(set.glsl.contains("(rp_height * r_x)"), "{}", set.glsl);
    assert_eq!(set.eval(1, 2.0, 0.0).unwrap(), 1.0);
    set.set_value("height", 1.5);
    assert_eq!(set.eval(1, 2.0, 0.0).unwrap(), 3.0);
    let e = error_of("param(\"h\", 5, 0, 1);");
    assert!(e.message.contains("outside [0, 1]"), "{e}");
    assert_eq!(e.line, 1);
    let e = error_of("param(\"two words\", 0, 0, 1);");
    assert!(e.message.contains("letters, digits"), "{e}");
}

#[test]
fn bindings_press_set_get_and_move_the_camera() {
    let src = "bind(\"b\", || {\n    press(\"f\");\n    set(\"z_scale\", get(\"z_scale\") * 2);\n    camera(10, 45, 12);\n});\nbind(\"g\", || press(\"x\"));\nbind(\"y\", || set(\"tess_inner\", 99));\n";
    let set = ScriptSet::load(&[("k.rhai".into(), src.into())]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        set.bound_keys(),
        vec![Key::Char('b'), Key::Char('g'), Key::Char('y')]
    );
    assert_eq!(
        set.warnings(),
        vec![
            "k.rhai:6:1: warning: bind(\"g\") shadows the key table's \"g\" (the binding wins)"
                .to_string()
        ]
    );
    let mut scene = Scene::default();
    set.press(Key::Char('b'), &mut scene).unwrap();
    assert_eq!((scene.function, scene.z_scale), (2, 2.0));
    assert_eq!(
        (scene.camera.theta, scene.camera.phi, scene.camera.dist),
        (10.0, 45.0, 12.0)
    );
    set.press(Key::Char('g'), &mut scene).unwrap();
    assert!(
        !scene.axes && !scene.wireframe,
        "g runs the binding (axes off), not wireframe"
    );
    let before = scene.clone();
    let e = set.press(Key::Char('y'), &mut scene).unwrap_err();
    assert!(
        e.to_string().starts_with("k.rhai:7:") && e.message.contains("out of range"),
        "{e}"
    );
    assert_eq!(scene, before, "a failing binding changes nothing");
    set.press(Key::Char('f'), &mut scene).unwrap();
    assert_eq!(scene.function, 3, "unbound keys use the table");
    let e = error_of("bind(\"??\", || 1);");
    assert!(e.message.contains("not a key"), "{e}");
    let e = error_of("get(\"z_scale\");");
    assert!(e.message.contains("inside at() and bind()"), "{e}");
}

#[test]
fn closures_loops_and_branches_translate() {
    let src = r#"
        fn bump(v) { if v > 0.0 { v * v } else { 0.0 } }
        surface("loop", |x, y| {
            let s = 0.0;
            for i in 0..4 { s += bump(x - i / 2) * 0.25; }
            let t = if y < 0 { -y } else { y };
            s + min(t, 1) + sign(x) * PI / 10
        });
    "#;
    let s = Script::load("t.rhai", src).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.surfaces.len(), 1);
    // i / 2 is a float division, as in GLSL.
    let (x, y) = (1.3f64, -0.4f64);
    let bump = |v: f64| if v > 0.0 { v * v } else { 0.0 };
    let expected: f64 = (0..4).map(|i| bump(x - i as f64 / 2.0) * 0.25).sum::<f64>()
        + 0.4
        + std::f64::consts::PI / 10.0;
    assert!((s.eval(0, x, y).unwrap() - expected).abs() < 1e-12);
    assert!(s.glsl.contains("for (int"), "{}", s.glsl);
}
