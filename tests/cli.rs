//! The command line as a user meets it: exit codes, one-line errors, files written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn relief(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run relief")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relief-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 2 and exactly one line on stderr that contains `needle`; no panic text.
fn assert_bad_input(args: &[&str], needle: &str) {
    let o = relief(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: one line, got:\n{err}");
    assert!(
        err.contains(needle),
        "{args:?}: {err:?} should mention {needle:?}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
}

#[test]
fn bad_command_lines_get_one_clear_line_and_exit_2() {
    let out = temp("bad").join("x.png");
    let out = out.to_str().unwrap();
    assert_bad_input(&["shot", "-o", out, "--keys", "f y g"], "unknown key \"y\"");
    assert_bad_input(&["shot", "-o", out, "--size", "900by600"], "900by600");
    assert_bad_input(&["shot", "-o", out, "--size", "0x600"], "0x600");
    assert_bad_input(
        &["shot", "-o", out, "--set", "z_scale"],
        "expected name=value",
    );
    assert_bad_input(
        &["shot", "-o", out, "--set", "zscale=2"],
        "unknown property \"zscale\"",
    );
    assert_bad_input(
        &["shot", "-o", out, "--set", "wireframe=maybe"],
        "wireframe: expected true or false",
    );
    assert_bad_input(
        &["shot", "-o", out, "--set", "tess_outer=65"],
        "tess_outer: 65 is out of range [1, 64]",
    );
    assert_bad_input(
        &["shot", "-o", out, "--set", "camera_phi=200"],
        "camera_phi",
    );
    assert_bad_input(
        &["shot", "-o", out, "--set", "stereo=triple"],
        "mono, anaglyph or double",
    );
    assert_bad_input(&["shot", "-o", out, "--time", "-1"], "--time");
    assert_bad_input(&["shot", "-o", out, "--aov", "depth"], "depth");
    assert_bad_input(&["shot", "-o", out, "--aov", "position"], ".exr");
    assert_bad_input(
        &["shot", "--root", "/no/such/dir", "-o", out],
        "/no/such/dir",
    );
    assert_bad_input(&["shot"], "-o");
    assert_bad_input(&["frobnicate"], "frobnicate");
    assert!(!Path::new(out).exists(), "nothing is written on bad input");
}

#[test]
fn no_display_is_one_line_not_a_crash() {
    assert_bad_input(&[], "cannot open a window");
}

#[test]
fn a_missing_or_broken_shader_names_the_file() {
    let ws = temp("ws");
    let o = relief(&["init", ws.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(ws.join("shaders/surface.tesc")).unwrap();
    let out = ws.join("x.png");
    let args = [
        "shot",
        "--root",
        ws.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    assert_bad_input(&args, "shaders/surface.tesc: No such file");
    // A missing include names the including line.
    std::fs::write(
        ws.join("shaders/surface.tesc"),
        include_str!("../shaders/surface.tesc"),
    )
    .unwrap();
    std::fs::remove_file(ws.join("shaders/lighting.glsl")).unwrap();
    assert_bad_input(
        &args,
        "shaders/surface.frag:4:1: error: cannot include \"lighting.glsl\"",
    );
    // A compile error is reported against the user's file and line, in compiler style.
    std::fs::write(
        ws.join("shaders/lighting.glsl"),
        include_str!("../shaders/lighting.glsl"),
    )
    .unwrap();
    let frag = std::fs::read_to_string(ws.join("shaders/surface.frag")).unwrap();
    let broken = frag.replace(
        "vec3 n = normalize(vNormal);",
        "vec3 n = normalize(vNormall);",
    );
    let line = broken.lines().position(|l| l.contains("vNormall")).unwrap() + 1;
    std::fs::write(ws.join("shaders/surface.frag"), broken).unwrap();
    let o = relief(&args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let expected = format!("shaders/surface.frag:{line}:");
    assert!(
        err.lines()
            .any(|l| l.contains(&expected) && l.contains("error")),
        "{expected} in {err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn shot_writes_a_png_of_the_requested_size() {
    let dir = temp("png");
    let out = dir.join("f.png");
    let o = relief(&[
        "shot",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "320x200",
        "--keys",
        "f f",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap().into_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
    assert!(img.pixels().any(|p| p[0] > 100), "something lit is drawn");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shot_writes_float_exr_with_alpha_zero_background() {
    let dir = temp("exr");
    let out = dir.join("p.exr");
    let o = relief(&["shot", "--aov", "position", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap();
    assert!(
        matches!(img, image::DynamicImage::ImageRgba32F(_)),
        "float32 RGBA"
    );
    let img = img.into_rgba32f();
    assert_eq!(img.get_pixel(5, 5).0, [0.0; 4], "the corner is background");
    let p = img.get_pixel(450, 450);
    assert_eq!(p[3], 1.0, "the centre-bottom is surface");
    assert!(
        (p[2] - 0.5 * (p[0] * p[0] - p[1] * p[1])).abs() < 1e-3,
        "z = Fct1(x, y): {p:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn print_state_shows_the_state_after_keys_and_sets() {
    let o = relief(&[
        "shot",
        "--print-state",
        "--keys",
        "f f i u PLUS s",
        "--set",
        "wireframe=on",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    for line in [
        "function=3",
        "tess_inner=41",
        "tess_outer=41",
        "z_scale=1.1",
        "stereo=anaglyph",
        "wireframe=true",
        "light0_position=-0.7,-1,1.5",
    ] {
        assert!(text.lines().any(|l| l == line), "{line} in:\n{text}");
    }
}

#[test]
fn init_writes_the_defaults_and_keeps_edits() {
    let dir = temp("init");
    let o = relief(&["init", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        dir.join("shaders/surface.tese").is_file()
            && dir.join("scripts").is_dir()
            && dir.join("textures").is_dir()
    );
    std::fs::write(dir.join("shaders/deco.frag"), "mine").unwrap();
    let o = relief(&["init", dir.to_str().unwrap()]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("existing kept"));
    assert_eq!(
        std::fs::read_to_string(dir.join("shaders/deco.frag")).unwrap(),
        "mine"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_embedded_defaults_render_the_same_frame_as_the_repo() {
    // An empty folder has no shaders/: the binary's embedded copies are used.
    let dir = temp("embedded");
    let a = dir.join("a.png");
    let b = dir.join("b.png");
    let o = relief(&[
        "shot",
        "--root",
        dir.to_str().unwrap(),
        "-o",
        a.to_str().unwrap(),
        "--size",
        "300x200",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = relief(&["shot", "-o", b.to_str().unwrap(), "--size", "300x200"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        image::open(&a).unwrap().into_rgba8(),
        image::open(&b).unwrap().into_rgba8()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn relief_env(args: &[&str], key: &str, value: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env(key, value)
        .output()
        .expect("run relief")
}

#[test]
fn an_old_opengl_is_named_with_its_version() {
    // Mesa can pretend to offer only OpenGL 3.3.
    let dir = temp("old-gl");
    let out = dir.join("x.png");
    let o = relief_env(
        &["shot", "-o", out.to_str().unwrap()],
        "MESA_GL_VERSION_OVERRIDE",
        "3.3",
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("OpenGL 4.1") && err.contains("3.3"), "{err}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_gl_driver_at_all_is_one_clear_line() {
    // With no EGL vendor library and no display, neither the EGL device nor the hidden
    // window can give a context: one line names both reasons.
    let dir = temp("no-gl");
    let out = dir.join("x.png");
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(["shot", "-o", out.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent.json")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("RELIEF_HEADLESS")
        .output()
        .expect("run relief");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("relief: no OpenGL context: EGL device: cannot list EGL devices")
            && err.contains("; hidden window: DISPLAY is not set"),
        "{err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_lints_every_program_and_sets_the_exit_code() {
    let ws = temp("check");
    let root = ws.to_str().unwrap();
    assert!(relief(&["init", root]).status.success());
    let clean = relief(&["check", root]);
    assert_eq!(clean.status.code(), Some(0), "{}", stderr(&clean));
    assert!(
        clean.stdout.is_empty(),
        "a clean check prints no diagnostics"
    );
    // One error in each program, one of them inside an include.
    let tese = ws.join("shaders/surface.tese");
    let text = std::fs::read_to_string(&tese)
        .unwrap()
        .replace("vParam = xy;", "vParam = xyz;");
    let line = text
        .lines()
        .position(|l| l.contains("vParam = xyz;"))
        .unwrap()
        + 1;
    std::fs::write(&tese, text).unwrap();
    let deco = ws.join("shaders/deco.frag");
    std::fs::write(
        &deco,
        "#version 410 core\nout vec4 fragColor;\nvoid main() {\n    fragColor = nothing;\n}\n",
    )
    .unwrap();
    let o = relief(&["check", root]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(1), "{out}{}", stderr(&o));
    let tese_line = format!("{}:{line}:14: error: `xyz' undeclared", tese.display());
    let deco_line = format!("{}:4:17: error: `nothing' undeclared", deco.display());
    assert!(out.lines().any(|l| l == tese_line), "{tese_line} in\n{out}");
    assert!(out.lines().any(|l| l == deco_line), "{deco_line} in\n{out}");
    assert!(
        stderr(&o).contains("5 program(s), 2 error(s)"),
        "{}",
        stderr(&o)
    );
    // Scripts are checked too, with their position.
    std::fs::write(
        ws.join("scripts/extra.rhai"),
        "surface(\"e\", |x, y| {\n    let a = [x];\n    x\n});\n",
    )
    .unwrap();
    let o = relief(&["check", root]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(1));
    let script_line = format!(
        "{}:2:13: error: arrays can't be translated to GLSL",
        ws.join("scripts/extra.rhai").display()
    );
    assert!(
        out.lines().any(|l| l == script_line),
        "{script_line} in\n{out}"
    );
    std::fs::remove_file(ws.join("scripts/extra.rhai")).unwrap();
    // A file path checks its workspace; an unknown path is bad usage.
    let o = relief(&["check", deco.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert_bad_input(&["check", "/no/such/path"], "/no/such/path");
    let _ = std::fs::remove_dir_all(&ws);
}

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

#[test]
fn test_shards_run_every_script_exactly_once_and_name_themselves() {
    let dir = temp("shards");
    let names = ["a", "b", "c", "d", "e"];
    for (i, n) in names.iter().enumerate() {
        std::fs::write(
            dir.join(format!("{n}.rhai")),
            format!("assert({i} + 1 > 0, \"{n}\");\n"),
        )
        .unwrap();
    }
    let mut ran = Vec::new();
    for k in 1..=3 {
        let junit = dir.join(format!("junit-{k}.xml"));
        let shard = format!("{k}/3");
        let o = relief(&[
            "test",
            dir.to_str().unwrap(),
            "--shard",
            &shard,
            "--junit",
            junit.to_str().unwrap(),
        ]);
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(o.status.success(), "{out}{}", stderr(&o));
        let lines: Vec<&str> = out.lines().collect();
        assert!(lines[0].starts_with(&format!("shard {shard}: ")), "{out}");
        for l in &lines {
            if let Some(rest) = l.strip_prefix("ok   ") {
                ran.push(rest.split(' ').next().unwrap().to_string());
            }
        }
        let xml = std::fs::read_to_string(&junit).unwrap();
        assert!(
            xml.contains(&format!("name=\"relief test (shard {shard})\"")),
            "{xml}"
        );
    }
    let expected: Vec<String> = names
        .iter()
        .map(|n| dir.join(format!("{n}.rhai")).display().to_string())
        .collect();
    assert_eq!(
        ran, expected,
        "the shards in order are every script once, by path"
    );
    let o = relief(&["test", dir.to_str().unwrap(), "--shard", "0/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected K/N with 1 <= K <= N"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shot_stats_print_the_triangles_and_gpu_times() {
    let o = relief(&[
        "shot",
        "--stats",
        "--set",
        "tess_inner=9",
        "--set",
        "tess_outer=9",
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{out}{}", stderr(&o));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "primitives=162", "2 x 9^2: {out}");
    for (line, name) in lines[1..]
        .iter()
        .zip(["gpu_surface_ms", "gpu_deco_ms", "gpu_frame_ms"])
    {
        let value = line
            .strip_prefix(&format!("{name}="))
            .unwrap_or_else(|| panic!("{out}"));
        assert!(value.parse::<f64>().is_ok_and(|v| v >= 0.0), "{line}");
    }
    assert_eq!(lines.len(), 4, "{out}");
}

/// A shot links only the programs it draws with (README, Performance), so a broken heat
/// shader fails a heat-view shot with its file:line, and leaves a shaded shot alone.
#[test]
fn a_shot_fails_on_the_broken_program_it_draws_with() {
    let ws = temp("heat");
    let root = ws.to_str().unwrap();
    assert!(relief(&["init", root]).status.success());
    let heat = ws.join("shaders/heat.frag");
    let mut text = std::fs::read_to_string(&heat).unwrap();
    let line = text.lines().count() + 1;
    text.push_str("oops\n");
    std::fs::write(&heat, text).unwrap();
    let png = ws.join("x.png");
    let out = png.to_str().unwrap();
    let o = relief(&["--root", root, "shot", "-o", out, "--set", "view=heat"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let want = format!("{}:{line}:1: error:", heat.display());
    assert!(stderr(&o).contains(&want), "{want} in {}", stderr(&o));
    assert!(
        !png.exists(),
        "no picture from a program that did not build"
    );
    let o = relief(&["--root", root, "shot", "-o", out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(png.exists());
    let _ = std::fs::remove_dir_all(&ws);
}
