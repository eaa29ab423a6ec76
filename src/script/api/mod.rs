//! The scene and timeline functions a script can call, and where each call goes.
//!
//! Inside a `bind(key, f)` or `at(t, f)` closure, a `CallState` holds a copy of the scene:
//! `press`, `set`, `get` and `camera` change it at once, `probe` and `height` ask the
//! [`Host`] (the renderer's thread) for what is on screen, and `tween`, `caption`,
//! `screenshot` and `assert` come back as actions for the player. At the top level of a
//! script there is no scene yet: the same calls are scheduled on the script's [`Timeline`]
//! at its cursor, which `wait` moves on. `Calls` holds that rule in one place; each
//! built-in (builtins.rs) states only what it does in each case.

mod builtins;
mod convert;
mod shading;
mod steps;

pub use super::bridge::{Host, Probe};
use super::bridge::{Link, Reply, Request};
use super::timeline::{within_limit, Action, Event, Timeline};
use crate::scene::{Command, Effect, Scene};
use rhai::{EvalAltResult, Position};
use std::sync::{Arc, Mutex};

pub(crate) use builtins::register;

type Res<T> = Result<T, Box<EvalAltResult>>;

/// A closure at work: the scene it changes, and what it asks of the player.
pub(crate) struct CallState {
    pub scene: Scene,
    pub effects: Vec<Effect>,
    /// (seconds from now, action, where the script asked for it).
    pub actions: Vec<(f64, Action, Position)>,
    /// Asserts that ran and held (a failed one comes back as an action).
    pub asserts: usize,
    pub link: Option<Link>,
}

impl CallState {
    /// Applies a command to the closure's scene, keeping what it asks beyond the scene.
    fn apply(&mut self, command: Command) {
        let effect = self.scene.apply(command);
        self.effects.push(effect);
    }
}

pub(crate) type Slot = Arc<Mutex<Option<CallState>>>;
pub(crate) type TimelineSlot = Arc<Mutex<Timeline>>;

/// What every built-in reaches: the running closure's session, if one runs, and the
/// script's timeline.
#[derive(Clone)]
struct Calls {
    slot: Slot,
    rec: TimelineSlot,
}

impl Calls {
    /// `f` on the running closure's session; None at the top level.
    fn session<T>(&self, f: impl FnOnce(&mut CallState) -> Result<T, String>) -> Res<Option<T>> {
        let mut guard = self
            .slot
            .lock()
            .map_err(|_| "the scene is unavailable".to_string())?;
        match guard.as_mut() {
            Some(session) => f(session).map(Some).map_err(Into::into),
            None => Ok(None),
        }
    }

    /// Whether a closure is running (else the script's top level is).
    fn in_closure(&self) -> Res<bool> {
        Ok(self.session(|_| Ok(()))?.is_some())
    }

    fn timeline<T>(&self, f: impl FnOnce(&mut Timeline) -> Result<T, String>) -> Res<T> {
        let mut guard = self
            .rec
            .lock()
            .map_err(|_| "the timeline is unavailable".to_string())?;
        f(&mut guard).map_err(Into::into)
    }

    /// The rule: inside a closure `now` acts on its session, at the top level `top` acts on
    /// the timeline.
    fn route(
        &self,
        now: impl FnOnce(&mut CallState) -> Result<(), String>,
        top: impl FnOnce(&mut Timeline) -> Result<(), String>,
    ) -> Res<()> {
        match self.session(now)? {
            Some(()) => Ok(()),
            None => self.timeline(top),
        }
    }

    /// A scene change: made at once inside a closure, scheduled as `later` at the cursor at
    /// the top level.
    fn now_or_later(
        &self,
        pos: Position,
        now: impl FnOnce(&mut CallState) -> Result<(), String>,
        later: Action,
    ) -> Res<()> {
        match self.session(now)? {
            Some(()) => Ok(()),
            None => self.schedule(later, 0.0, pos),
        }
    }

    /// Schedules `action` at the cursor (+ `offset`) at the top level, or hands it to the
    /// player inside a closure (where `offset` counts from now).
    fn schedule(&self, action: Action, offset: f64, pos: Position) -> Res<()> {
        let handed = action.clone();
        self.route(
            |s| {
                s.actions.push((offset, handed, pos));
                Ok(())
            },
            |tl| {
                let t = tl.cursor + offset;
                let end = match &action {
                    Action::Tween { duration, .. } | Action::Caption { duration, .. } => {
                        t + duration
                    }
                    _ => t,
                };
                within_limit(action.name(), end).map_err(|e| e.to_string())?;
                tl.events.push(Event { t, action, pos });
                Ok(())
            },
        )
    }

    /// Asks the host through the session's link; an error outside `relief test`/`record`.
    fn ask(&self, what: &str, request: impl FnOnce(Scene) -> Request) -> Res<Reply> {
        let reply = self.session(|s| {
            let link = s.link.as_ref().ok_or_else(|| {
                format!("{what}() needs the renderer: it works in `relief test` and `relief record` timelines")
            })?;
            link.requests
                .send(request(s.scene.clone()))
                .map_err(|_| format!("{what}(): the renderer has gone"))?;
            link.replies
                .recv()
                .map_err(|_| format!("{what}(): the renderer has gone"))
        })?;
        reply.ok_or_else(|| format!("{what}() works inside at() and bind() closures").into())
    }
}
