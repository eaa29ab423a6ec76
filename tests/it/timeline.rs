//! `relief record` and `relief test` as a user runs them: frames on disk, determinism,
//! ffmpeg piping, goldens blessed and failing, asserts with lines, JUnit, exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn relief_in(dir: &Path, args: &[&str], envs: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_relief"));
    cmd.args(args)
        .current_dir(dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    for (k, v) in envs {
        cmd.env(k, v);
    }
    cmd.output().expect("run relief")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relief-tl-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

const DEMO: &str = r#"size(160, 120);
caption("hello", 0.2);
camera_path([#{t: 0, theta: -90, phi: 80, dist: 10}, #{t: 0.3, theta: -60, phi: 60, dist: 12}]);
wait(0.1);
press("g");
screenshot("wire");
wait(0.2);
"#;

#[test]
fn record_writes_numbered_frames_that_are_identical_run_to_run() {
    let dir = temp("record");
    std::fs::write(dir.join("demo.rhai"), DEMO).unwrap();
    let run = |out: &str| {
        let o = relief_in(
            &dir,
            &["record", "demo.rhai", "-o", out, "--fps", "20"],
            &[],
        );
        let (_, err) = text(&o);
        assert!(o.status.success(), "{err}");
        assert!(err.contains("recorded 7 frames (160x120, 20 fps"), "{err}");
        let mut files: Vec<String> = std::fs::read_dir(dir.join(out))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        files
    };
    let a = run("a");
    let b = run("b");
    // 0.3 s at 20 fps: frames 0..=6, and the screenshot still.
    let mut want: Vec<String> = (0..7).map(|i| format!("frame_{i:05}.png")).collect();
    want.push("wire.png".into());
    assert_eq!(a, want);
    assert_eq!(a, b);
    for f in &a {
        let (x, y) = (
            std::fs::read(dir.join("a").join(f)).unwrap(),
            std::fs::read(dir.join("b").join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between two runs");
    }
    let first = image::open(dir.join("a/frame_00000.png"))
        .unwrap()
        .into_rgba8();
    let last = image::open(dir.join("a/frame_00006.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!(first.dimensions(), (160, 120));
    assert!(first != last, "the camera path and g change the frames");
    // The caption (white text on a dark box) is burned into frame 0 and gone by the last.
    let bottom_white = |img: &image::RgbaImage| {
        (0..160)
            .flat_map(|x| (95..120).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[..3].iter().all(|&c| c > 230))
            .count()
    };
    assert!(bottom_white(&first) > 20, "caption text in frame 0");
    assert!(
        bottom_white(&last) < bottom_white(&first) / 4,
        "caption gone at the end"
    );
}

#[test]
fn record_pipes_raw_frames_to_ffmpeg_or_says_it_is_missing() {
    let dir = temp("ffmpeg");
    std::fs::write(dir.join("demo.rhai"), DEMO).unwrap();
    let o = relief_in(
        &dir,
        &["record", "demo.rhai", "-o", "demo.mp4"],
        &[("RELIEF_FFMPEG", "/nonexistent/ffmpeg")],
    );
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("-o demo.mp4: a video needs ffmpeg, which is not installed"),
        "{err}"
    );
    // A stand-in ffmpeg that keeps its arguments and stdin.
    let fake = dir.join("fake-ffmpeg");
    std::fs::write(
        &fake,
        "#!/bin/sh\necho \"$@\" > \"$(dirname \"$0\")/args\"\ncat > \"$(dirname \"$0\")/stdin\"\n",
    )
    .unwrap();
    let status = Command::new("chmod").arg("+x").arg(&fake).status().unwrap();
    assert!(status.success());
    let o = relief_in(
        &dir,
        &["record", "demo.rhai", "-o", "demo.webm", "--fps", "10"],
        &[("RELIEF_FFMPEG", fake.to_str().unwrap())],
    );
    assert!(o.status.success(), "{}", text(&o).1);
    let args = std::fs::read_to_string(dir.join("args")).unwrap();
    assert!(
        args.contains("-f rawvideo -pix_fmt rgba -s 160x120 -framerate 10 -i -"),
        "{args}"
    );
    assert!(
        args.contains("libvpx-vp9") && args.trim_end().ends_with("demo.webm"),
        "{args}"
    );
    let bytes = std::fs::metadata(dir.join("stdin")).unwrap().len();
    assert_eq!(
        bytes,
        160 * 120 * 4 * 4,
        "four raw RGBA frames (0.3 s at 10 fps)"
    );
}

/// A real encode, read back with ffprobe. Skipped where ffmpeg is missing, unless
/// RELIEF_REQUIRE_FFMPEG is set (.ci/run installs ffmpeg and sets it).
#[test]
fn record_encodes_a_real_video_that_ffprobe_reads_back() {
    let have = |tool: &str| Command::new(tool).arg("-version").output().is_ok();
    if !(have("ffmpeg") && have("ffprobe")) {
        assert!(
            std::env::var_os("RELIEF_REQUIRE_FFMPEG").is_none(),
            "RELIEF_REQUIRE_FFMPEG is set, and ffmpeg or ffprobe is missing"
        );
        eprintln!("skipped: no ffmpeg and ffprobe on PATH");
        return;
    }
    let dir = temp("ffmpeg-real");
    std::fs::write(dir.join("demo.rhai"), DEMO).unwrap();
    let o = relief_in(
        &dir,
        &["record", "demo.rhai", "-o", "demo.mp4", "--fps", "10"],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o).1);
    let probe = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames",
        ])
        .args([
            "-show_entries",
            "format=duration",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(dir.join("demo.mp4"))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&probe.stdout).into_owned();
    assert!(
        probe.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&probe.stderr)
    );
    let field = |name: &str| {
        out.lines()
            .find_map(|l| l.strip_prefix(&format!("{name}=")))
            .unwrap_or_else(|| panic!("no {name} in {out}"))
            .to_string()
    };
    assert_eq!(field("codec_name"), "h264");
    assert_eq!(
        (field("width"), field("height")),
        ("160".into(), "120".into())
    );
    // 0.3 s of timeline at 10 fps: frames at 0, 0.1, 0.2 and 0.3 s, each lasting 0.1 s.
    assert_eq!(field("nb_read_frames"), "4");
    let duration: f64 = field("duration").parse().unwrap();
    assert!((duration - 0.4).abs() < 1e-3, "duration {duration}");
}

#[test]
fn record_refuses_bad_input_with_one_line() {
    let dir = temp("record-bad");
    std::fs::write(dir.join("still.rhai"), "surface(\"s\", |x, y| x);\n").unwrap();
    std::fs::write(
        dir.join("broken.rhai"),
        "wait(1);\ncamera_path([#{t: 0}]);\n",
    )
    .unwrap();
    for (args, needle) in [
        (
            vec!["record", "still.rhai", "-o", "out"],
            "the script's timeline is empty",
        ),
        (
            vec!["record", "broken.rhai", "-o", "out"],
            "broken.rhai:2:1: error: camera_path: key 0 has no \"theta\"",
        ),
        (vec!["record", "missing.rhai", "-o", "out"], "missing.rhai"),
        (
            vec!["record", "still.rhai", "-o", "out", "--fps", "0"],
            "frames per second",
        ),
        (
            vec!["record", "still.rhai", "-o", "out", "--duration", "-1"],
            "seconds",
        ),
    ] {
        let o = relief_in(&dir, &args, &[]);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let o = relief_in(
        &dir,
        &[
            "record",
            "still.rhai",
            "-o",
            "out",
            "--duration",
            "0.1",
            "--size",
            "64x48",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o).1);
    assert_eq!(
        std::fs::read_dir(dir.join("out")).unwrap().count(),
        4,
        "0.1 s at 30 fps: 4 frames"
    );
}

#[test]
fn relief_test_blesses_passes_then_fails_with_images_lines_and_junit() {
    let dir = temp("runner");
    let tests = dir.join("checks");
    std::fs::create_dir_all(&tests).unwrap();
    std::fs::write(
        tests.join("view.rhai"),
        "size(120, 80);\nscreenshot(\"start\");\npress(\"g\");\nscreenshot(\"wire\");\n",
    )
    .unwrap();
    std::fs::write(
        tests.join("sums.rhai"),
        "at(0, || {\n    assert(get(\"tess_inner\") > 0, \"levels are positive\");\n    let p = probe(450, 330);\n    assert(p.hit, \"the middle is surface\");\n});\n",
    )
    .unwrap();
    // No goldens yet: the first run fails and says how to bless.
    let o = relief_in(&dir, &["test", "checks"], &[]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.contains("cannot read golden") && out.contains("--bless"),
        "{out}"
    );
    assert!(out.trim_end().ends_with("1 passed, 1 failed"), "{out}");
    let o = relief_in(&dir, &["test", "checks", "--bless"], &[]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(
        tests.join("golden/view/start.png").exists() && tests.join("golden/view/wire.png").exists()
    );
    let junit = dir.join("report.xml");
    let o = relief_in(
        &dir,
        &["test", "checks", "--junit", junit.to_str().unwrap()],
        &[],
    );
    let (out, _) = text(&o);
    assert!(o.status.success(), "{out}");
    assert!(out.trim_end().ends_with("2 passed, 0 failed"), "{out}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains("tests=\"2\" failures=\"0\""), "{xml}");
    // Now the scene changes under the goldens, and an assert fails.
    std::fs::write(
        tests.join("view.rhai"),
        "size(120, 80);\nscreenshot(\"start\");\npress(\"x\");\nscreenshot(\"wire\");\n",
    )
    .unwrap();
    std::fs::write(
        tests.join("sums.rhai"),
        "at(0.5, || {\n    assert(get(\"tess_inner\") > 1000, \"levels are huge\");\n});\n",
    )
    .unwrap();
    let o = relief_in(
        &dir,
        &["test", "checks", "--junit", junit.to_str().unwrap()],
        &[],
    );
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.contains("checks/sums.rhai:2:5: error: levels are huge"),
        "{out}"
    );
    assert!(
        out.contains("view/wire: differs from checks/golden/view/wire.png"),
        "{out}"
    );
    assert!(
        out.contains("target/relief-test/view/wire.actual.png"),
        "{out}"
    );
    assert!(dir.join("target/relief-test/view/wire.diff.png").exists());
    assert!(
        !out.contains("view/start: differs"),
        "the first screenshot still matches: {out}"
    );
    assert!(out.trim_end().ends_with("0 passed, 2 failed"), "{out}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(xml.matches("<failure").count(), 2, "{xml}");
    // A tolerance a test sets can let a difference through.
    std::fs::write(
        tests.join("view.rhai"),
        "size(120, 80);\nscreenshot(\"start\");\npress(\"x\");\nscreenshot(\"wire\", #{min_score: 0.5, max_bad_fraction: 0.5});\n",
    )
    .unwrap();
    let o = relief_in(&dir, &["test", "checks/view.rhai"], &[]);
    assert!(o.status.success(), "{}", text(&o).0);
    // Bad paths are usage errors.
    let o = relief_in(&dir, &["test", "nowhere"], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o)
        .1
        .contains("nowhere: no such test script or folder"));
}

#[test]
fn shot_plays_a_scripts_timeline_to_time() {
    let dir = temp("shot-timeline");
    std::fs::write(
        dir.join("st.rhai"),
        "size(200, 150);\nset(\"function\", 3);\nwait(1);\npress(\"g\");\n",
    )
    .unwrap();
    let state = |t: &str| {
        let o = relief_in(
            &dir,
            &["shot", "st.rhai", "--print-state", "--time", t],
            &[],
        );
        assert!(o.status.success(), "{}", text(&o).1);
        let out = text(&o).0;
        (out.contains("function=3"), out.contains("wireframe=true"))
    };
    assert_eq!(
        state("0"),
        (true, false),
        "the top level's first set happens at 0"
    );
    assert_eq!(state("0.99"), (true, false));
    assert_eq!(
        state("1"),
        (true, true),
        "the press after wait(1) happens at 1 s"
    );
    let shot = |args: &[&str], out: &str| {
        let mut all = vec!["shot", "-o", out, "--size", "200x150"];
        all.extend_from_slice(args);
        let o = relief_in(&dir, &all, &[]);
        assert!(o.status.success(), "{}", text(&o).1);
        std::fs::read(dir.join(out)).unwrap()
    };
    let a = shot(&["st.rhai", "--time", "2"], "a.png");
    let b = shot(&["--set", "function=3", "--keys", "g"], "b.png");
    assert!(
        a == b,
        "the timeline's frame at 2 s is the frame of the same state"
    );
}

#[test]
fn record_plays_what_closures_schedule_keeps_event_order_and_fails_on_asserts() {
    let dir = temp("record-closures");
    std::fs::write(
        dir.join("tw.rhai"),
        "size(80, 60);\nscreenshot(\"a\");\npress(\"g\");\nat(1, || { tween(\"z_scale\", 3, 2); at(2, || press(\"x\")); });\n",
    )
    .unwrap();
    // An earlier, longer recording's frames must not pass for this one's.
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::write(dir.join("out/frame_00099.png"), b"old").unwrap();
    let o = relief_in(&dir, &["record", "tw.rhai", "-o", "out", "--fps", "2"], &[]);
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("replacing 1 frames"), "{err}");
    // The closure at 1 s tweens until 3 s and presses x at 3 s: 0..=3 s at 2 fps.
    assert!(err.contains("recorded 7 frames"), "{err}");
    assert!(!dir.join("out/frame_00099.png").exists());
    // The still is taken before the press that follows it, as `relief test` takes it.
    let shot = relief_in(&dir, &["shot", "-o", "plain.png", "--size", "80x60"], &[]);
    assert!(shot.status.success());
    assert!(
        std::fs::read(dir.join("out/a.png")).unwrap()
            == std::fs::read(dir.join("plain.png")).unwrap(),
        "the still shows the scene before press(\"g\")"
    );
    // Asserts that fail while recording: the frames are written, the exit code says so.
    std::fs::write(
        dir.join("bad.rhai"),
        "size(40, 30);\nat(0, || assert(false, \"boom\"));\nwait(0.1);\n",
    )
    .unwrap();
    let o = relief_in(&dir, &["record", "bad.rhai", "-o", "bad"], &[]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("bad.rhai:2:10: error: boom") && err.contains("1 timeline error(s)"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(dir.join("bad")).unwrap().count(), 4);
    // relief test refuses a screenshot name taken twice (here from a closure).
    std::fs::write(
        dir.join("dup.rhai"),
        "fn shoot() { screenshot(\"s\"); }\nat(0, shoot);\nwait(0.5);\npress(\"g\");\nat(0, shoot);\n",
    )
    .unwrap();
    let o = relief_in(&dir, &["test", "dup.rhai", "--bless"], &[]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("screenshot(\"s\") is taken twice"), "{out}");
}
