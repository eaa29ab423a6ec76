//! A presenter's steps in the window (docs/scripting.md, "Presenting"): a script whose four
//! steps hold makes the window wait at each; `]` goes on, `[` back, `\` to the first, and the
//! F12 frame of a step is `relief shot SCRIPT --step N`'s, pixel for pixel, however the
//! window got there, the presentation remote's PageDown and PageUp included. F3 shows the
//! step list, F11 hides it (full screen; under Xvfb, with no window manager, the window
//! keeps its size) and gives it back; a key past the last step is one line.

use super::*;

/// Four holds, each changing the scene at its instant; the waits are short so that a hold
/// that did not hold would be seen passed within the test's pause.
const TALK: &str = r#"step("Flat", #{hold: true});
wait(0.2);
step("Tall", #{hold: true});
set("z_scale", 2);
caption("facteurZ 2", 60);
wait(0.2);
step("Wire", #{hold: true});
set("wireframe", true);
wait(0.2);
step("Ripples", #{hold: true});
set("function", 3);
wait(0.2);
"#;

/// F12's next frame, `relief-NNN.png` in the workspace, once relief says it saved it.
fn f12(win: &mut Window, n: usize) -> image::RgbaImage {
    let name = format!("relief-{n:03}.png");
    win.keys(&["F12"]);
    win.wait_stderr(&format!("saving {name}"), |l| {
        l.starts_with("relief: saved") && l.ends_with(&name)
    });
    image::open(win.ws.join(&name)).unwrap().into_rgba8()
}

/// `frame` is `expected` pixel for pixel; else both are left to look at.
fn assert_exact(
    win: &mut Window,
    frame: &image::RgbaImage,
    expected: &image::RgbaImage,
    what: &str,
) {
    if frame != expected {
        let rgb = |i: &image::RgbaImage| image::DynamicImage::ImageRgba8(i.clone()).into_rgb8();
        let bad = differing(&rgb(frame), &rgb(expected), 0);
        let a = win.save(&rgb(frame), &format!("{what}.actual"));
        let e = win.save(&rgb(expected), &format!("{what}.expected"));
        panic!(
            "{what}: {bad} pixels differ; see {} and {}{}",
            a.display(),
            e.display(),
            win.stderr()
        );
    }
}

/// Waits for relief's `nth` line (from 1) that says which step the play is at (not the
/// "on from" ones) and returns it: the test compares the frame first, then the line, so a
/// key that goes to the wrong step fails on the pixels.
fn step_line(win: &Window, nth: usize) -> String {
    let said = |l: &&String| l.starts_with("relief: step ");
    let lines = win.wait_lines(&format!("step line {nth}"), STEP_TIMEOUT, |lines| {
        lines.iter().filter(said).count() >= nth
    });
    lines.iter().filter(said).nth(nth - 1).unwrap().clone()
}

/// `line` says the play is at step `n` of the four.
fn assert_at(line: &str, n: usize) {
    let want = format!("relief: step {n} of 4:");
    assert!(line.starts_with(&want), "{want:?} expected: {line:?}");
}

#[test]
fn the_step_keys_go_to_the_frames_relief_shot_step_gives() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("steps");
    let script = ws.0.join("TALK.rhai");
    std::fs::write(&script, TALK).unwrap();
    let mut win = Window::open_with(&x, &ws.0, "steps", &["TALK.rhai"]);
    let (script, size) = (script.to_str().unwrap(), format!("{W}x{H}"));
    let shot = |n: &str| {
        let args = [script, "--step", n, "--size", &size];
        win.shot(&format!("step{n}"), &args)
    };
    let (first, second) = (shot("1"), shot("2"));
    let (first, second) = (first.image(), second.image());
    let rgba = |i: RgbImage| image::DynamicImage::ImageRgb8(i).into_rgba8();
    let (first, second) = (rgba(first), rgba(second));
    assert_ne!(
        first, second,
        "the steps' frames differ, so the test has teeth"
    );

    // --- the first step holds: after more than the timeline's waits, its frame is still
    // the first step's
    assert_at(&step_line(&win, 1), 1);
    std::thread::sleep(Duration::from_millis(800));
    let held = f12(&mut win, 1);
    assert_exact(
        &mut win,
        &held,
        &first,
        "held at step 1 = relief shot --step 1",
    );

    // --- ] goes on to the second step's hold
    win.keys(&["bracketright"]);
    let line = step_line(&win, 2);
    let two = f12(&mut win, 2);
    assert_exact(&mut win, &two, &second, "] = relief shot --step 2");
    assert_at(&line, 2);

    // --- ] to the third, [ back to the second
    win.keys(&["bracketright"]);
    assert_at(&step_line(&win, 3), 3);
    win.keys(&["bracketleft"]);
    let line = step_line(&win, 4);
    let back = f12(&mut win, 3);
    assert_exact(&mut win, &back, &second, "] [ = relief shot --step 2");
    assert_at(&line, 2);

    // --- F3 shows the step list; F11 (full screen) hides it, F11 again gives it back
    let plain = win.settle(None, "step-2");
    win.keys(&["F3"]);
    let listed = win.settle(Some(&plain), "F3-step-list");
    win.keys(&["F11"]);
    win.wait_stderr("full screen", |l| l.starts_with("relief: full screen ("));
    let full = win.settle(Some(&listed), "F11-full-screen");
    win.assert_same(&full, &plain, "full screen: the panels are off");
    win.keys(&["F11"]);
    win.wait_stderr("full screen off", |l| l == "relief: full screen off");
    let again = win.settle(Some(&full), "F11-again");
    win.assert_same(&again, &listed, "F11 again: the step list is back");

    // --- \ to the first step, which still holds
    win.keys(&["backslash"]);
    let line = step_line(&win, 5);
    let one = f12(&mut win, 4);
    assert_exact(&mut win, &one, &first, "\\ = relief shot --step 1");
    assert_at(&line, 1);
    assert!(line.ends_with("(held: ] or PAGEDOWN goes on)"), "{line:?}");

    // --- a presentation remote's keys: PageDown goes on to the second step, PageUp (from
    // that step's own moment) back to the first
    win.keys(&["Next"]);
    let line = step_line(&win, 6);
    let paged = f12(&mut win, 5);
    assert_exact(&mut win, &paged, &second, "PageDown = relief shot --step 2");
    assert_at(&line, 2);
    win.keys(&["Prior"]);
    let line = step_line(&win, 7);
    let paged_back = f12(&mut win, 6);
    assert_exact(
        &mut win,
        &paged_back,
        &first,
        "PageUp = relief shot --step 1",
    );
    assert_at(&line, 1);

    // --- past the last step: one line. A key at a time, each once its step is reached.
    for (nth, step) in [(8, 2), (9, 3), (10, 4)] {
        win.keys(&["bracketright"]);
        assert_at(&step_line(&win, nth), step);
    }
    win.keys(&["bracketright"]);
    win.wait_stderr("on from the last step", |l| {
        l.starts_with("relief: on from step 4 of 4")
    });
    win.keys(&["bracketright"]);
    win.wait_stderr("no step 5", |l| {
        l == "relief: ]: the timeline has no step 5 (it has 4; they count from 1)"
    });

    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}
