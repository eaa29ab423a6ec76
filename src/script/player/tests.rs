//! Unit tests of playing timelines: order, determinism, closures, errors and limits.

use super::*;
use crate::scene::Key;

fn set_of(src: &str) -> ScriptSet {
    ScriptSet::load(&[("t.rhai".into(), src.into())]).unwrap_or_else(|e| panic!("{e}"))
}

fn play(set: &ScriptSet, times: &[f64]) -> (Scene, Vec<Cue>, Player) {
    let mut scene = Scene::default();
    scene.apply(Command::Surfaces(set.names.clone()));
    scene.apply(Command::Bindings(set.bound_keys()));
    let mut player = Player::new(set);
    let mut cues = Vec::new();
    for &t in times {
        cues.extend(player.advance_to(set, &mut scene, t, None));
    }
    (scene, cues, player)
}

#[test]
fn top_level_calls_happen_at_the_cursor_that_wait_moves() {
    let set = set_of("press(\"g\");\nscreenshot(\"a\");\nwait(1.5);\nset(\"tess_inner\", 10);\nscreenshot(\"b\");\n");
    let (scene, cues, p) = play(&set, &[1.0]);
    assert!(scene.wireframe && scene.tess_inner != 10);
    assert_eq!(cues.len(), 1, "{cues:?}");
    assert!(matches!(&cues[0], Cue::Screenshot { name, .. } if name == "a"));
    assert!(!p.finished());
    let (scene, cues, p) = play(&set, &[1.0, 1.5]);
    assert_eq!(scene.tess_inner, 10);
    assert!(matches!(&cues[1], Cue::Screenshot { name, .. } if name == "b"));
    assert!(p.finished() && p.end() == 1.5);
}

#[test]
fn the_scene_at_a_time_does_not_depend_on_the_steps() {
    let src = "set(\"paused\", false);\ntween(\"z_scale\", 0.3, 2, \"ease_in_out\");\ncamera_path([#{t: 0, theta: -90, phi: 80, dist: 10}, #{t: 1, theta: 0, phi: 60, dist: 9}, #{t: 3, theta: 120, phi: 40, dist: 12}]);\nat(0.75, || press(\"x\"));\n";
    let set = set_of(src);
    let steps: Vec<f64> = (1..=90).map(|i| i as f64 / 30.0).collect();
    let (a, _, _) = play(&set, &steps);
    let (b, _, _) = play(&set, &[0.2, 2.9, 3.0]);
    assert_eq!(a.camera, b.camera);
    assert!((a.time - 3.0).abs() < 1e-9 && (a.time - b.time).abs() < 1e-9);
    assert_eq!(a.axes, b.axes);
    assert!(!a.axes, "at(0.75) pressed x");
    assert_eq!(
        (a.camera.theta, a.camera.phi, a.camera.dist),
        (120.0, 40.0, 12.0)
    );
    // The tween ran to its end.
    let (c, _, _) = play(&set, &[1.0]);
    let (d, _, _) = play(&set, &[2.0]);
    assert!(c.z_scale < 1.0 && c.z_scale > 0.3, "{}", c.z_scale);
    assert!((d.z_scale - 0.3).abs() < 1e-6, "{}", d.z_scale);
}

#[test]
fn closures_schedule_captions_later_events_and_failures() {
    let src = "at(1, || {\n    caption(\"hello\", 2);\n    assert(get(\"tess_inner\") == 99, \"tess is not 99\");\n    at(0.5, || press(\"g\"));\n});\n";
    let set = set_of(src);
    let (scene, cues, p) = play(&set, &[1.2]);
    assert_eq!(p.captions(), vec!["hello"]);
    assert!(!scene.wireframe);
    match &cues[..] {
        [Cue::Failure(e)] => assert_eq!(e.to_string(), "t.rhai:3:5: error: tess is not 99"),
        other => panic!("{other:?}"),
    }
    let (scene, _, p) = play(&set, &[1.2, 1.6, 3.5]);
    assert!(scene.wireframe, "the nested at(0.5) fired at 1.5");
    assert!(p.captions().is_empty(), "the caption ended at 3");
}

#[test]
fn bad_events_report_their_line_and_change_nothing() {
    let set = set_of("set(\"tess_inner\", 999);\nat(0.5, || { press(\"g\"); set(\"nope\", 1); });\ntween(\"axes\", 1, 1);\n");
    let (scene, cues, _) = play(&set, &[1.0]);
    let lines: Vec<String> = cues
        .iter()
        .map(|c| match c {
            Cue::Error(e) => e.to_string(),
            other => format!("{other:?}"),
        })
        .collect();
    assert!(
        lines[0].starts_with("t.rhai:1:1: error: set: tess_inner"),
        "{lines:?}"
    );
    assert!(
        lines[1].starts_with("t.rhai:3:1: error: tween(\"axes\")"),
        "{lines:?}"
    );
    assert!(
        lines[2].starts_with("t.rhai:2:26:") && lines[2].contains("nope"),
        "{lines:?}"
    );
    assert!(!scene.wireframe, "the failing closure changed nothing");
    assert_eq!(scene, {
        let mut s = Scene::default();
        s.apply(Command::Surfaces(set.names.clone()));
        s
    });
    let _ = Key::Space;
}

