//! Live errors in the window: a broken shader, a broken script, a workspace broken before
//! the window opens; the last good frame stays and the first good save goes live.

use super::*;

/// A shader saved with an error shows the error panel over the last good frame; the fixed
/// save restores the frame. Escape quits.
#[test]
fn a_broken_shader_shows_the_error_panel_over_the_last_good_frame() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("overlay");
    let mut win = Window::open(&x, &ws.0, "overlay");
    let good = win.settle(None, "good");
    assert_eq!(good.dimensions(), (W, H));
    assert_eq!(win.title(), "relief");

    let frag = ws.0.join("shaders/surface.frag");
    let source = std::fs::read_to_string(&frag).unwrap();
    std::fs::write(&frag, format!("{source}\nthis is not GLSL\n")).unwrap();
    let broken = win.settle(Some(&good), "broken-shader");
    assert_error_panel(&good, &broken);
    let title = win.title();
    eprintln!("e2e: title {title:?}");
    assert!(
        title.starts_with("relief") && title.contains("surface.frag:") && title.contains("error"),
        "the title names the error: {title:?}"
    );

    std::fs::write(&frag, &source).unwrap();
    let fixed = win.settle(Some(&broken), "fixed-shader");
    win.assert_same(&fixed, &good, "the fixed save restores the frame");
    assert_eq!(win.title(), "relief", "the title is clean again");

    let status = win.quit("Escape");
    assert_eq!(status.code(), Some(0), "Escape: relief exits with 0");
}

/// A script saved with an error shows the error panel over the last good frame, on stderr and
/// in the title; the fixed save plus a new script restores the frame and puts the new surface
/// into the f cycle.
#[test]
fn a_broken_script_shows_the_error_panel_and_a_new_script_joins_the_f_cycle() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("script");
    let mut win = Window::open(&x, &ws.0, "script");
    let good = win.settle(None, "good");
    assert_eq!(good.dimensions(), (W, H));
    assert_eq!(win.title(), "relief");

    // --- an untranslatable surface: the scripts stay as they were
    let surfaces = ws.0.join("scripts/surfaces.rhai");
    let source = std::fs::read_to_string(&surfaces).unwrap();
    std::fs::write(
        &surfaces,
        format!("{source}\nsurface(\"bad\", |x, y| x.len());\n"),
    )
    .unwrap();
    let broken = win.settle(Some(&good), "broken-script");
    assert_error_panel(&good, &broken);
    let is_error = |l: &str| l.contains("surfaces.rhai:") && l.contains("can't be translated");
    let line = win.wait_stderr("naming the script error", is_error);
    assert!(
        line.contains("error") && line.contains("x.len()"),
        "stderr: the error names the expression: {line:?}"
    );
    let title = win.title();
    eprintln!("e2e: title {title:?}");
    assert!(
        title.starts_with("relief")
            && title.contains("surfaces.rhai:")
            && title.contains("can't be translated"),
        "the title names the script error: {title:?}"
    );

    // --- a new script first (the set still fails on surfaces.rhai), then the fix: the next
    // good load has the six course functions and then "extra". Not flat: function 0 is flat,
    // and 1 + 6 presses of f would wrap to it in a cycle without "extra".
    std::fs::write(
        ws.0.join("scripts/zz_extra.rhai"),
        "surface(\"extra\", |x, y| 0.5 * x);\n",
    )
    .unwrap();
    std::fs::write(&surfaces, &source).unwrap();
    let fixed = win.settle(Some(&broken), "fixed-script");
    // Reference frames of the new workspace, rendered while the window is checked.
    let extra_shot = win.shot("extra", &["--set", "function=extra"]);
    let flat_shot = win.shot("flat", &["--set", "function=0"]);
    win.assert_same(&fixed, &good, "the fixed save restores the frame");
    win.wait_stderr("saying all is good", |l| l.contains("all good again"));
    assert_eq!(win.title(), "relief", "the title is clean again");
    let stderr = std::fs::read_to_string(&win.stderr_path).unwrap();
    assert_eq!(
        stderr.lines().filter(|l| is_error(l)).count(),
        1,
        "stderr: the script error is printed once{}",
        win.stderr()
    );

    // --- f six times from function 1: the 7th surface, "extra"
    let (extra, flat) = (extra_shot.image(), flat_shot.image());
    let distinct = differing(&extra, &flat, CHANGE_LEVELS);
    assert!(
        distinct > CHANGED_PIXELS,
        "relief shot: extra is not the flat surface 0 ({distinct} px differ)"
    );
    win.keys(&["f", "f", "f", "f", "f", "f"]);
    let f6 = win.settle(Some(&fixed), "f6-extra");
    win.assert_same(&f6, &extra, "f x6 = relief shot --set function=extra");
    // and one more wraps to the flat surface 0: the cycle has eight entries now
    win.keys(&["f"]);
    let f7 = win.settle(Some(&f6), "f7-flat");
    win.assert_same(&f7, &flat, "f x7 = relief shot --set function=0");

    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}

