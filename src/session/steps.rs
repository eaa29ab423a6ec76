//! A presenter's steps (docs/scripting.md, "Presenting"): going to a step, forward or back,
//! shows exactly what playing to it shows, since the timeline's time is deterministic. Going
//! forward plays on to the step; going back plays again from the session's start to it. The
//! play stops at the moment the step begins (as a screenshot's moment: the events after it at
//! the same instant fire when the play goes on). A presenting session (the window) also waits
//! at every step with `hold`, until the next key.

use super::{Frames, Played, Session};
use crate::script::player::steps_declared;
use crate::script::ScriptError;

/// Which step a play stops at.
#[derive(Clone, Debug, PartialEq)]
pub enum StepTarget {
    /// The n-th step of the play, from 0.
    Index(usize),
    Title(String),
}

/// How the play stops at steps.
#[derive(Clone, Debug, Default)]
pub(super) struct Stops {
    /// Holds wait for the next key (the window).
    pub presenting: bool,
    /// The step being gone to.
    pub target: Option<StepTarget>,
    /// Waiting at a hold.
    pub held: bool,
}

impl Stops {
    /// Whether the play stops where step `index`, `title`, begins.
    pub fn stop_at(&mut self, index: usize, title: &str, hold: bool) -> bool {
        let wait = self.presenting && hold;
        match &self.target {
            Some(StepTarget::Index(n)) if *n == index => {}
            Some(StepTarget::Title(t)) if t == title => {}
            // Going to a step passes the holds before it.
            Some(_) => return false,
            None if wait => {}
            None => return false,
        }
        self.target = None;
        self.held = wait;
        true
    }
}

/// One line of the step list (F3).
#[derive(Clone, Debug, PartialEq)]
pub struct StepEntry {
    pub title: String,
    /// When it begins, once known: a step inside a closure is known when it has begun.
    pub t: f64,
    pub hold: bool,
    /// The step the play is in.
    pub current: bool,
}

/// Why a play could not go to a step.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    #[error("the timeline has no step {0} (it has {1}; they count from 1)")]
    NoIndex(usize, usize),
    #[error("the timeline has no step {0:?} (its steps: {1})")]
    NoTitle(String, String),
    /// A title asked of a timeline that has no steps at all: no list to name.
    #[error("the timeline has no step {0:?}: it has no steps (step(\"title\") makes one)")]
    NoSteps(String),
    #[error("the play stopped before the step: {0}")]
    Stopped(String),
}

/// The frames of a play that goes to a step: nothing is drawn, saved or compared on the way
/// (the frame is the step's), and errors are reported as the play reports them.
struct Seeking<'a>(&'a mut dyn Frames);

impl Frames for Seeking<'_> {
    fn error(&mut self, e: &ScriptError) {
        self.0.error(e);
    }
}

impl Session {
    /// The window presents: the play waits at each step with `hold` for the next key.
    pub fn present(&mut self, on: bool) {
        self.stops.presenting = on;
    }

    /// Whether the play waits at a hold.
    pub fn held(&self) -> bool {
        self.stops.held
    }

    /// Whether the scripts have steps: one has begun, or a script declares one at its top
    /// level. Cheap enough for every frame (the window asks it to know whether it presents).
    pub fn has_steps(&self) -> bool {
        !self.player.steps().is_empty()
            || self
                .scripts
                .scripts
                .iter()
                .any(|s| s.timeline.steps().next().is_some())
    }

    /// The steps known so far, in order: those that have begun, then those the scripts
    /// declare at their top level that have not.
    pub fn steps(&self) -> Vec<StepEntry> {
        let begun = self.player.steps();
        let current = self.player.current_step();
        let mut out: Vec<StepEntry> = begun
            .iter()
            .enumerate()
            .map(|(i, s)| StepEntry {
                title: s.title.clone(),
                t: s.t,
                hold: s.hold,
                current: Some(i) == current,
            })
            .collect();
        for (t, title, hold) in steps_declared(&self.scripts) {
            if !begun.iter().any(|s| s.title == title) {
                out.push(StepEntry {
                    title,
                    t,
                    hold,
                    current: false,
                });
            }
        }
        out
    }

    /// The next key: on from a hold, else to the next step.
    pub fn next_step(&mut self, frames: &mut dyn Frames) -> Result<(), StepError> {
        if self.stops.held {
            self.stops.held = false;
            return Ok(());
        }
        let next = self.player.current_step().map_or(0, |i| i + 1);
        self.go_to_step(StepTarget::Index(next), frames)
    }

    /// To the step the play is in, from its own moment on; from that moment, to the one
    /// before.
    pub fn previous_step(&mut self, frames: &mut dyn Frames) -> Result<(), StepError> {
        let Some(current) = self.player.current_step() else {
            return self.go_to_step(StepTarget::Index(0), frames);
        };
        let begun = self.player.steps()[current].t;
        let at_it = self.player.now() <= begun;
        let back = if at_it {
            current.saturating_sub(1)
        } else {
            current
        };
        self.go_to_step(StepTarget::Index(back), frames)
    }

    /// Plays to the moment `target` begins: on from here when it is ahead, again from the
    /// session's start when it is behind. A step the timeline does not reach leaves the play
    /// at its end, and says so.
    pub fn go_to_step(
        &mut self,
        target: StepTarget,
        frames: &mut dyn Frames,
    ) -> Result<(), StepError> {
        let begun = self.player.steps();
        let behind = match &target {
            StepTarget::Index(n) => *n < begun.len(),
            StepTarget::Title(t) => begun.iter().any(|s| &s.title == t),
        };
        if behind {
            self.restart();
        }
        self.stops.held = false;
        self.stops.target = Some(target.clone());
        let mut seeking = Seeking(frames);
        let played = loop {
            match self.play(self.player.end(), &mut seeking) {
                // v and q while seeking: the workspace is not re-read, nothing quits.
                Played::Reload | Played::Quit if !self.player.finished() => {}
                played => break played,
            }
        };
        self.stops.target = None;
        match played {
            Played::Held => Ok(()),
            Played::Stopped(e) => Err(StepError::Stopped(e.to_string())),
            _ => Err(self.missing(&target)),
        }
    }

    fn missing(&self, target: &StepTarget) -> StepError {
        let titles: Vec<String> = self.steps().into_iter().map(|s| s.title).collect();
        match target {
            StepTarget::Index(n) => StepError::NoIndex(n + 1, titles.len()),
            StepTarget::Title(t) if titles.is_empty() => StepError::NoSteps(t.clone()),
            StepTarget::Title(t) => StepError::NoTitle(
                t.clone(),
                titles
                    .iter()
                    .map(|t| format!("{t:?}"))
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
        }
    }

    /// The session as it began: the scene and the player at time 0, the window's size kept.
    fn restart(&mut self) {
        let mut scene = self.start.clone();
        scene.viewport = self.scene.viewport;
        scene.scale = self.scene.scale;
        self.scene = scene;
        self.player = crate::script::player::Player::new(&self.scripts);
        self.stops.held = false;
    }
}
