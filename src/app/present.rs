//! The presenter's window (docs/scripting.md, "Presenting"). While the scripts have steps
//! the window presents: the session waits at every hold, `]`, `[` and `\` go to the next,
//! the previous and the first step, and so do PAGEDOWN and PAGEUP, which presentation
//! remotes send (the lab's keys for the light's z give way to them only then). A step that
//! is not there is one line on stderr and in the error panel. F3 shows the step list, F11
//! full screen on the window's monitor with the panels off (the captions are the frame's,
//! so they stay).

use super::frame::WindowFrames;
use super::{say, App};
use crate::panels;
use crate::scene::{Effect, Key};
use crate::session::{Played, Session, StepTarget};
use std::io::Write;
use std::time::Instant;
use winit::event_loop::ActiveEventLoop;
use winit::window::Fullscreen;

/// The step list (F3) of `session`, as the overlay paints it.
pub(super) fn panel(session: &Session) -> panels::Steps {
    panels::Steps {
        steps: session
            .steps()
            .into_iter()
            .map(|s| panels::Step {
                title: s.title,
                t: s.t,
                hold: s.hold,
                current: s.current,
            })
            .collect(),
        held: session.held(),
    }
}

impl App {
    /// Whether the window presents: the scripts have steps (the ones a closure declares
    /// count once they have begun).
    pub(super) fn presenting(&self) -> bool {
        self.session.has_steps()
    }

    /// What PAGEDOWN and PAGEUP mean while the window presents; None otherwise (the light's
    /// z, as in the lab's table).
    pub(super) fn remote(&self, key: Key) -> Option<Effect> {
        match key {
            Key::PageDown if self.presenting() => Some(Effect::NextStep),
            Key::PageUp if self.presenting() => Some(Effect::PreviousStep),
            _ => None,
        }
    }

    /// `]`, `[` or `\` (or the remote's keys): the session goes to the step, playing to it
    /// as the timeline does (its errors on the way are reported as the timeline's), and the
    /// window says where it is.
    pub(super) fn go_to_step(&mut self, event_loop: &ActiveEventLoop, effect: Effect) {
        let key = match effect {
            Effect::NextStep => "]",
            Effect::PreviousStep => "[",
            _ => "\\",
        };
        let presenting = self.presenting();
        self.session.present(presenting);
        let was_held = self.session.held();
        let line = if presenting {
            let mut frames = WindowFrames::new(self.workspace.root());
            let gone = match effect {
                Effect::NextStep => self.session.next_step(&mut frames),
                Effect::PreviousStep => self.session.previous_step(&mut frames),
                _ => self.session.go_to_step(StepTarget::Index(0), &mut frames),
            };
            let errors = std::mem::take(&mut frames.errors);
            self.after_timeline(event_loop, Played::Reached, Vec::new(), errors);
            gone.err().map(|e| format!("relief: {key}: {e}"))
        } else {
            // The session would play a timeline without steps to its end looking for one.
            Some(format!(
                "relief: {key}: the scripts have no steps (docs/scripting.md, \"Presenting\")"
            ))
        };
        match &line {
            Some(line) => say!(self, "{line}"),
            None if was_held && effect == Effect::NextStep => {
                let at = self.step_line().unwrap_or_default();
                say!(self, "relief: on from {at}");
            }
            None => self.say_step(),
        }
        if let Some(live) = &mut self.live {
            live.status.step_error = line;
        }
        // The play to the step is not the window's time: the clock goes on from here.
        self.last_frame = Instant::now();
        self.redraw();
    }

    /// The step the play is in: `step 2 of 4: Title`.
    fn step_line(&self) -> Option<String> {
        let steps = self.session.steps();
        let i = steps.iter().position(|s| s.current)?;
        Some(format!(
            "step {} of {}: {}",
            i + 1,
            steps.len(),
            steps[i].title
        ))
    }

    /// Says on stderr which step the play is in, and whether it waits there.
    pub(super) fn say_step(&mut self) {
        let Some(at) = self.step_line() else {
            return;
        };
        let held = if self.session.held() {
            " (held: ] or PAGEDOWN goes on)"
        } else {
            ""
        };
        say!(self, "relief: {at}{held}");
    }

    /// F11: full screen on the monitor the window is on, the panels hidden; again, the
    /// window as it was, with its panels.
    pub(super) fn toggle_full_screen(&mut self) {
        let Some(gl) = &self.gl else {
            return;
        };
        let window = gl.window();
        match self.full_screen.take() {
            None => {
                window.set_fullscreen(Some(Fullscreen::Borderless(window.current_monitor())));
                let shown = self.overlay.as_mut().map(|o| o.hide_panels());
                self.full_screen = Some(shown.unwrap_or_default());
                say!(self, "relief: full screen (F11 again leaves it)");
            }
            Some(shown) => {
                window.set_fullscreen(None);
                if let Some(o) = &mut self.overlay {
                    o.show_panels(shown);
                }
                say!(self, "relief: full screen off");
            }
        }
        self.redraw();
    }
}
