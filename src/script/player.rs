//! Plays the scripts' timelines onto a [`Scene`]: the one clock that `relief record`,
//! `relief test` and the window share. It fires events in time order (stable by script and
//! call order), runs tweens and camera paths, keeps the captions, and hands back what the
//! caller must do (screenshots, quit, failures). Moving to time t gives the same scene
//! whatever steps were taken to get there, so recordings do not depend on the frame rate.

use super::api::Host;
use super::timeline::{Action, ActiveCaption, ActiveTween, CameraPath, Event};
use super::{position_error, ScriptError, ScriptSet};
use crate::scene::camera::{PHI_MAX, PHI_MIN};
use crate::scene::props::Value;
use crate::scene::{Command, Effect, Scene};
use crate::tolerance::Tolerance;
use rhai::Position;

/// What playing asks of the caller.
#[derive(Clone, Debug, PartialEq)]
pub enum Cue {
    /// `screenshot(name)`: take the frame as it is now.
    Screenshot {
        file: String,
        name: String,
        tolerance: Tolerance,
    },
    /// A key asked for something beyond the scene (quit, reload, HUD, F12).
    Effect(Effect),
    /// An `assert` that failed.
    Failure(ScriptError),
    /// An event that could not run (its change was not made).
    Error(ScriptError),
}

struct Pending {
    script: usize,
    event: Event,
}

/// Events that may fire at one instant: a closure that schedules itself with `at(0, f)`
/// (or an offset too small to move the clock) stops here instead of spinning forever.
pub const MAX_EVENTS_PER_INSTANT: usize = 10_000;

