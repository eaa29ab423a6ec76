//! An animation's frames in the window are paced (src/app/pace.rs): at `RELIEF_PACE=10` the
//! window draws about ten frames a second, not as many as the driver can, and still answers
//! its keys; a drag at rest keeps the same beat; by default, llvmpipe's frames are paced to the
//! display's refresh.

use super::*;

/// The frames that follow the first of `gaps` (each frame's time since the one before it, as
/// relief logged it), and the seconds from that first frame to the last.
fn span(win: &Window, gaps: &[Option<f64>]) -> (usize, f64) {
    let ms: f64 = gaps[1..]
        .iter()
        .map(|g| g.unwrap_or_else(|| panic!("a frame without its time{}", win.stderr())))
        .sum();
    (gaps.len() - 1, ms / 1e3)
}

/// `frames` drawn in `seconds` at `RELIEF_PACE=10`: no more than ten a second, one more for
/// where the span falls and one for a frame asked for by something else (the title, the
/// overlay), or for the frame that follows the last event. A slow machine draws fewer: the
/// bound holds on any machine; unpaced, these windows draw about a hundred a second.
fn assert_ten_a_second(win: &Window, frames: usize, seconds: f64, what: &str) {
    eprintln!("e2e: {what}: {frames} frames in {seconds:.2} s at RELIEF_PACE=10");
    let most = (seconds * 10.0).ceil() as usize + 2;
    assert!(
        frames <= most,
        "{what}: {frames} frames in {seconds:.2} s, more than {most} at 10 a second{}",
        win.stderr()
    );
}

#[test]
fn an_animation_is_drawn_at_the_paced_rate_and_the_window_answers_keys() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("pace");
    // A timeline that only waits keeps the window drawing.
    std::fs::write(ws.0.join("wait.rhai"), "wait(600);\n").unwrap();
    let env = [("RELIEF_PACE", "10"), ("RUST_LOG", "relief=trace")];
    let win = Window::open_env(&x, &ws.0, "pace", &["wait.rhai"], &env);
    // Thirty frames after the window's first, timed by relief: at ten a second, three seconds.
    // The first frame's own time is not counted.
    let count = 31;
    let log = win.wait_lines("31 frames", Duration::from_secs(60), |l| {
        frames(l).len() >= count
    });
    let (drawn, seconds) = span(&win, &frames(&log)[..count]);
    assert_ten_a_second(&win, drawn, seconds, "animating");
    // It keeps animating: at least a frame a second.
    assert!(
        seconds <= drawn as f64,
        "{drawn} frames took {seconds:.2} s{}",
        win.stderr()
    );
    let status = win.quit("q");
    assert!(status.success(), "q: {status}");

    // A drag at rest (no animation) asks for a frame per pointer move: they keep the beat too.
    let ws_rest = TempWorkspace::init("pace-drag");
    let env = [("RELIEF_PACE", "10"), ("RUST_LOG", "relief=trace")];
    let mut win = Window::open_env(&x, &ws_rest.0, "pace-drag", &[], &env);
    // At rest: the scene shown and holding still.
    win.settle(None, "pace-drag-rest");
    win.pointer(450, 300);
    let from = win.lines().len();
    win.xdo(&["mousedown", "1"]);
    for step in 1..=100 {
        win.pointer(450 + step, 300);
    }
    win.xdo(&["mouseup", "1"]);
    // The drag's frames, timed by relief: the first after the rest goes at once, the others
    // keep the beat.
    let log = win.wait_lines("a frame of the drag", STEP_TIMEOUT, |l| {
        !frames(&l[from..]).is_empty()
    });
    let (after_first, seconds) = span(&win, &frames(&log[from..]));
    assert_ten_a_second(&win, after_first + 1, seconds, "a drag of 100 moves");
    drop(win);

    // By default, a software renderer's frames (llvmpipe's, here) are paced to the display:
    // Xvfb reports no refresh rate, so 60 Hz.
    let env = [("RUST_LOG", "relief=info")];
    let win = Window::open_env(&x, &ws.0, "pace-auto", &["wait.rhai"], &env);
    win.wait_stderr("pacing", |l| {
        l.ends_with(
            "animation paced to 60 Hz (the software renderer's swap does not wait for the display)",
        )
    });
}

/// An F9 recording plays back at the speed it was drawn at: 2 s of the timeline make 2 s of
/// frames at the recording's 60 a second, with the window unpaced (it draws faster than that
/// with nothing to record, and as fast as each frame's PNG allows while recording).
#[test]
fn an_f9_recording_has_sixty_frames_per_second_of_the_timeline() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("pace-record");
    let script = "wait(1);\npress(\"F9\");\nwait(2);\npress(\"F9\");\nwait(600);\n";
    std::fs::write(ws.0.join("rec.rhai"), script).unwrap();
    let env = [("RELIEF_PACE", "off")];
    let win = Window::open_env(&x, &ws.0, "pace-record", &["rec.rhai"], &env);
    let (n, line) = recording_end(&win, Duration::from_secs(60));
    // The recording starts with the frame after the one that reaches 1 s, and stops with the
    // one that reaches 3 s: 2 s at 60 frames a second, less the part of a frame by which the
    // first overshot 1 s, and one more where the frames' sum of 1/60 s rounds under 3 s.
    assert!(
        (118..=121).contains(&n),
        "2 s of the timeline recorded as {n} frames, not 120 at 60 a second: {line:?}"
    );
}
