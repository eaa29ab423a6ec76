//! Timelines: what a script schedules (events, tweens, camera paths, captions, screenshots)
//! and the pure maths that plays them (Catmull-Rom camera paths, easing, tweens).
//!
//! Times given explicitly (`at(t, f)`, a camera path's keys) are timeline seconds from the
//! start. The calls without a time (`press`, `set`, `camera`, `tween`, `caption`,
//! `screenshot` at the top level of a script) happen at the script's cursor, which `wait(s)`
//! moves on. Timeline time always runs while a timeline plays; the scene's own clock (`time`,
//! the SPACE animation) runs only while the scene is unpaused.

use crate::scene::props::Value;
use crate::scene::Key;
use crate::tolerance::Tolerance;
use rhai::{FnPtr, Position};

mod path;

pub use path::{CameraPath, Easing, Keyframe};

/// A camera path or a timeline time that a script may not schedule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimelineError {
    #[error("camera_path needs at least two keys")]
    TooFewKeys,
    #[error("camera_path: key times must increase ({0} then {1})")]
    KeyOrder(f64, f64),
    /// `what` (the call) would schedule something at `t` seconds.
    #[error("{what}: the timeline would reach {} s, past its one-hour limit ({MAX_SECONDS} s)", seconds(*t))]
    PastLimit { what: String, t: f64 },
}

/// A time as the limit's message shows it: exponent notation once it is huge.
fn seconds(t: f64) -> String {
    if t < 1e9 {
        format!("{t}")
    } else {
        format!("{t:e}")
    }
}

/// What an event does when its time comes.
#[derive(Clone, Debug)]
pub enum Action {
    Key(Key),
    /// Mouse input, as the window turns it into commands (`drag`, `click`).
    Commands(Vec<crate::scene::Command>),
    Set(String, Value),
    Camera(f64, f64, f64),
    /// `at(t, f)`: runs the script's closure on the scene.
    Call(FnPtr),
    Tween {
        name: String,
        to: f64,
        duration: f64,
        easing: Easing,
    },
    Caption {
        text: String,
        duration: f64,
    },
    Screenshot {
        name: String,
        tolerance: Tolerance,
    },
    /// `step(title)`: a presenter's step begins here; with `hold`, the window's timeline
    /// waits here for the next key.
    Step {
        title: String,
        hold: bool,
    },
    /// A top-level `assert` that failed when the script loaded.
    Fail(String),
}

impl Action {
    /// The script call that makes this action, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Action::Key(_) => "press",
            Action::Commands(_) => "drag/click",
            Action::Set(..) => "set",
            Action::Camera(..) => "camera",
            Action::Call(_) => "at",
            Action::Tween { .. } => "tween",
            Action::Caption { .. } => "caption",
            Action::Screenshot { .. } => "screenshot",
            Action::Step { .. } => "step",
            Action::Fail(_) => "assert",
        }
    }
}

/// An action at a timeline time, from the script position that scheduled it.
#[derive(Clone, Debug)]
pub struct Event {
    pub t: f64,
    pub action: Action,
    pub pos: Position,
}

/// The one-hour limit: no timeline time (a wait's cursor, an event, a tween's or caption's
/// end, a camera key) may lie past it, in any mode, so playback and frame counts stay
/// bounded whatever a script asks (`wait(1e300)`).
pub const MAX_SECONDS: f64 = 3600.0;

/// Refuses a timeline time past [`MAX_SECONDS`], naming the call.
pub fn within_limit(what: &str, t: f64) -> Result<(), TimelineError> {
    if t > MAX_SECONDS {
        return Err(TimelineError::PastLimit {
            what: what.to_string(),
            t,
        });
    }
    Ok(())
}

