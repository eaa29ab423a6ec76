//! A timeline in the window: its caption and camera path play, SPACE pauses and resumes
//! it, F9 records its frames.

use super::*;

/// A timeline: a caption for 30 s and a camera path over the same 30 s.
const TIMELINE: &str = r#"caption("hello from the timeline", 30);
camera_path([#{t: 0, theta: -90, phi: 80, dist: 10}, #{t: 30, theta: 90, phi: 60, dist: 10}]);
wait(30);
"#;

/// The time in a `timeline paused at 2.11 s of 30.00 s` line.
fn timeline_time(line: &str) -> f64 {
    line.split_once(" at ")
        .and_then(|(_, rest)| rest.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no time in {line:?}"))
}

/// A script with a timeline plays in the window: its caption shows and the camera moves;
/// SPACE pauses and resumes it; F9 records the frames, caption included, to relief-rec-001/.
#[test]
fn a_timeline_script_plays_pauses_and_records_in_the_window() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("timeline");
    std::fs::write(ws.0.join("T.rhai"), TIMELINE).unwrap();
    let mut win = Window::open_with(&x, &ws.0, "timeline", &["T.rhai"]);
    let default_shot = win.shot("default", &[]);

    // --- the caption, over a frame that keeps changing (so no settling: it never holds still)
    let first = win.wait_for("caption", caption_shown);
    assert_eq!(first.dimensions(), (W, H), "the window is 900x600");
    assert_caption(&first, "the window");
    let default = default_shot.image();
    win.save(&default, "default-shot");
    assert!(
        caption_box(&default).is_none(),
        "the default frame (relief shot) has no caption box: {:?}",
        caption_box(&default)
    );
    // The camera path moves the frame: wait for a frame that has moved.
    let later = win.wait_for("playing-moved", |f| {
        differing(f, &first, CHANGE_LEVELS) > CHANGED_PIXELS
    });
    assert_caption(&later, "once the camera has moved");

    // --- SPACE pauses the timeline: the frame holds still
    win.keys(&["space"]);
    let paused_line = win.wait_stderr("pausing", |l| l.contains("timeline paused at"));
    // Playing, the camera moves on every frame; paused, the frame holds still (settle fails
    // if it never does). The timeline's own clock, below, shows it did not advance.
    let still = win.settle(None, "paused");
    assert_caption(&still, "paused");

    // --- SPACE again: it plays on from where it paused
    win.keys(&["space"]);
    let resumed_line = win.wait_stderr("resuming", |l| l.contains("timeline resumed"));
    let (t_paused, t_resumed) = (timeline_time(&paused_line), timeline_time(&resumed_line));
    assert!(
        t_paused > 0.0 && t_resumed == t_paused,
        "the timeline resumes where it paused: {paused_line:?}, {resumed_line:?}"
    );
    win.wait_for("resumed-moved", |f| {
        differing(f, &still, CHANGE_LEVELS) > CHANGED_PIXELS
    });

    // --- F9 records the window's frames to relief-rec-001/, F9 again stops
    let dir = ws.0.join("relief-rec-001");
    win.keys(&["F9"]);
    let line = win.wait_stderr("starting to record", |l| l.contains("recording to"));
    assert!(
        line.contains("relief-rec-001"),
        "F9: relief records to relief-rec-001: {line:?}"
    );
    let start = Instant::now();
    while !dir.join("frame_00001.png").is_file() {
        assert!(
            start.elapsed() < STEP_TIMEOUT,
            "F9: no {} within {STEP_TIMEOUT:?}{}",
            dir.join("frame_00001.png").display(),
            win.stderr()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Record until the window shows the camera moved since the recording began.
    let recording = win.snap("recording");
    win.wait_for("recording-moved", |f| {
        differing(f, &recording, CHANGE_LEVELS) > CHANGED_PIXELS
    });
    win.keys(&["F9"]);
    let (n, line) = recording_end(&win, STEP_TIMEOUT);
    assert!(n >= 2, "F9: at least two frames recorded: {line:?}");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let expected: Vec<String> = (0..n).map(|i| format!("frame_{i:05}.png")).collect();
    assert_eq!(
        files,
        expected,
        "F9: {} holds the {n} frames the line counts",
        dir.display()
    );
    let mut recorded = Vec::new();
    for name in [&expected[0], &expected[n - 1]] {
        let img = image::open(dir.join(name)).unwrap();
        assert_eq!((img.width(), img.height()), (W, H), "F9: {name} is 900x600");
        let img = img.into_rgb8();
        win.save(&img, &format!("recorded-{}", name.trim_end_matches(".png")));
        assert_caption(&img, &format!("recorded {name}"));
        recorded.push(img);
    }
    let moved = differing(&recorded[0], &recorded[1], CHANGE_LEVELS);
    eprintln!("e2e: recorded {n} frames; first to last: {moved} px changed");
    assert!(
        moved > CHANGED_PIXELS,
        "F9: the recording follows the moving camera: {moved} px changed from first to last frame"
    );

    let status = win.quit("q");
    assert_eq!(status.code(), Some(0), "q: relief exits with 0");
}
