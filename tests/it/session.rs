//! The session and the verbs as library calls, without the binary: `verbs::shot` writes the
//! session's frame (captions included) and prints the state to the `out` it is given, the
//! test runner's F12 keeps the captions as the window's does, `verbs::test` prints its lines
//! and fails with exit code 1, the window's clock (tick, SPACE, a script reload) holds
//! the timeline where it should, and the session says what each cue means for every mode
//! (ARCHITECTURE.md, "One session").

use relief::scene::Effect;
use relief::script::ScriptError;
use relief::session::{Canvas, FrameError, Frames, Moment, Played, Session};
use relief::testrun::{Options, Runner};
use relief::tolerance::Tolerance;
use relief::verbs::{self, SceneOptions, ShotOptions, TestOptions};
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn workspace(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relief-session-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    Workspace::init(&dir).unwrap();
    dir
}

fn png(path: &Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_rgba8()
}

const CAPTIONED: &str =
    "caption(\"the session's caption\", 10);\nwait(1);\nset(\"tess_inner\", 7);\nwait(9);\n";

#[test]
fn shot_writes_the_sessions_frame_with_its_captions_and_prints_the_state_to_out() {
    let dir = workspace("shot");
    let script = dir.join("s.rhai");
    std::fs::write(&script, CAPTIONED).unwrap();
    let output = dir.join("shot.png");
    let mut out = Vec::new();
    let options = ShotOptions {
        root: dir.clone(),
        script: Some(script.clone()),
        output: Some(output.clone()),
        size: (320, 200),
        aov: relief::render::Output::Color,
        print_state: true,
        stats: false,
        step: None,
        scene: SceneOptions {
            time: Some(2.0),
            ..SceneOptions::default()
        },
    };
    let drawn =
        verbs::shot(&options, &mut out, &mut std::io::stderr()).unwrap_or_else(|f| panic!("{f:?}"));
    assert!(drawn.drew());
    let state = String::from_utf8(out).unwrap();
    assert!(
        state.lines().any(|l| l == "tess_inner=7"),
        "the timeline played to 2 s before the state was printed:\n{state}"
    );

    // The same moment through a session of our own.
    let mut ws = Workspace::open(&dir).unwrap().with_script(Some(script));
    let set = ws.load_scripts().unwrap();
    let (images, _) = ws.load_textures();
    let (canvas, refused) = Canvas::headless(&ws, images).unwrap();
    assert!(refused.is_empty(), "{refused:?}");
    let scene = set.scene(320, 200, canvas.textures.len());
    let mut session = Session::new(set, scene).with_canvas(canvas);
    assert_eq!(session.play(2.0, &mut Log::default()), Played::Reached);
    assert_eq!(session.captions(), vec!["the session's caption"]);
    let frame = session.frame().unwrap();
    let shot = png(&output);
    assert!(frame == shot, "relief shot wrote the session's frame");
    let scene = session.scene.clone();
    let canvas = session.canvas_mut().unwrap();
    let bare = canvas.frame(&scene, &[]).unwrap();
    let differ = frame.pixels().zip(bare.pixels()).filter(|(a, b)| a != b);
    assert!(differ.count() > 500, "the shot has its caption burned in");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_runners_f12_writes_the_frame_with_its_captions_like_the_window() {
    let dir = workspace("f12");
    let script = dir.join("t.rhai");
    std::fs::write(
        &script,
        "caption(\"F12 in a test\", 5);\nscreenshot(\"s\");\npress(\"F12\");\nwait(1);\n",
    )
    .unwrap();
    let mut runner = Runner::new(Options {
        bless: true,
        out_dir: dir.join("out"),
        ..Options::new(&dir)
    })
    .unwrap();
    let case = runner.run_one(&script);
    assert!(case.failures.is_empty(), "{:?}", case.failures);
    assert_eq!(case.saved, vec![dir.join("out/t/relief-001.png")]);
    let screenshot = png(&dir.join("golden/t/s.png"));
    assert!(
        png(&case.saved[0]) == screenshot,
        "F12's frame is the screenshot's, caption included"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn test_prints_a_line_per_script_and_the_summary_and_fails_with_code_1() {
    let dir = workspace("test");
    let script = dir.join("t.rhai");
    std::fs::write(
        &script,
        "at(0, || assert(get(\"z_scale\") > 5, \"too flat\"));\n",
    )
    .unwrap();
    let mut out = Vec::new();
    let options = TestOptions {
        shard: None,
        report: None,
        roots: vec![dir.clone()],
        paths: vec![script.clone()],
        bless: false,
        junit: Some(dir.join("junit.xml")),
        grades: Vec::new(),
        ..TestOptions::default()
    };
    let failure = verbs::test(&options, &mut out, &mut std::io::stderr()).unwrap_err();
    assert_eq!(failure.code(), 1);
    let shown = relief::paths::shown(&script);
    assert_eq!(
        String::from_utf8(out).unwrap(),
        format!("FAIL {shown}\n     {shown}:1:10: error: too flat\n0 passed, 1 failed\n")
    );
    let junit = std::fs::read_to_string(dir.join("junit.xml")).unwrap();
    assert!(junit.contains("failures=\"1\""), "{junit}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_windows_clock_holds_while_paused_and_a_reload_carries_on_from_the_same_time() {
    let load = |src: &str| {
        Arc::new(relief::script::ScriptSet::load(&[("t.rhai".into(), src.into())]).unwrap())
    };
    let src = "tween(\"z_scale\", 3, 10);\nat(5, || press(\"g\"));\n";
    let set = load(src);
    let mut session = Session::new(set.clone(), set.scene(90, 60, 0));
    let tick = |session: &mut Session, dt| session.tick(dt, &mut Log::default());
    tick(&mut session, 1.0);
    tick(&mut session, 1.0);
    assert_eq!(session.player().now(), 2.0);
    let z = session.scene.z_scale;
    assert!(z > 1.0 && z < 3.0, "the tween runs: {z}");
    assert!(!session.toggle_playing(), "SPACE holds the timeline");
    tick(&mut session, 3.0);
    assert_eq!(
        (session.player().now(), session.scene.z_scale),
        (2.0, z),
        "held: nothing moves"
    );
    session.toggle_playing();
    // A reload (a new set, same source): the new timeline carries on at 2 s, without
    // replaying what came before (the tween started at 0 s stays where it was).
    session.follow(&load(src));
    tick(&mut session, 4.0);
    assert_eq!(session.player().now(), 6.0);
    assert!(
        session.scene.wireframe,
        "the at(5) press fired after the reload"
    );
    assert!(session.running());
    tick(&mut session, 5.0);
    assert!(!session.running(), "the timeline ended at 10 s");
    assert_eq!(
        session.scene.z_scale, z,
        "the tween began before the reload: skipped, not replayed"
    );
}

/// What a session handed its mode, in order.
#[derive(Default)]
struct Log {
    calls: Vec<String>,
    /// F12 names the mode says are taken.
    taken: Vec<String>,
}

impl Frames for Log {
    fn still(&mut self, moment: &mut Moment, name: &str, _: &Tolerance) -> Result<(), FrameError> {
        let z = moment.scene.z_scale;
        self.calls.push(format!("still {name} z={z}"));
        Ok(())
    }

    fn f12(&mut self, moment: &mut Moment, name: &str) -> Result<(), FrameError> {
        let z = moment.scene.z_scale;
        self.calls.push(format!("f12 {name} z={z}"));
        Ok(())
    }

    fn taken(&self, name: &str) -> bool {
        self.taken.iter().any(|t| t == name)
    }

    fn error(&mut self, e: &ScriptError) {
        self.calls.push(format!("error {e}"));
    }

    fn effect(&mut self, effect: Effect) {
        self.calls.push(format!("effect {effect:?}"));
    }
}

#[test]
fn the_session_says_what_each_cue_means_and_the_mode_only_where_it_goes() {
    let src = "\
fn bad() { assert(false, \"boom\"); }
at(0.1, || { set(\"z_scale\", 2.0); screenshot(\"a\"); });
at(0.1, || set(\"z_scale\", 3.0));
at(0.2, || press(\"F12\"));
at(0.3, bad);
at(0.4, bad);
at(0.5, || { press(\"v\"); set(\"z_scale\", 4.0); });
at(0.6, || press(\"F12\"));
at(0.7, || { press(\"q\"); screenshot(\"after_q\"); });
at(0.8, || screenshot(\"never\"));
wait(1);
";
    let set = Arc::new(relief::script::ScriptSet::load(&[("t.rhai".into(), src.into())]).unwrap());
    let mut session = Session::new(set.clone(), set.scene(90, 60, 0));
    let mut log = Log {
        taken: vec!["relief-002.png".into()],
        ..Log::default()
    };
    // v stops the play where it fired, so that the mode re-reads the workspace first.
    assert_eq!(session.play(1.0, &mut log), Played::Reload);
    assert_eq!(session.player().now(), 0.5);
    assert_eq!(
        session.scene.z_scale, 4.0,
        "the closure that pressed v ran whole"
    );
    // q stops it for good: nothing after it runs, not even the rest of its own event.
    assert_eq!(session.play(1.0, &mut log), Played::Quit);
    let line = "t.rhai:1:12: error: boom";
    assert_eq!(
        log.calls,
        [
            "still a z=2",
            "effect Screenshot",
            "f12 relief-001.png z=3",
            &format!("error {line}"),
            "effect Reload",
            "effect Screenshot",
            "f12 relief-003.png z=4",
            "effect Quit",
        ],
        "the still at its event's moment, F12 under the next free name, one error line though it fired twice"
    );
    // The window's own F12 key counts on from the timeline's.
    assert_eq!(session.next_f12(&|_| false), "relief-004.png");
    // A still that cannot go where the mode puts it stops the play with the reason.
    struct Full;
    impl Frames for Full {
        fn still(&mut self, _: &mut Moment, name: &str, _: &Tolerance) -> Result<(), FrameError> {
            Err(format!("{name}: no room").into())
        }
        fn error(&mut self, e: &ScriptError) {
            panic!("{e}");
        }
    }
    let mut session = Session::new(set.clone(), set.scene(90, 60, 0));
    assert_eq!(
        session.play(1.0, &mut Full),
        Played::Stopped("a: no room".into())
    );
    assert_eq!(session.player().now(), 0.1);
}

/// A texture saved while a session runs reaches the session's CPU copies (what `height()`
/// samples) as well as the renderer's cycle, both from the reload's one decode
/// (ARCHITECTURE.md, "Shaders").
#[test]
fn a_texture_reload_reaches_the_sessions_cpu_copies() {
    let dir = crate::common::fresh("session", "texture-reload");
    Workspace::init(&dir).unwrap();
    let mut ws = Workspace::open(&dir).unwrap();
    let set = ws.load_scripts().unwrap();
    let (images, _) = ws.load_textures();
    let (canvas, refused) = Canvas::headless(&ws, images).unwrap();
    assert!(refused.is_empty(), "{refused:?}");
    let scene = set.scene(64, 64, canvas.textures.len());
    let mut session = Session::new(set, scene).with_canvas(canvas);
    let mut live = relief::live::Live::new(&ws, &session.canvas().unwrap().renderer);
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("textures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let first = &files[0];
    image::RgbaImage::from_pixel(4, 4, image::Rgba([255, 255, 255, 255]))
        .save_with_format(first, image::ImageFormat::Png)
        .unwrap();
    let hash = relief::textures::hash_bytes(&std::fs::read(first).unwrap());
    let outcome = session.reload(&mut live, &mut ws, None);
    assert!(outcome.textures.is_some(), "{outcome:?}");
    let c = session.canvas().unwrap();
    assert_eq!(c.textures.len(), c.renderer.texture_count());
    assert_eq!(c.textures.len(), files.len());
    let copy = &c.textures[0];
    assert_eq!((copy.hash, copy.width, copy.height), (hash, 4, 4));
    assert_eq!(session.scene.texture_count, files.len());
}