#[test]
fn timeline_calls_refuse_bad_arguments_at_load() {
    for (src, want) in [
        ("wait(-1);", "wait: expected seconds >= 0"),
        ("screenshot(\"../x\");", "a name of letters"),
        ("screenshot(\"a\");\nscreenshot(\"a\");", "taken already"),
        ("camera_path([#{t: 0, theta: 0, phi: 80}]);", "has no \"dist\""),
        ("camera_path([#{t: 0, theta: 0, phi: 80, dist: 9}, #{t: 0, theta: 0, phi: 80, dist: 9}]);", "increase"),
        ("tween(\"z_scale\", 1, 1, \"wobbly\");", "unknown easing"),
        ("screenshot(\"a\", #{min_scor: 0.9});", "unknown field"),
        ("press(\"NOPE\");", "not a key"),
        ("let v = get(\"z_scale\");", "inside at() and bind()"),
        ("at(1, || wait(1));\n", ""),
    ] {
        match ScriptSet::load(&[("t.rhai".into(), src.into())]) {
            Err(e) => assert!(!want.is_empty() && e.message.contains(want), "{src}: {e}"),
            Ok(set) => {
                assert!(want.is_empty(), "{src} loaded");
                let (_, cues, _) = play(&set, &[2.0]);
                assert!(matches!(&cues[..], [Cue::Error(e)] if e.message.contains("top level")), "{cues:?}");
            }
        }
    }
}

#[test]
fn a_closure_that_schedules_itself_at_once_stops_with_an_error() {
    for src in [
        "fn again() { at(0, Fn(\"again\")); }\nat(0, Fn(\"again\"));\nwait(1);\npress(\"g\");\n",
        "fn again() { at(1e-20, Fn(\"again\")); }\nat(0.5, Fn(\"again\"));\nwait(1);\npress(\"g\");\n",
    ] {
        let set = set_of(src);
        let (scene, cues, p) = play(&set, &[2.0]);
        let errors: Vec<String> = cues
            .iter()
            .filter_map(|c| match c {
                Cue::Error(e) => Some(e.to_string()),
                _ => None,
            })
            .collect();
        assert_eq!(errors.len(), 1, "{src}: {errors:?}");
        assert!(errors[0].contains("more than 10000 events"), "{}", errors[0]);
        assert!(scene.wireframe, "the timeline plays on after the runaway instant");
        assert!(p.finished());
    }
}

#[test]
fn times_sit_on_a_grid_and_a_camera_at_a_paths_end_stays() {
    let set = set_of("wait(0.1);\nwait(0.2);\npress(\"g\");\n");
    let (scene, _, _) = play(&set, &[0.3]);
    assert!(scene.wireframe, "0.1 + 0.2 is 0.3 on the timeline");
    let set = set_of("camera_path([#{t: 0, theta: -90, phi: 80, dist: 10}, #{t: 1, theta: 0, phi: 60, dist: 9}]);\nwait(1);\ncamera(45, 30, 5);\nwait(1);\n");
    let (scene, _, _) = play(&set, &[0.5, 1.0, 1.5, 2.0]);
    assert_eq!(
        (scene.camera.theta, scene.camera.phi, scene.camera.dist),
        (45.0, 30.0, 5.0)
    );
    // Keys out of range, or a spline that overshoots, stay inside the camera's ranges.
    let set = set_of("camera_path([#{t: 0, theta: 0, phi: 5, dist: 1}, #{t: 1, theta: 0, phi: 5, dist: 1}, #{t: 1.05, theta: 0, phi: 175, dist: 1}, #{t: 5, theta: 0, phi: 175, dist: 1}]);\n");
    for t in [0.9, 2.0] {
        let (scene, _, _) = play(&set, &[t]);
        assert!(
            (0.01..=179.99).contains(&scene.camera.phi),
            "{t}: {}",
            scene.camera.phi
        );
    }
}

#[test]
fn only_asserts_that_ran_count_as_checks() {
    let (_, _, p) = play(&set_of("at(0, || {});\n"), &[1.0]);
    assert_eq!(p.asserts_run(), 0, "an empty closure checks nothing");
    let set = set_of("at(1, || { if get(\"z_scale\") > 5 { assert(true, \"never\"); } });\nat(2, || assert(get(\"z_scale\") == get(\"z_scale\"), \"z\"));\nat(3, || assert(false, \"f\"));\n");
    for (t, want) in [(1.0, 0), (2.0, 1), (3.0, 2)] {
        let (_, _, p) = play(&set, &[t]);
        assert_eq!(p.asserts_run(), want, "at {t} s (a failed assert ran too)");
    }
}

#[test]
fn closure_work_extends_the_end_and_nested_closures_get_the_host() {
    let set = set_of("at(1, || { caption(\"bye\", 3); at(0, || press(\"g\")); });\n");
    let mut scene = Scene::default();
    let mut p = Player::new(&set);
    assert_eq!(p.end(), 1.0);
    p.advance_to(&set, &mut scene, 1.0, None);
    assert_eq!(
        p.end(),
        4.0,
        "the caption started in the closure ends at 4 s"
    );
    assert!(
        scene.wireframe,
        "at(0, f) inside a closure ran at the same instant"
    );
    assert!(!p.finished());
    let checks = set_of("assert(1 + 1 == 2, \"math\");\n");
    assert_eq!(
        Player::new(&checks).asserts_run(),
        1,
        "a top-level assert that held is a check"
    );
}
