//! A presenter's steps (docs/scripting.md, "Presenting"): `step()` marks a moment, going to a
//! step forward or back gives exactly the scene playing to it gives, a hold waits in a
//! presenting session until the next key, `relief shot --step` takes that step's frame,
//! `relief record` writes the steps as chapters, `relief test` names the step a failure
//! happened in, and every bad `step` call is one line at its place.

use relief::script::{ScriptError, ScriptSet};
use relief::session::{Frames, Session, StepTarget};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

/// Four steps: two hold, one sits in a closure, and each changes the scene at its instant.
const TALK: &str = r#"step("Flat", #{hold: true});
caption("the flat square", 1.5);
wait(1);
step("Displaced");
set("z_scale", 2);
wait(1);
at(0.5, || { step("Wire", #{hold: true}); set("wireframe", true); });
wait(1);
step("Lit");
set("tess_inner", 9);
wait(1);
"#;

#[derive(Default)]
struct Quiet(Vec<String>);

impl Frames for Quiet {
    fn error(&mut self, e: &ScriptError) {
        self.0.push(e.to_string());
    }
}

fn session(src: &str) -> Session {
    let set = Arc::new(ScriptSet::load(&[("talk.rhai".into(), src.into())]).unwrap());
    let scene = set.scene(90, 60, 0);
    Session::new(set, scene)
}

/// What a step's frame shows of the scene: facteurZ, the wireframe, the inner level and
/// the captions.
fn state(s: &Session) -> (f32, bool, u32, Vec<String>) {
    let captions = s.captions().iter().map(|c| c.to_string()).collect();
    (
        s.scene.z_scale,
        s.scene.wireframe,
        s.scene.tess_inner,
        captions,
    )
}

#[test]
fn going_to_a_step_forward_or_back_gives_what_playing_to_it_gives() {
    // Played to each step from the start, in sessions of their own.
    let fresh: Vec<_> = (0..4)
        .map(|i| {
            let mut s = session(TALK);
            s.go_to_step(StepTarget::Index(i), &mut Quiet::default())
                .unwrap();
            (s.player().now(), state(&s))
        })
        .collect();
    assert_eq!(fresh[0].0, 0.0);
    assert_eq!(
        fresh[1].1 .0, 2.0,
        "a step's frame has the changes of its instant"
    );
    assert_eq!(
        (fresh[2].0, fresh[2].1 .1),
        (2.5, true),
        "the closure's step"
    );
    assert_eq!(fresh[3].1 .2, 9);
    assert_eq!(fresh[0].1 .3, ["the flat square"]);
    // One session going forward, back, forward again and to the first.
    let mut s = session(TALK);
    let mut quiet = Quiet::default();
    for (target, want) in [(1, 1), (3, 3), (2, 2), (0, 0), (2, 2)] {
        s.go_to_step(StepTarget::Index(target), &mut quiet).unwrap();
        assert_eq!(
            (s.player().now(), state(&s)),
            fresh[want],
            "to step {target}"
        );
        assert_eq!(s.player().current_step(), Some(want));
    }
    s.go_to_step(StepTarget::Title("Lit".into()), &mut quiet)
        .unwrap();
    assert_eq!((s.player().now(), state(&s)), fresh[3]);
    let e = s
        .go_to_step(StepTarget::Index(7), &mut quiet)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no step 8 (it has 4"), "{e}");
    assert!(quiet.0.is_empty(), "{:?}", quiet.0);
}

#[test]
fn a_hold_waits_for_the_next_key_and_the_keys_go_back_and_forth() {
    let mut s = session(TALK);
    s.present(true);
    let mut quiet = Quiet::default();
    let tick = |s: &mut Session, q: &mut Quiet| {
        s.tick(0.25, q);
    };
    tick(&mut s, &mut quiet);
    assert!(s.held(), "the first step holds");
    for _ in 0..8 {
        tick(&mut s, &mut quiet);
    }
    assert_eq!(s.player().now(), 0.0, "held: the clock waits");
    s.next_step(&mut quiet).unwrap();
    assert!(!s.held());
    for _ in 0..16 {
        tick(&mut s, &mut quiet);
    }
    assert!(s.held(), "the closure's step holds");
    assert_eq!(s.player().now(), 2.5);
    assert_eq!(
        s.steps()
            .iter()
            .filter(|e| e.current)
            .map(|e| e.title.as_str())
            .collect::<Vec<_>>(),
        ["Wire"]
    );
    // Back: from the step's own moment to the one before, which does not hold.
    s.previous_step(&mut quiet).unwrap();
    assert_eq!((s.player().now(), s.held()), (1.0, false));
    assert_eq!(s.scene.z_scale, 2.0);
    // The list names every step, the top level's before they begin too.
    let titles: Vec<String> = s.steps().into_iter().map(|e| e.title).collect();
    assert_eq!(
        titles,
        ["Flat", "Displaced", "Lit"],
        "Wire is known once it began"
    );
    // Next, from a step that does not hold: to the next one, which holds.
    s.next_step(&mut quiet).unwrap();
    assert_eq!((s.player().now(), s.held()), (2.5, true));
}

fn relief(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .current_dir(dir)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .unwrap()
}

fn talk(name: &str) -> PathBuf {
    let dir = crate::common::fresh("steps", name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("talk.rhai"), TALK).unwrap();
    dir
}

#[test]
fn shot_step_is_the_frame_of_its_moment_and_a_missing_step_is_one_line() {
    let dir = talk("shot");
    for (step, time) in [("2", "1"), ("Wire", "2.5")] {
        let by_step = relief(
            &dir,
            &[
                "shot",
                "talk.rhai",
                "--step",
                step,
                "-o",
                "a.png",
                "--size",
                "160x100",
            ],
        );
        assert!(
            by_step.status.success(),
            "{}",
            String::from_utf8_lossy(&by_step.stderr)
        );
        let by_time = relief(
            &dir,
            &[
                "shot",
                "talk.rhai",
                "--time",
                time,
                "-o",
                "b.png",
                "--size",
                "160x100",
            ],
        );
        assert!(by_time.status.success());
        let (a, b) = (
            std::fs::read(dir.join("a.png")).unwrap(),
            std::fs::read(dir.join("b.png")).unwrap(),
        );
        assert!(a == b, "--step {step} is --time {time}'s frame");
    }
    let o = relief(
        &dir,
        &["shot", "talk.rhai", "--step", "Nope", "-o", "c.png"],
    );
    let said = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{said}");
    assert_eq!(
        said.trim(),
        r#"relief: --step Nope: the timeline has no step "Nope" (its steps: "Flat", "Displaced", "Wire", "Lit")"#
    );
}

#[test]
fn a_recording_has_a_chapter_per_step() {
    let dir = talk("record");
    let o = relief(
        &dir,
        &[
            "record",
            "talk.rhai",
            "-o",
            "frames",
            "--fps",
            "10",
            "--size",
            "64x40",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let listed = std::fs::read_to_string(dir.join("frames/chapters.txt")).unwrap();
    assert_eq!(
        listed,
        "00:00:00.000 frame_00000.png Flat\n00:00:01.000 frame_00010.png Displaced\n00:00:02.500 frame_00025.png Wire\n00:00:03.000 frame_00030.png Lit\n"
    );
    let has = |tool: &str| Command::new(tool).arg("-version").output().is_ok();
    if !has("ffmpeg") || !has("ffprobe") {
        eprintln!("skipped the mp4's chapters: no ffmpeg");
        return;
    }
    let o = relief(
        &dir,
        &[
            "record",
            "talk.rhai",
            "-o",
            "talk.mp4",
            "--fps",
            "10",
            "--size",
            "64x40",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let probe = Command::new("ffprobe")
        .args(["-v", "error", "-show_chapters", "-of", "compact"])
        .arg(dir.join("talk.mp4"))
        .output()
        .unwrap();
    let chapters = String::from_utf8_lossy(&probe.stdout);
    let titles: Vec<&str> = chapters
        .lines()
        .filter_map(|l| l.split("tag:title=").nth(1))
        .collect();
    assert_eq!(titles, ["Flat", "Displaced", "Wire", "Lit"], "{chapters}");
    assert!(chapters.contains("start_time=2.500000"), "{chapters}");
}

#[test]
fn a_failure_is_named_by_its_step_and_bad_steps_are_one_line() {
    let dir = talk("test");
    std::fs::write(
        dir.join("t.rhai"),
        "step(\"Flat\");\nwait(1);\nstep(\"Displaced\");\nat(0, || assert(false, \"not yet\"));\n",
    )
    .unwrap();
    let o = relief(&dir, &["test", "t.rhai"]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains(r#"not yet (in step 2 "Displaced")"#),
        "{said}"
    );
    for (src, want) in [
        ("step(\"\");\n", "t.rhai:1:1: error: step(\"\"): a step needs a title"),
        ("step(\"a\");\nwait(1);\nstep(\"a\");\n", "t.rhai:3:1: error: step(\"a\"): the title is taken already in this script"),
        ("step(\"a\", #{hold: 1});\n", "t.rhai:1:1: error: step(\"a\", #{hold: …}): hold is true or false, got 1"),
        ("step(\"a\", #{pause: true});\n", "t.rhai:1:1: error: step(\"a\", #{pause: …}): unknown option \"pause\" (a step takes hold)"),
    ] {
        std::fs::write(dir.join("t.rhai"), src).unwrap();
        let o = relief(&dir, &["shot", "t.rhai", "-o", "x.png"]);
        let said = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{src}: {said}");
        assert_eq!(said.trim().lines().count(), 1, "{src}: {said}");
        assert!(said.contains(want), "{src}: {want:?} in {said}");
    }
    // A closure's step that repeats a title: an error at its line, once, as the play goes on.
    std::fs::write(
        dir.join("t.rhai"),
        "step(\"a\");\nat(1, || step(\"a\"));\nat(2, || assert(true));\n",
    )
    .unwrap();
    let o = relief(&dir, &["test", "t.rhai"]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("t.rhai:2:10: error: step(\"a\"): the title is taken already"),
        "{said}"
    );
}
