//! The headless fallback: where no EGL device exists, `shot`, `record`, `test` and `check`
//! make their context through the window system (GLX with no drawable here, WGL on a hidden
//! window on Windows, CGL on macOS) and render through the same framebuffer path, so the
//! picture is the same.
//!
//! EGL is made unavailable as on a machine without it: `__EGL_VENDOR_LIBRARY_FILENAMES` pointing
//! at nothing leaves glvnd's libEGL with no vendor. Needs Xvfb (`apt-get install xvfb`); without
//! it the tests fail, naming the package.

use crate::common::xvfb;

use relief::capture::golden::{compare, Tolerance};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use xvfb::Xvfb;

const NO_EGL: (&str, &str) = ("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent.json");

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("headless")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `relief ARGS` in the repo (a workspace), with `env` set and DISPLAY as given.
fn relief(args: &[&str], display: Option<&str>, env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_relief"));
    cmd.args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("RUST_LOG", "relief::gpu=info")
        .env_remove("RELIEF_HEADLESS")
        .env_remove("WAYLAND_DISPLAY");
    match display {
        Some(d) => cmd.env("DISPLAY", d),
        None => cmd.env_remove("DISPLAY"),
    };
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("run relief")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Which context the run was drawn with, from relief's own log line.
fn backend(o: &Output) -> &'static str {
    let err = stderr(o);
    if err.contains("through the window system (GLX") {
        "window"
    } else if err.contains("through an EGL device") {
        "egl"
    } else {
        panic!("no headless context was logged:\n{err}")
    }
}

fn shot(display: Option<&str>, env: &[(&str, &str)], out: &Path, keys: &str) -> Output {
    let o = relief(
        &["shot", "-o", out.to_str().unwrap(), "--keys", keys],
        display,
        env,
    );
    assert!(o.status.success(), "relief shot: {}", stderr(&o));
    o
}

fn assert_same_picture(a: &Path, b: &Path) {
    let a_img = image::open(a).unwrap().to_rgba8();
    let b_img = image::open(b).unwrap().to_rgba8();
    let tol = Tolerance::default();
    let (c, _) = compare(&a_img, &b_img, &tol).unwrap();
    assert!(
        c.passes(&tol),
        "{} and {} differ beyond the golden tolerance: score {:.4}, {} bad pixels",
        a.display(),
        b.display(),
        c.score,
        c.bad_pixels
    );
}

#[test]
fn without_egl_the_hidden_window_renders_the_egl_picture() {
    xvfb::require_tools();
    let x = Xvfb::start();
    let d = dir("fallback");
    // A scene with a texture, stereo and the axes: the states that touch the most GL.
    for (name, keys) in [
        ("default", "x"),
        ("anaglyph", "e e s f f f f f f"),
        ("double", "s s g"),
    ] {
        let egl = d.join(format!("{name}-egl.png"));
        let win = d.join(format!("{name}-window.png"));
        let o = shot(None, &[], &egl, keys);
        assert_eq!(backend(&o), "egl");
        let o = shot(Some(&x.display), &[NO_EGL], &win, keys);
        assert_eq!(backend(&o), "window", "EGL was made unavailable");
        assert_same_picture(&win, &egl);
    }
    // The comparison has teeth: another scene is not within the tolerance.
    let other = d.join("other.png");
    shot(None, &[], &other, "f");
    let (c, _) = compare(
        &image::open(&other).unwrap().to_rgba8(),
        &image::open(d.join("default-window.png"))
            .unwrap()
            .to_rgba8(),
        &Tolerance::default(),
    )
    .unwrap();
    assert!(!c.passes(&Tolerance::default()), "score {}", c.score);
}

#[test]
fn relief_headless_forces_the_backend() {
    xvfb::require_tools();
    let x = Xvfb::start();
    let d = dir("forced");
    // window, although an EGL device exists.
    let o = shot(
        Some(&x.display),
        &[("RELIEF_HEADLESS", "window")],
        &d.join("w.png"),
        "",
    );
    assert_eq!(backend(&o), "window");
    // egl, with EGL unavailable: no fallback, one line, exit 2.
    let o = relief(
        &["shot", "-o", d.join("e.png").to_str().unwrap()],
        Some(&x.display),
        &[NO_EGL, ("RELIEF_HEADLESS", "egl")],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    let last = err.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("relief: ") && last.contains("EGL"),
        "{err}"
    );
    assert!(!last.contains("window system"), "{err}");
    assert!(!d.join("e.png").exists());
    // A value that is neither.
    let o = relief(
        &["shot", "-o", d.join("x.png").to_str().unwrap()],
        None,
        &[("RELIEF_HEADLESS", "glx")],
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o).trim(),
        "relief: no OpenGL context: RELIEF_HEADLESS=glx: expected egl, window or auto"
    );
}

