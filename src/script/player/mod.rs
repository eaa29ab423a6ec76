//! Plays the scripts' timelines onto a [`Scene`]: the one clock that `relief record`,
//! `relief test` and the window share. It fires events in time order (stable by script and
//! call order), runs tweens and camera paths, keeps the captions, and hands back what the
//! caller must do (screenshots, quit, failures). Moving to time t gives the same scene
//! whatever steps were taken to get there, so recordings do not depend on the frame rate.

use super::api::Host;
use super::timeline::{Action, ActiveCaption, ActiveTween, CameraPath, Event};
use super::{position_error, Called, ScriptError, ScriptSet};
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
    /// `step(title)`: the `index`-th step of the play (from 0) begins, at `t` s.
    Step {
        index: usize,
        title: String,
        hold: bool,
        t: f64,
    },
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
    /// The steps that have begun, in order.
    steps: Vec<StepMark>,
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
            steps: Vec::new(),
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
        let mut to = Firing {
            set,
            scene,
            cues: &mut cues,
            host,
        };
        self.fire(&mut to, script, event.action, event.pos);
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

    /// Fires one event of script number `script`: what it changes goes into `to.scene`, and
    /// what it asks of the caller into `to.cues`.
    fn fire(&mut self, to: &mut Firing<'_, '_>, script: usize, action: Action, pos: Position) {
        let set = to.set;
        let Some(s) = set.scripts.get(script) else {
            return;
        };
        let error = |message: String| Cue::Error(position_error(&s.file, pos, message));
        let effects = |effects: Vec<Effect>| {
            effects
                .into_iter()
                .filter(|e| *e != Effect::None)
                .map(Cue::Effect)
        };
        match action {
            Action::Key(key) => match set.press_with(key, to.scene, to.host.take()) {
                Ok(done) => to.cues.extend(effects(done)),
                Err(e) => to.cues.push(Cue::Error(e)),
            },
            Action::Commands(commands) => {
                let done = commands.into_iter().map(|c| to.scene.apply(c)).collect();
                to.cues.extend(effects(done));
            }
            Action::Set(name, value) => {
                if let Err(e) = to.scene.set(&name, value) {
                    to.cues.push(error(format!("set: {e}")));
                }
            }
            Action::Camera(theta, phi, dist) => {
                let mut next = to.scene.clone();
                let applied = [
                    ("camera_theta", theta),
                    ("camera_phi", phi),
                    ("camera_dist", dist),
                ]
                .into_iter()
                .try_for_each(|(name, v)| next.set(name, Value::Float(v)));
                match applied {
                    Ok(()) => *to.scene = next,
                    Err(e) => to.cues.push(error(format!("camera: {e}"))),
                }
            }
            Action::Call(f) => match s.call(&f, to.scene, to.host.take()) {
                Ok(done) => self.called(to, script, done),
                Err(e) => to.cues.push(Cue::Error(e)),
            },
            Action::Tween {
                name,
                to: target,
                duration,
                easing,
            } => {
                if let Err(why) = self.tween(to.scene, name, target, duration, easing) {
                    to.cues.push(error(why));
                }
            }
            Action::Caption { text, duration } => {
                self.end = self.end.max(self.now + duration);
                self.captions.push(ActiveCaption {
                    text,
                    start: self.now,
                    duration,
                })
            }
            Action::Screenshot { name, tolerance } => to.cues.push(Cue::Screenshot {
                file: s.file.clone(),
                name,
                tolerance,
            }),
            Action::Step { title, hold } => {
                let cue = self.begin_step(&s.file, pos, title, hold);
                to.cues.push(cue);
            }
            Action::Fail(message) => {
                self.asserts += 1;
                to.cues
                    .push(Cue::Failure(position_error(&s.file, pos, message)))
            }
        }
    }

    /// What a closure did: its effects become cues, what it scheduled goes among the pending
    /// events, and its timeline calls for now fire at once.
    fn called(&mut self, to: &mut Firing<'_, '_>, script: usize, done: Called) {
        self.asserts += done.asserts;
        to.cues.extend(
            done.effects
                .into_iter()
                .filter(|e| *e != Effect::None)
                .map(Cue::Effect),
        );
        for (offset, action, pos) in done.actions {
            if offset > 0.0 || matches!(action, Action::Call(_)) {
                // Closures run as events of their own (at this instant for at(0, f)), never
                // nested inside this one.
                let t = on_grid(self.now + offset);
                self.insert(script, Event { t, action, pos });
            } else {
                self.fire(to, script, action, pos);
            }
        }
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

/// What an event fires into: the scripts, the scene it changes, the cues it leaves, and the
/// renderer its first key or closure may ask (`probe()`; the ones it fires in turn get none).
struct Firing<'a, 'h> {
    set: &'a ScriptSet,
    scene: &'a mut Scene,
    cues: &'a mut Vec<Cue>,
    host: Option<&'h mut dyn Host>,
}

fn reborrow<'a>(host: &'a mut Option<&mut dyn Host>) -> Option<&'a mut dyn Host> {
    match host {
        Some(h) => Some(&mut **h),
        None => None,
    }
}

#[cfg(test)]
mod tests;

mod steps;
mod tweens;

use tweens::apply_tweens;

pub use steps::{declared as steps_declared, StepMark};