/// A script's timeline, as its top level left it.
#[derive(Clone, Debug, Default)]
pub struct Timeline {
    /// In the order they were scheduled (playback sorts them by time, stably).
    pub events: Vec<Event>,
    pub paths: Vec<CameraPath>,
    /// Where `wait` left the cursor.
    pub cursor: f64,
    /// The tolerance `tolerance(#{..})` set for the screenshots after it.
    pub tolerance: Tolerance,
    /// `size(w, h)`: the frame size for `relief test` and `relief record`.
    pub size: Option<(u32, u32)>,
    /// Top-level asserts that held when the script loaded (they count as checks).
    pub passed: usize,
    /// `requirement(id, title, points)`: what the script checks, for grading.
    pub requirements: Vec<super::requirement::Requirement>,
}

impl Timeline {
    /// True when the script scheduled anything at all.
    pub fn is_empty(&self) -> bool {
        self.events.is_empty() && self.paths.is_empty()
    }

    /// When the last thing ends: an event, a tween or caption's end, a path's end, a wait.
    pub fn end(&self) -> f64 {
        let events = self.events.iter().map(|e| match &e.action {
            Action::Tween { duration, .. } | Action::Caption { duration, .. } => e.t + duration,
            _ => e.t,
        });
        events
            .chain(self.paths.iter().map(CameraPath::end))
            .fold(self.cursor, f64::max)
    }

    /// The steps the script declared at its top level: (time, title, hold), in call order.
    pub fn steps(&self) -> impl Iterator<Item = (f64, &str, bool)> {
        self.events.iter().filter_map(|e| match &e.action {
            Action::Step { title, hold } => Some((e.t, title.as_str(), *hold)),
            _ => None,
        })
    }

    pub fn screenshots(&self) -> impl Iterator<Item = &str> {
        self.events.iter().filter_map(|e| match &e.action {
            Action::Screenshot { name, .. } => Some(name.as_str()),
            _ => None,
        })
    }
}

/// A tween in flight.
#[derive(Clone, Debug, PartialEq)]
pub struct ActiveTween {
    pub name: String,
    pub from: f64,
    pub to: f64,
    pub start: f64,
    pub duration: f64,
    pub easing: Easing,
}

impl ActiveTween {
    /// The value at time `t`, and whether the tween is over.
    pub fn at(&self, t: f64) -> (f64, bool) {
        if self.duration <= 0.0 || t >= self.start + self.duration {
            return (self.to, true);
        }
        let u = self.easing.apply((t - self.start) / self.duration);
        (self.from + (self.to - self.from) * u, false)
    }
}

/// A caption on screen from `start` for `duration` seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct ActiveCaption {
    pub text: String,
    pub start: f64,
    pub duration: f64,
}

impl ActiveCaption {
    pub fn shows_at(&self, t: f64) -> bool {
        t >= self.start && t < self.start + self.duration
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(t: f64, theta: f64, phi: f64, dist: f64) -> Keyframe {
        Keyframe {
            t,
            theta,
            phi,
            dist,
        }
    }

    #[test]
    fn tweens_interpolate_then_hold() {
        let t = ActiveTween {
            name: "z_scale".into(),
            from: 1.0,
            to: 3.0,
            start: 2.0,
            duration: 2.0,
            easing: Easing::Linear,
        };
        assert_eq!(t.at(2.0), (1.0, false));
        assert_eq!(t.at(3.0), (2.0, false));
        assert_eq!(t.at(4.0), (3.0, true));
        assert_eq!(t.at(9.0), (3.0, true));
    }

    #[test]
    fn the_end_counts_durations_paths_and_waits() {
        let mut tl = Timeline::default();
        assert_eq!(tl.end(), 0.0);
        tl.cursor = 1.5;
        assert_eq!(tl.end(), 1.5);
        tl.events.push(Event {
            t: 1.0,
            action: Action::Caption {
                text: "hi".into(),
                duration: 2.0,
            },
            pos: Position::NONE,
        });
        assert_eq!(tl.end(), 3.0);
        tl.paths.push(
            CameraPath::new(
                vec![key(0.0, 0.0, 80.0, 10.0), key(4.0, 0.0, 80.0, 10.0)],
                Easing::Linear,
            )
            .unwrap(),
        );
        assert_eq!(tl.end(), 4.0);
    }
}
