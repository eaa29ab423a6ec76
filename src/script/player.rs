//! Plays the scripts' timelines onto a [`Scene`]: the one clock that `relief record`,
//! `relief test` and the window share. It fires events in time order (stable by script and
//! call order), runs tweens and camera paths, keeps the captions, and hands back what the
//! caller must do (screenshots, quit, failures). Moving to time t gives the same scene
//! whatever steps were taken to get there, so recordings do not depend on the frame rate.

use super::api::Host;
use super::timeline::{Action, ActiveCaption, ActiveTween, CameraPath, Event};
use super::{position_error, ScriptError, ScriptSet};
use crate::capture::golden::Tolerance;
use crate::scene::props::Value;
use crate::scene::{Command, Effect, Scene};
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

pub struct Player {
    pending: Vec<Pending>,
    next: usize,
    now: f64,
    end: f64,
    tweens: Vec<ActiveTween>,
    captions: Vec<ActiveCaption>,
    paths: Vec<CameraPath>,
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
                event: e.clone(),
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
        }
    }

    /// Timeline seconds played so far.
    pub fn now(&self) -> f64 {
        self.now
    }

    /// When the scheduled timeline ends (0 for a script without one).
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Whether the scripts scheduled anything.
    pub fn has_timeline(&self) -> bool {
        !self.pending.is_empty() || !self.paths.is_empty() || self.end > 0.0
    }

    /// Whether anything can check the frames: a screenshot, an assert, or a closure (which
    /// may assert).
    pub fn has_checks(&self) -> bool {
        self.pending.iter().any(|p| {
            matches!(
                p.event.action,
                Action::Screenshot { .. } | Action::Fail(_) | Action::Call(_)
            )
        })
    }

    /// True once every event has fired and the end is reached.
    pub fn finished(&self) -> bool {
        self.next >= self.pending.len() && self.now >= self.end
    }

    /// The captions on screen now, oldest first.
    pub fn captions(&self) -> Vec<&str> {
        self.captions
            .iter()
            .filter(|c| c.shows_at(self.now))
            .map(|c| c.text.as_str())
            .collect()
    }

    /// Plays on to time `t`, firing every event at or before it.
    pub fn advance_to(
        &mut self,
        set: &ScriptSet,
        scene: &mut Scene,
        t: f64,
        mut host: Option<&mut dyn Host>,
    ) -> Vec<Cue> {
        let mut cues = Vec::new();
        while self.pending.get(self.next).is_some_and(|p| p.event.t <= t) {
            if let Some(more) = self.step(set, scene, reborrow(&mut host)) {
                cues.extend(more);
            }
        }
        self.move_to(set, scene, t);
        cues
    }

    /// Jumps to `t` without firing what comes before it (a reloaded script picks up where the
    /// old one was, instead of replaying its presses).
    pub fn skip_to(&mut self, t: f64) {
        while self.pending.get(self.next).is_some_and(|p| p.event.t <= t) {
            self.next += 1;
        }
        self.now = self.now.max(t);
    }

    /// When the next pending event is due, if any is left.
    pub fn next_time(&self) -> Option<f64> {
        self.pending.get(self.next).map(|p| p.event.t)
    }

    /// Plays on to the next pending event and fires it alone (None when none is left), so a
    /// caller can take a screenshot between two events that share a time.
    pub fn step(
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
            // A step may jump over a path's end: land exactly on its last key.
            if path.start() <= self.now && before <= path.end() {
                if let Some((theta, phi, dist)) = path.at(self.now.min(path.end())) {
                    scene.camera.theta = theta as f32;
                    scene.camera.phi = phi as f32;
                    scene.camera.dist = dist as f32;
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
            Action::Key(key) => match set.press(key, scene) {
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
                    cues.extend(
                        done.effects
                            .into_iter()
                            .filter(|e| *e != Effect::None)
                            .map(Cue::Effect),
                    );
                    for (offset, action, pos) in done.actions {
                        if offset > 0.0 {
                            self.insert(
                                script,
                                Event {
                                    t: self.now + offset,
                                    action,
                                    pos,
                                },
                            );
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
            Action::Caption { text, duration } => self.captions.push(ActiveCaption {
                text,
                start: self.now,
                duration,
            }),
            Action::Screenshot { name, tolerance } => cues.push(Cue::Screenshot {
                file: s.file.clone(),
                name,
                tolerance,
            }),
            Action::Fail(message) => cues.push(Cue::Failure(position_error(&s.file, pos, message))),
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
}