/// A workspace broken before the window opens: the window still opens, on the embedded
/// defaults under the error panel, and goes live on the first good save. The headless verbs
/// keep exit 2.
#[test]
fn a_workspace_broken_at_start_up_opens_the_window_and_goes_live_on_the_first_good_save() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("broken-start");
    let frag = ws.0.join("shaders/surface.frag");
    let surfaces = ws.0.join("scripts/surfaces.rhai");
    let (frag_src, script_src) = (
        std::fs::read_to_string(&frag).unwrap(),
        std::fs::read_to_string(&surfaces).unwrap(),
    );
    std::fs::write(&frag, format!("{frag_src}\nthis is not GLSL\n")).unwrap();
    std::fs::write(
        &surfaces,
        format!("{script_src}\nsurface(\"bad\", |x, y| x +* y);\n"),
    )
    .unwrap();
    // Headless: exit 2 with the first error, as CI wants.
    let o = Command::new(relief_bin())
        .args(["shot", "--root"])
        .arg(&ws.0)
        .args(["-o", "/dev/null"])
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );

    let mut win = Window::open(&x, &ws.0, "broken-start");
    let broken = win.settle(None, "broken-at-start");
    assert_eq!(broken.dimensions(), (W, H), "the window opened");
    let title = win.title();
    assert!(
        title.contains("error") && title.contains("surfaces.rhai:"),
        "title: {title:?}"
    );
    win.wait_stderr("the script error", |l| {
        l.contains("surfaces.rhai:") && l.contains("error")
    });
    win.wait_stderr("the shader error", |l| {
        l.contains("surface.frag:") && l.contains("error")
    });

    // The first good saves: the script, then a shader that tints the surface red.
    std::fs::write(&surfaces, &script_src).unwrap();
    let red = frag_src.replace(
        "fragColor = vec4(blinnPhong(",
        "fragColor = vec4(vec3(1.0, 0.3, 0.3) * blinnPhong(",
    );
    assert_ne!(red, frag_src, "the tint applies to surface.frag");
    std::fs::write(&frag, &red).unwrap();
    // The programs build in the background: the frame to compare is the one after they
    // are all live, which the all-good line announces.
    win.wait_stderr("saying all is good", |l| l.contains("all good again"));
    let live = win.settle(Some(&broken), "live");
    let expected = win.shot("live", &[]).image();
    win.assert_same(&live, &expected, "the workspace's own shader is live");
    assert_eq!(win.title(), "relief", "the title is clean again");
    let status = win.quit("q");
    assert_eq!(status.code(), Some(0));
}

/// F2 under a broken save: a missing `;` in surface_common.glsl (which several stages
/// include) is one error line; the checklist says the shaders do not compile and runs no
/// check until the fix, which runs them again.
#[test]
fn under_a_broken_save_f2_says_the_checks_wait_and_the_error_shows_once() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("f2-broken");
    // The lab's checks on the reference's shaders (`init --lab` keeps the files there), two
    // of them to keep the runs short.
    let o = Command::new(relief_bin())
        .args(["init", "--lab", "tp6"])
        .arg(&ws.0)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for entry in std::fs::read_dir(ws.0.join("checks")).unwrap() {
        let path = entry.unwrap().path();
        if path.is_file() && !["e10.rhai", "e11.rhai"].iter().any(|k| path.ends_with(k)) {
            std::fs::remove_file(path).unwrap();
        }
    }
    let env = [("RUST_LOG", "relief::app=info")];
    let mut win = Window::open_env(&x, &ws.0, "f2-broken", &[], &env);
    let good = win.settle(None, "good");
    win.keys(&["F2"]);
    let run = |l: &str| l.contains("checklist: 10 of 10 points");
    win.wait_stderr_within("the first run", Duration::from_secs(60), run);
    let shown = win.settle(Some(&good), "f2-shown");

    let common = ws.0.join("shaders/surface_common.glsl");
    let source = std::fs::read_to_string(&common).unwrap();
    let broken = source.replacen("(p + 2.0) / 4.0;", "(p + 2.0) / 4.0", 1);
    assert_ne!(broken, source, "the break applies to surface_common.glsl");
    std::fs::write(&common, &broken).unwrap();
    let says = "checklist: the shaders do not compile: the checks wait for a good save";
    win.wait_stderr_within("the checklist waiting", Duration::from_secs(60), |l| {
        l.contains(says)
    });
    let error = |l: &str| l.contains("surface_common.glsl:") && l.contains("error");
    let line = win.wait_stderr("the compile error", error);
    let text = std::fs::read_to_string(&win.stderr_path).unwrap();
    assert_eq!(
        text.lines().filter(|l| error(l)).count(),
        1,
        "the error is one line: {line}{}",
        win.stderr()
    );
    let _ = win.settle(Some(&shown), "f2-broken");
    assert_eq!(
        win.logged("checklist: 10 of 10"),
        1,
        "no run under the broken save"
    );

    std::fs::write(&common, &source).unwrap();
    win.wait_stderr_within("the run after the fix", Duration::from_secs(60), |l| {
        l.contains("checklist: the workspace is good again")
    });
    let started = Instant::now();
    while win.logged("checklist: 10 of 10") < 2 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the fix runs the checks again{}",
            win.stderr()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let status = win.quit("q");
    assert_eq!(status.code(), Some(0));
}
