//! The command line as a user meets it: exit codes, one-line errors, files written.
//! This file holds the bad inputs, shots and init; scripts and the other verbs are its
//! modules.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod release;
mod scripts;
mod verbs;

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
        include_str!("../../../shaders/surface.tesc"),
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
        include_str!("../../../shaders/lighting.glsl"),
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
    // A JPEG of the same frame: its colours (JPEG has no alpha), within its compression.
    let jpg = dir.join("f.jpg");
    let args = [
        "shot",
        "-o",
        jpg.to_str().unwrap(),
        "--size",
        "320x200",
        "--keys",
        "f f",
    ];
    let o = relief(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let lossy = image::open(&jpg).unwrap().into_rgba8();
    assert_eq!(lossy.dimensions(), (320, 200));
    let off: f64 = img
        .pixels()
        .zip(lossy.pixels())
        .map(|(a, b)| {
            (0..3)
                .map(|i| (a[i] as f64 - b[i] as f64).abs())
                .sum::<f64>()
                / 3.0
        })
        .sum::<f64>()
        / (320.0 * 200.0);
    assert!(
        off < 3.0,
        "the JPEG is {off:.2} levels from the PNG on average"
    );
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
