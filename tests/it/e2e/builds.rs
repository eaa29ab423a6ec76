//! Saves compile off the window's thread (docs/workspaces.md, "Live reload"): while a slow
//! compile runs the window keeps drawing and answering keys, a newer save supersedes it (on
//! a new context when the old one is stuck), the superseded result never shows, q quits
//! during a compile that never ends, and at rest the window draws no frame of its own while a
//! save builds (it would take the cores from the compile). A save shows first through the
//! program of the state the window draws, and a save that fails after that is taken back.

use super::*;

/// `source` (the reference surface.frag) drawing one flat colour, after `prelude` runs.
fn flat(source: &str, rgb: &str, prelude: &str) -> String {
    let lit = "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);";
    assert!(source.contains(lit), "surface.frag's last line changed");
    let flat = format!("{prelude}\n    fragColor = vec4({rgb}, 1.0) + 0.0 * vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);");
    source.replacen(lit, &flat, 1)
}

/// A fragment shader whose compile takes seconds per thousand `size` (Mesa unrolls the loop
/// into a giant array's stores): 2000 takes about two seconds here, 200000 minutes.
fn slow(source: &str, rgb: &str, size: u32) -> String {
    let with_array = source.replacen(
        "void main()",
        &format!("float big[{size}];\nvoid main()"),
        1,
    );
    // A constant new to every run keeps Mesa's disk cache from knowing the shader.
    let nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let fill = format!("for (int i = 0; i < {size}; i++) big[i] = float(i) * 0.{nonce:09};\n    if (big[int(gl_FragCoord.x)] < -1.0) discard;");
    flat(&with_array, rgb, &fill)
}

/// Replaces `path` in one step, as editors save.
fn save(path: &std::path::Path, text: &str) {
    let tmp = path.with_extension("tmp-save");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// Fewer pixels than a surface: the axes are red, green and blue too.
const AXES: usize = 2_000;

fn coloured(img: &RgbImage, c: usize) -> usize {
    img.pixels()
        .filter(|p| (0..3).all(|i| if i == c { p[i] > 200 } else { p[i] < 40 }))
        .count()
}

#[test]
fn a_slow_compile_never_freezes_the_window_and_the_newest_save_wins() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("builds");
    // The window's frames and its wakes while a save builds logged one by one (trace), to
    // count them.
    let env = [(
        "RUST_LOG",
        "relief=debug,relief::app::frame=trace,relief::app::reload=trace",
    )];
    let mut win = Window::open_env(&x, &ws.0, "builds", &[], &env);
    let good = win.settle(None, "good");
    let frag = ws.0.join("shaders/surface.frag");
    let source = std::fs::read_to_string(&frag).unwrap();
    let seen = |l: &str| l.contains("after the first file event");

    // A red surface that takes seconds to compile: meanwhile the window answers f.
    assert!(
        win.logged("frame presented") > 0,
        "no frame logged{}",
        win.stderr()
    );
    let from = win.lines().len();
    // Still compiling when the green save below comes: the eight build ticks, the frame
    // after f and the pause come first, two seconds or more on a loaded machine, so the
    // compile takes several times that.
    save(&frag, &slow(&source, "1.0, 0.0, 0.0", 18000));
    win.wait_stderr("seeing the slow save", seen);
    // At rest with the HUD off, nothing on screen changes until the compile is done: no
    // frame is drawn meanwhile, from the reload that starts the build (the one its first
    // wake follows: the save may reach the window in two batches) to the window's eighth
    // wake while it builds (checked only if it is still compiling by then).
    let ticks = 8;
    let log = win.wait_lines("eight build ticks after the slow save", STEP_TIMEOUT, |l| {
        l[from..].iter().filter(|l| is_build_tick(l)).count() >= ticks
    });
    let tick_at: Vec<usize> = (from..log.len())
        .filter(|&i| is_build_tick(&log[i]))
        .collect();
    let started = (from..tick_at[0])
        .rev()
        .find(|&i| seen(&log[i]))
        .unwrap_or_else(|| panic!("no reload before the first build tick{}", win.stderr()));
    let building = &log[started..=tick_at[ticks - 1]];
    if !building
        .iter()
        .any(|l| l.contains("Kind(Surface): linked in"))
    {
        let drawn = building.iter().filter(|l| is_frame(l)).count();
        assert_eq!(
            drawn,
            0,
            "{drawn} frames drawn at rest while the save built{}",
            win.stderr()
        );
    }
    win.keys(&["f"]);
    let next = win.settle(Some(&good), "f-while-compiling");
    assert!(
        coloured(&next, 0) < AXES,
        "the slow save is not live yet{}",
        win.stderr()
    );

    // A green save goes live before the red one is done, on a new context; the red one's
    // result, when it comes, is dropped.
    std::thread::sleep(Duration::from_millis(400));
    save(&frag, &flat(&source, "0.0, 1.0, 0.0", ""));
    let green = win.wait_for("green", |f| coloured(f, 1) > 20_000);
    assert!(coloured(&green, 0) < AXES);
    win.wait_stderr("abandoning the stuck compile", |l| {
        l.contains("building on a new context")
    });
    // The red compile takes seconds alone, and more while the other e2e tests run beside it.
    let patience = Duration::from_secs(120);
    win.wait_stderr_within("dropping the red result", patience, |l| {
        l.contains("superseded build") && l.contains("dropped")
    });
    // A key's frame after that is drawn with whatever program is live by then.
    win.keys(&["f"]);
    let after = win.settle(Some(&green), "green-after-red-done");
    assert!(
        coloured(&after, 1) > 20_000 && coloured(&after, 0) < AXES,
        "still green"
    );

    // A compile that never ends: a good save still goes live, and q quits at once. With the
    // HUD (F1) on, the window redraws meanwhile, so that its compile time moves on: each of
    // its wakes while the save builds draws a frame, before the next wake.
    win.keys(&["F1"]);
    win.settle(Some(&after), "hud");
    let from = win.lines().len();
    let endless = slow(&source, "1.0, 0.0, 0.0", 200_000);
    save(&frag, &endless);
    win.wait_lines(
        "three build ticks each answered by a frame, with the HUD on",
        STEP_TIMEOUT,
        |l| ticks_answered(&l[from..]) >= 3,
    );
    // The same text saved again (a second batch of one save, or an editor's save-all) does
    // not start that compile over on a new context: the save building goes on. The worker
    // is stuck well past the time after which a superseded compile is abandoned.
    let again = win.lines().len();
    save(&frag, &endless);
    let log = win.wait_lines("the same save again, then build ticks", STEP_TIMEOUT, |l| {
        l[again..].iter().any(|l| seen(l))
            && l[again..].iter().filter(|l| is_build_tick(l)).count() >= 8
    });
    let restarted = log[from..]
        .iter()
        .any(|l| l.contains("superseded compile is still running"));
    assert!(
        !restarted,
        "the same sources saved again superseded the save building{}",
        win.stderr()
    );
    save(&frag, &flat(&source, "0.0, 0.0, 1.0", ""));
    let blue = win.wait_for("blue", |f| coloured(f, 2) > 20_000);
    assert!(coloured(&blue, 0) < AXES);
    let status = win.quit("q");
    assert_eq!(
        status.code(),
        Some(0),
        "q during a compile: relief exits with 0"
    );
}

