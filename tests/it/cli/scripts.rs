//! Scripts on the command line: surfaces selected by name, params set like properties,
//! key bindings run by shot.

use super::*;

#[test]
fn a_script_argument_adds_surfaces_selected_by_name() {
    let dir = temp("script-arg");
    let script = dir.join("bowl.rhai");
    std::fs::write(
        &script,
        "fn bowl(x, y) { 0.25 * (x * x + y * y) }\nsurface(\"bowl\", bowl);\n",
    )
    .unwrap();
    let exr = dir.join("p.exr");
    let o = relief(&[
        "shot",
        script.to_str().unwrap(),
        "--aov",
        "position",
        "-o",
        exr.to_str().unwrap(),
        "--set",
        "function=bowl",
        "--print-state",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout)
        .lines()
        .any(|l| l == "function=7"));
    let img = image::open(&exr).unwrap().into_rgba32f();
    let p = img.get_pixel(450, 450);
    assert!(
        (p[2] - 0.25 * (p[0] * p[0] + p[1] * p[1])).abs() < 1e-3,
        "{p:?}"
    );
    // A script that can't be translated: one line with file:line:col, exit 2.
    std::fs::write(
        &script,
        "surface(\"s\", |x, y| {\n    let a = [x];\n    x\n});\n",
    )
    .unwrap();
    assert_bad_input(
        &[
            "shot",
            script.to_str().unwrap(),
            "-o",
            exr.to_str().unwrap(),
        ],
        &format!(
            "{}:2:13: error: arrays can't be translated to GLSL",
            script.display()
        ),
    );
    // transpile reports the same, as a failed check (exit 1).
    let o = relief(&["transpile", script.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("arrays can't be translated"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn script_params_are_set_like_properties_and_reach_the_gpu() {
    let dir = temp("params");
    let script = dir.join("p.rhai");
    std::fs::write(
        &script,
        "param(\"height\", 0.5, 0, 2);\nsurface(\"lift\", |x, y| height * x * x);\n",
    )
    .unwrap();
    let exr = dir.join("p.exr");
    let args = |h: &str| {
        vec![
            "shot".to_string(),
            script.display().to_string(),
            "--aov".into(),
            "position".into(),
            "-o".into(),
            exr.display().to_string(),
            "--set".into(),
            "function=lift".into(),
            "--set".into(),
            format!("height={h}"),
            "--print-state".into(),
        ]
    };
    let run = |h: &str| {
        let a = args(h);
        relief(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let o = run("1.5");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout)
        .lines()
        .any(|l| l == "height=1.5"));
    let img = image::open(&exr).unwrap().into_rgba32f();
    let p = img.get_pixel(450, 450);
    assert!((p[2] - 1.5 * p[0] * p[0]).abs() < 1e-3, "{p:?}");
    let o = run("3");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("height: 3 is out of range [0, 2]"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn script_bindings_run_for_keys_in_shot() {
    let dir = temp("bind");
    let script = dir.join("k.rhai");
    std::fs::write(
        &script,
        "bind(\"b\", || { press(\"f\"); press(\"f\"); set(\"wireframe\", true); });\n",
    )
    .unwrap();
    let o = relief(&[
        "shot",
        script.to_str().unwrap(),
        "--keys",
        "b",
        "--print-state",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        out.lines().any(|l| l == "function=3") && out.lines().any(|l| l == "wireframe=true"),
        "{out}"
    );
    // Without the script, b is an unknown key.
    assert_bad_input(
        &["shot", "--keys", "b", "--print-state"],
        "unknown key \"b\"",
    );
    // A binding that shadows the table is allowed, with a warning.
    std::fs::write(&script, "bind(\"x\", || press(\"g\"));\n").unwrap();
    let o = relief(&[
        "shot",
        script.to_str().unwrap(),
        "--keys",
        "x",
        "--print-state",
    ]);
    assert!(o.status.success());
    assert!(
        stderr(&o).contains("warning: bind(\"x\") shadows the key table's \"x\""),
        "{}",
        stderr(&o)
    );
    assert!(String::from_utf8_lossy(&o.stdout)
        .lines()
        .any(|l| l == "wireframe=true"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Rhai sandbox holds: a script finds no function that reads, writes or lists files,
/// starts a process or reaches the network (each attempt is an error at its line and
/// touches nothing), allocates only within bounds, and cannot write to stdout, where a
/// grading run's child reports to its parent.
#[test]
fn scripts_cannot_reach_files_processes_the_network_or_stdout() {
    let dir = temp("sandbox");
    let script = dir.join("t.rhai");
    let run = |body: &str| {
        std::fs::write(&script, format!("assert(true);\n{body}\n")).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_relief"))
            .args(["test", "t.rhai"])
            .current_dir(&dir)
            .env_remove("RELIEF_HEADLESS")
            .output()
            .unwrap();
        (String::from_utf8_lossy(&o.stdout).into_owned(), stderr(&o))
    };
    let attempts = [
        (
            "open_file(\"/etc/hostname\");",
            "Function not found: open_file",
        ),
        ("read_dir(\"/\");", "Function not found: read_dir"),
        (
            "write_file(\"made\", \"x\");",
            "Function not found: write_file",
        ),
        ("system(\"touch made\");", "Function not found: system"),
        ("exec(\"touch\", [\"made\"]);", "Function not found: exec"),
        ("spawn(\"touch made\");", "'spawn' is a reserved keyword"),
        (
            "http_get(\"http://127.0.0.1/\");",
            "Function not found: http_get",
        ),
        ("env(\"HOME\");", "Function not found: env"),
        (
            "import \"/etc/hostname\" as h;",
            "'import' is a reserved keyword",
        ),
        ("eval(\"1\");", "reserved keyword 'eval' is disabled"),
        (
            "let s = \"x\"; loop { s += s; }",
            "Length of string too large",
        ),
        (
            "let a = []; loop { a.push(1); }",
            "Size of array/BLOB too large",
        ),
    ];
    for (body, error) in attempts {
        let (out, err) = run(body);
        let line = out.lines().find(|l| l.contains("t.rhai:2:"));
        assert!(
            line.is_some_and(|l| l.contains(&format!("error: {error}"))),
            "{body}: {out}{err}"
        );
        assert!(out.ends_with("0 passed, 1 failed\n"), "{body}: {out}");
    }
    assert!(!dir.join("made").exists());
    // print and debug: stderr only, so they cannot forge a child's report.
    let (out, err) = run("print(\"{\\\"done\\\": {}}\");\ndebug(\"x\");");
    assert!(!out.contains("done"), "{out}");
    assert!(err.contains("{\"done\": {}}"), "{err}");
    assert!(
        err.contains("relief: debug at line 3, position 1: \"x\""),
        "{err}"
    );
}
