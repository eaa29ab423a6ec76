//! A presenter's steps as the player meets them (docs/scripting.md, "Presenting"): each
//! step that begins is numbered in the order of the play, which for a timeline is the order
//! of time, and a title met twice is an error at its line.

use super::{Cue, Player};
use crate::script::{position_error, ScriptSet};
use rhai::Position;

/// A step that has begun: its title, its moment, and whether the window waits there.
#[derive(Clone, Debug, PartialEq)]
pub struct StepMark {
    pub title: String,
    pub t: f64,
    pub hold: bool,
}

impl Player {
    /// The steps that have begun so far, in order.
    pub fn steps(&self) -> &[StepMark] {
        &self.steps
    }

    /// The step the play is in: the last that began.
    pub fn current_step(&self) -> Option<usize> {
        self.steps.len().checked_sub(1)
    }

    /// A step begins now: its cue, or the error of a title already taken.
    pub(super) fn begin_step(
        &mut self,
        file: &str,
        pos: Position,
        title: String,
        hold: bool,
    ) -> Cue {
        if let Some(i) = self.steps.iter().position(|s| s.title == title) {
            let first = self.steps[i].t;
            return Cue::Error(position_error(
                file,
                pos,
                format!("step({title:?}): the title is taken already (by the step at {first} s); give each step a title of its own"),
            ));
        }
        self.steps.push(StepMark {
            title: title.clone(),
            t: self.now,
            hold,
        });
        Cue::Step {
            index: self.steps.len() - 1,
            title,
            hold,
            t: self.now,
        }
    }
}

/// The steps `set` declares at its scripts' top level, in time order (a closure's steps are
/// known once they begin): (time, title, hold).
pub fn declared(set: &ScriptSet) -> Vec<(f64, String, bool)> {
    let mut steps: Vec<(f64, String, bool)> = set
        .scripts
        .iter()
        .flat_map(|s| {
            s.timeline
                .steps()
                .map(|(t, title, hold)| (super::on_grid(t), title.to_string(), hold))
        })
        .collect();
    steps.sort_by(|a, b| a.0.total_cmp(&b.0));
    steps
}