/// How many build ticks in `lines` a frame follows before the next tick.
fn ticks_answered(lines: &[String]) -> usize {
    let mut answered = 0;
    let mut waiting = false;
    for l in lines {
        if is_build_tick(l) {
            waiting = true;
        } else if waiting && is_frame(l) {
            answered += 1;
            waiting = false;
        }
    }
    answered
}

/// The reference surface.frag with a block only the general program compiles, which fails.
fn failing_in_general(source: &str, rgb: &str) -> String {
    format!(
        "{}\n#if !RELIEF_FIXED\n#error only the general program fails\n#endif\n",
        flat(source, rgb, "")
    )
}

#[test]
fn a_save_shows_first_in_the_drawn_state_and_a_failure_after_that_is_taken_back() {
    require_tools();
    let x = Xvfb::start();
    let ws = TempWorkspace::init("early");
    let env = [("RUST_LOG", "relief=debug")];
    let mut win = Window::open_env(&x, &ws.0, "early", &[], &env);
    win.settle(None, "start");
    let frag = ws.0.join("shaders/surface.frag");
    let source = std::fs::read_to_string(&frag).unwrap();

    // A green save: the program with the drawn state built in comes back first and is
    // shown; the general program follows.
    save(&frag, &flat(&source, "0.0, 1.0, 0.0", ""));
    let green = win.wait_for("green", |f| coloured(f, 1) > 20_000);
    win.wait_stderr("the save's general program", |l| {
        l.contains("Kind(Surface): linked in")
    });
    let log = win.stderr();
    let early = log.find("the save's first program");
    let general = log.find("Kind(Surface): linked in");
    assert!(
        early.is_some() && early < general,
        "the drawn state's program was not built first{log}"
    );
    // Another state draws with the save's general program: green too.
    win.keys(&["f"]);
    let other = win.settle(Some(&green), "green-f");
    assert!(coloured(&other, 1) > 20_000 && coloured(&other, 0) < AXES);

    // A red save whose program for the drawn state links but whose general program fails:
    // the error is reported, and the last good picture is back on screen.
    save(&frag, &failing_in_general(&source, "1.0, 0.0, 0.0"));
    win.wait_stderr("the general program's error", |l| {
        l.contains("only the general program fails")
    });
    let back = win.wait_for("green-after-failure", |f| {
        coloured(f, 1) > 20_000 && coloured(f, 0) < AXES
    });
    std::thread::sleep(Duration::from_millis(300));
    win.keys(&["f", "f", "f", "f", "f", "f"]);
    let again = win.settle(Some(&back), "green-cycled");
    assert!(
        coloured(&again, 1) > 20_000 && coloured(&again, 0) < AXES,
        "the failed save shows in some state{}",
        win.stderr()
    );
    assert_eq!(win.quit("q").code(), Some(0));
}