/// Timeline times on a nanosecond grid: `wait(0.1); wait(0.2)` lands on 0.3 exactly, as a
/// frame at 3/10 s does.
pub fn on_grid(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

pub struct Player {
    pending: Vec<Pending>,
    next: usize,
    now: f64,
    end: f64,
    tweens: Vec<ActiveTween>,
    captions: Vec<ActiveCaption>,
    paths: Vec<CameraPath>,
    /// The instant events last fired at, and how many fired then.
    instant: (f64, usize),
    /// Asserts that ran so far, held or failed (top-level ones that held at load included).
    asserts: usize,
}

impl Player {
    /// A player at time 0 for every script's timeline in `set`.
    pub fn new(set: &ScriptSet) -> Player {
        let mut pending: Vec<Pending> = Vec::new();
        let mut paths = Vec::new();
        let mut end: f64 = 0.0;
        for (script, s) in set.scripts.iter().enumerate() {
            pending.extend(s.timeline.events.iter().map(|e| Pending {
                script,
                event: Event {
                    t: on_grid(e.t),
                    ..e.clone()
                },
            }));
            paths.extend(s.timeline.paths.iter().cloned());
            end = end.max(s.timeline.end());
        }
        pending.sort_by(|a, b| a.event.t.total_cmp(&b.event.t));
        Player {
            pending,
            next: 0,
            now: 0.0,
            end,
            tweens: Vec::new(),
            captions: Vec::new(),
            paths,
            instant: (f64::NAN, 0),
            asserts: set.scripts.iter().map(|s| s.timeline.passed).sum(),
        }
    }

    /// Timeline seconds played so far.
    pub fn now(&self) -> f64 {
        self.now
    }

    /// When the scheduled timeline ends (0 for a script without one).
    pub fn end(&self) -> f64 {
        on_grid(self.end)
    }

    /// Whether the scripts scheduled anything.
    pub fn has_timeline(&self) -> bool {
        !self.pending.is_empty() || !self.paths.is_empty() || self.end > 0.0
    }

    /// How many asserts have run so far, held or failed: a test checks something only if
    /// one ran (or a screenshot was compared), not because a closure could have asserted.
    pub fn asserts_run(&self) -> usize {
        self.asserts
    }

    /// True once every event has fired and the end is reached.
    pub fn finished(&self) -> bool {
        self.next >= self.pending.len() && self.now >= on_grid(self.end)
    }

    /// The captions on screen now, oldest first.
    pub fn captions(&self) -> Vec<&str> {
        self.captions
            .iter()
            .filter(|c| c.shows_at(self.now))
            .map(|c| c.text.as_str())
            .collect()
    }

    /// Plays on to time `t`, firing every event at or before it; returns what they asked for.
    pub fn advance_to(
        &mut self,
        set: &ScriptSet,
        scene: &mut Scene,
        t: f64,
        host: Option<&mut dyn Host>,
    ) -> Vec<Cue> {
        let mut cues = Vec::new();
        self.advance_each(set, scene, t, host, &mut |_, _, cue| {
            cues.push(cue);
            true
        });
        cues
    }

    /// [`Player::advance_to`], handing each cue to `on_cue` as its event fires, with the scene
    /// and captions of that moment (so a screenshot shows what it should, not what later
    /// events of the same frame made of it). `on_cue` returns false to stop playing there
    /// (a quit); then nothing after that event fires and this returns false.
    pub fn advance_each(
        &mut self,
        set: &ScriptSet,
        scene: &mut Scene,
        t: f64,
        mut host: Option<&mut dyn Host>,
        on_cue: &mut dyn FnMut(&Scene, &[&str], Cue) -> bool,
    ) -> bool {
        let t = on_grid(t);
        while self.pending.get(self.next).is_some_and(|p| p.event.t <= t) {
            if let Some(cues) = self.step(set, scene, reborrow(&mut host)) {
                let captions = self.captions();
                let mut going = true;
                for cue in cues {
                    going &= on_cue(scene, &captions, cue);
                }
                if !going {
                    return false;
                }
            }
        }
        self.move_to(set, scene, t);
        true
    }

    /// Jumps to `t` without firing what comes before it (a reloaded script picks up where the
    /// old one was, instead of replaying its presses).
    pub fn skip_to(&mut self, t: f64) {
        let t = on_grid(t);
        while self.pending.get(self.next).is_some_and(|p| p.event.t <= t) {
            self.next += 1;
        }
        self.now = self.now.max(t);
    }

    /// Plays on to the next pending event and fires it alone (None when none is left).
    fn step(
        &mut self,
        set: &ScriptSet,
        scene: &mut Scene,
        host: Option<&mut dyn Host>,
    ) -> Option<Vec<Cue>> {
        let p = self.pending.get(self.next)?;
        let (script, event) = (p.script, p.event.clone());
        self.next += 1;
        self.move_to(set, scene, event.t.max(self.now));
        let mut cues = Vec::new();
        if self.instant.0 == self.now {
            self.instant.1 += 1;
        } else {
            self.instant = (self.now, 1);
        }
        if self.instant.1 > MAX_EVENTS_PER_INSTANT {
            // Drop the rest of this instant: something keeps scheduling itself at it.
            while self
                .pending
                .get(self.next)
                .is_some_and(|p| p.event.t <= self.now)
            {
                self.next += 1;
            }
            let file = set.scripts.get(script).map_or("", |s| s.file.as_str());
            cues.push(Cue::Error(position_error(
                file,
                event.pos,
                format!(
                    "more than {MAX_EVENTS_PER_INSTANT} events at {:.3} s: does a closure schedule \
                     itself with at(0, ..)? the rest of this instant is skipped",
                    self.now
                ),
            )));
            return Some(cues);
        }
        self.fire(set, scene, script, event.action, event.pos, &mut cues, host);
        Some(cues)
    }

    fn move_to(&mut self, set: &ScriptSet, scene: &mut Scene, t: f64) {
        let before = self.now;
        if t > self.now {
            scene.apply(Command::Advance(t - self.now));
            self.now = t;
        }
        apply_tweens(&mut self.tweens, self.now, scene);
        for path in &self.paths {
            // A step may jump over a path's end: land exactly on its last key, once (a
            // camera() at the end then stays). The spline may overshoot: clamp to the ranges.
            if path.start() <= self.now && before < path.end() {
                if let Some((theta, phi, dist)) = path.at(self.now.min(path.end())) {
                    scene.camera.theta = theta as f32;
                    scene.camera.phi = (phi as f32).clamp(PHI_MIN, PHI_MAX);
                    scene.camera.dist = (dist as f32).clamp(0.1, 1000.0);
                }
            }
        }
        self.captions.retain(|c| c.start + c.duration > self.now);
        set.set_value("time", scene.time);
    }

    #[allow(clippy::too_many_arguments)]
    fn fire(
        &mut self,
        set: &ScriptSet,
        scene: &mut Scene,
        script: usize,
        action: Action,
        pos: Position,
        cues: &mut Vec<Cue>,
        host: Option<&mut dyn Host>,
    ) {
        let Some(s) = set.scripts.get(script) else {
            return;
        };
        let error = |message: String| Cue::Error(position_error(&s.file, pos, message));
        match action {
            Action::Key(key) => match set.press_with(key, scene, host) {
                Ok(effects) => cues.extend(
                    effects
                        .into_iter()
                        .filter(|e| *e != Effect::None)
                        .map(Cue::Effect),
                ),
                Err(e) => cues.push(Cue::Error(e)),
            },
            Action::Commands(commands) => {
                for c in commands {
                    let effect = scene.apply(c);
                    if effect != Effect::None {
                        cues.push(Cue::Effect(effect));
                    }
                }
            }
            Action::Set(name, value) => {
                if let Err(e) = scene.set(&name, value) {
                    cues.push(error(format!("set: {e}")));
                }
            }
            Action::Camera(theta, phi, dist) => {
                let mut next = scene.clone();
                for (name, v) in [
                    ("camera_theta", theta),
                    ("camera_phi", phi),
                    ("camera_dist", dist),
                ] {
                    if let Err(e) = next.set(name, Value::Float(v)) {
                        cues.push(error(format!("camera: {e}")));
                        return;
                    }
                }
                *scene = next;
            }
            Action::Call(f) => match s.call(&f, scene, host) {
                Ok(done) => {
                    self.asserts += done.asserts;
                    cues.extend(
                        done.effects
                            .into_iter()
                            .filter(|e| *e != Effect::None)
                            .map(Cue::Effect),
                    );
                    for (offset, action, pos) in done.actions {
                        if offset > 0.0 || matches!(action, Action::Call(_)) {
                            // Closures run as events of their own (at this instant for
                            // at(0, f)), never nested inside this one.
                            let t = on_grid(self.now + offset);
                            self.insert(script, Event { t, action, pos });
                        } else {
                            self.fire(set, scene, script, action, pos, cues, None);
                        }
                    }
                }
                Err(e) => cues.push(Cue::Error(e)),
            },
            Action::Tween {
                name,
                to,
                duration,
                easing,
            } => match scene.get(&name) {
                Ok(Value::Float(from)) => self.start_tween(
                    ActiveTween {
                        name,
                        from,
                        to,
                        start: self.now,
                        duration,
                        easing,
                    },
                    scene,
                ),
                Ok(Value::Int(from)) => self.start_tween(
                    ActiveTween {
                        name,
                        from: from as f64,
                        to,
                        start: self.now,
                        duration,
                        easing,
                    },
                    scene,
                ),
                Ok(other) => cues.push(error(format!(
                    "tween({name:?}): the property is {other}, not a number"
                ))),
                Err(e) => cues.push(error(format!("tween: {e}"))),
            },
            Action::Caption { text, duration } => {
                self.end = self.end.max(self.now + duration);
                self.captions.push(ActiveCaption {
                    text,
                    start: self.now,
                    duration,
                })
            }
            Action::Screenshot { name, tolerance } => cues.push(Cue::Screenshot {
                file: s.file.clone(),
                name,
                tolerance,
            }),
            Action::Fail(message) => {
                self.asserts += 1;
                cues.push(Cue::Failure(position_error(&s.file, pos, message)))
            }
        }
    }

    fn start_tween(&mut self, tween: ActiveTween, scene: &mut Scene) {
        self.tweens.retain(|t| t.name != tween.name);
        self.end = self.end.max(tween.start + tween.duration);
        self.tweens.push(tween);
        // Its first value applies now, so a zero-length tween is a plain set.
        apply_tweens(&mut self.tweens, self.now, scene);
    }

    /// A later event that a closure scheduled: it goes among the pending ones in time order.
    fn insert(&mut self, script: usize, event: Event) {
        self.end = self.end.max(event.t);
        let at = self.pending[self.next..]
            .iter()
            .position(|p| p.event.t > event.t)
            .map_or(self.pending.len(), |i| self.next + i);
        self.pending.insert(at, Pending { script, event });
    }
}

/// Sets every tween's value at `now` (integers round) and drops the finished ones. A tween
/// whose property went away (a param removed by a reload) just stops.
fn apply_tweens(tweens: &mut Vec<ActiveTween>, now: f64, scene: &mut Scene) {
    tweens.retain(|tw| {
        let (v, done) = tw.at(now);
        let value = match scene.get(&tw.name) {
            Ok(Value::Int(_)) => Value::Int(v.round() as i64),
            _ => Value::Float(v),
        };
        scene.set(&tw.name, value).is_ok() && !done
    });
}

fn reborrow<'a>(host: &'a mut Option<&mut dyn Host>) -> Option<&'a mut dyn Host> {
    match host {
        Some(h) => Some(&mut **h),
        None => None,
    }
}

#[cfg(test)]
mod tests {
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
}
