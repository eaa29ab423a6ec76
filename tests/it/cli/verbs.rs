//! The verbs beyond shot: check, test shards and load errors, shot --stats, and contexts that cannot be had
//! (an old OpenGL, no driver at all).

use super::*;

fn relief_env(args: &[&str], key: &str, value: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env(key, value)
        .output()
        .expect("run relief")
}

#[test]
fn the_version_names_the_release_and_the_commit() {
    let o = relief_env(&["--version"], "RELIEF_UNUSED", "");
    assert!(o.status.success());
    let printed = String::from_utf8_lossy(&o.stdout).trim().to_string();
    // In a git checkout (CI's clone, a developer's tree), build.rs stamps HEAD's short hash.
    let head = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let commit = head.unwrap_or_else(|| "unknown commit".into());
    assert_eq!(
        printed,
        format!("relief {} ({commit})", env!("CARGO_PKG_VERSION"))
    );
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
            && err.contains("; window system: DISPLAY is not set"),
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

/// A shot links only the programs it draws with (docs/performance.md), so a broken heat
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

#[test]
fn test_lists_every_broken_script_of_the_workspace_each_at_its_line() {
    let ws = temp("two-broken");
    let o = relief(&["init", ws.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(ws.join("scripts/a.rhai"), "let = 1;\n").unwrap();
    std::fs::write(ws.join("scripts/b.rhai"), "\nfn f(x { x }\n").unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/e01_default.rhai");
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(["test", scene.to_str().unwrap()])
        .current_dir(&ws)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(1), "{out}");
    let expected = format!(
        "FAIL {}\n     scripts/a.rhai:1:5: error: Expecting name of a variable\n     scripts/b.rhai:2:8: error: Expecting ',' to separate the parameters of function 'f'\n0 passed, 1 failed\n",
        scene.display()
    );
    assert_eq!(out, expected);
    let _ = std::fs::remove_dir_all(&ws);
}