#[test]
fn test_record_and_check_run_through_the_fallback() {
    xvfb::require_tools();
    let x = Xvfb::start();
    let d = dir("verbs");
    // relief test: scene scripts against their goldens, made with EGL.
    let o = relief(
        &[
            "test",
            "tests/scenes/e01_default.rhai",
            "tests/scenes/e12_stereo.rhai",
            "tests/scenes/timeline_captions.rhai",
        ],
        Some(&x.display),
        &[NO_EGL],
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}\n{}", stderr(&o));
    assert_eq!(backend(&o), "window");
    assert!(out.lines().any(|l| l == "3 passed, 0 failed"), "{out}");
    // relief record: the same frames as through EGL.
    let script = d.join("t.rhai");
    std::fs::write(
        &script,
        "caption(\"fallback\", 0.1);\ntween(\"z_scale\", 2.0, 0.1);\nwait(0.1);\n",
    )
    .unwrap();
    for (sub, env) in [("egl", vec![]), ("window", vec![NO_EGL])] {
        let out = d.join(sub);
        let o = relief(
            &[
                "record",
                script.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--fps",
                "10",
            ],
            Some(&x.display),
            &env,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(backend(&o), sub);
    }
    for frame in ["frame_00000.png", "frame_00001.png"] {
        assert_same_picture(&d.join("window").join(frame), &d.join("egl").join(frame));
    }
    // relief check compiles through it too.
    let o = relief(&["check"], Some(&x.display), &[NO_EGL]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(backend(&o), "window");
}

#[test]
fn a_display_without_opengl_configs_is_one_line_and_exit_2_for_the_window_too() {
    xvfb::require_tools();
    // An 8-bit screen: GLX and EGL on it offer no config relief can use.
    let x = Xvfb::start_screen("900x700x8");
    let out = dir("eight-bit").join("x.png");
    let out = out.to_str().unwrap();
    // The window, then shot through the window-system backend.
    for args in [&[][..], &["shot", "-o", out][..]] {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_relief"));
        cmd.args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("DISPLAY", &x.display)
            .env("RELIEF_HEADLESS", "window");
        let mut child = cmd
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("run relief");
        let status = xvfb::wait_timeout(&mut child, std::time::Duration::from_secs(20));
        let Some(status) = status else {
            xvfb::stop(&mut child);
            panic!("relief {args:?} went on with an 8-bit screen instead of refusing");
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        // Mesa's libEGL may add its own warnings; relief says one line.
        let ours: Vec<&str> = err.lines().filter(|l| !l.starts_with("libEGL ")).collect();
        assert_eq!(status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(ours.len(), 1, "{args:?}: {err}");
        assert!(
            ours[0].starts_with("relief: no OpenGL context: ") && !ours[0].contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_gl_version_the_server_refuses_is_one_line_not_xlibs_exit() {
    xvfb::require_tools();
    let x = Xvfb::start();
    // GLX answers the 4.1 core request with an X error (GLXBadFBConfig). relief's Xlib error
    // handler gives it to glutin, which makes it this context's error; Xlib's default handler
    // would print it and end the process with exit 1.
    let out = dir("version").join("x.png");
    let o = relief(
        &["shot", "-o", out.to_str().unwrap()],
        Some(&x.display),
        &[
            ("RELIEF_HEADLESS", "window"),
            ("MESA_GL_VERSION_OVERRIDE", "3.3"),
        ],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let ours: Vec<&str> = err.lines().filter(|l| l.starts_with("relief: ")).collect();
    assert_eq!(
        ours,
        ["relief: OpenGL 4.1 core with tessellation is required, but this context is not offered by GLX 1.4 ([a7] GLXBadFBConfig)"],
        "{err}"
    );
    assert!(!err.contains("X Error of failed request"), "{err}");
}
