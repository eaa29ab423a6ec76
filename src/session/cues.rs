//! What a timeline cue means, the same in every mode (ARCHITECTURE.md, "One session"):
//!
//! - `screenshot(name)`: the frame of the moment its event fired, handed to
//!   [`Frames::still`];
//! - F12 pressed by a script: that moment's frame under the session's next `relief-NNN.png`
//!   name, handed to [`Frames::f12`] (the window's own F12 key takes the same names);
//! - an assert that did not hold, or an event that could not run (its change was not made):
//!   [`Frames::error`], each distinct line once per script set, and the timeline goes on;
//! - q: the timeline stops and nothing after it runs ([`Played::Quit`]);
//! - v: playing stops there, so that the mode re-reads the workspace before what follows
//!   ([`Played::Reload`]; the mode calls [`Session::reload`] and plays on);
//! - F1, F2, F3, F9 and F11: the window's panels, recording and full screen, which other
//!   modes have not;
//! - `]`, `[` and `\`: nothing; going to a step is the presenter's (the window's keys,
//!   [`Session::next_step`]), never the timeline's own.
//!
//! A mode implements [`Frames`] to say only where those frames and lines go.

use super::{canvas, Session};
use crate::capture::host::RenderHost;
use crate::gpu::Gpu;
use crate::scene::{Effect, Scene};
use crate::script::player::Cue;
use crate::script::ScriptError;
use crate::tolerance::Tolerance;
use image::RgbaImage;
use std::collections::HashSet;

/// Why a frame could not go where a mode puts it: the mode's own error (a still that cannot
/// be written, the frame that could not be made), kept as the error it is.
pub type FrameError = Box<dyn std::error::Error + Send + Sync>;

/// Where a mode puts what the timeline asks for. Every method but `error` does nothing
/// unless the mode has a place for it.
pub trait Frames {
    /// `screenshot(name)` fired; `moment` takes its frame. An Err (a still that cannot be
    /// written) stops the play, and [`Session::play`] returns it.
    fn still(
        &mut self,
        moment: &mut Moment,
        name: &str,
        tolerance: &Tolerance,
    ) -> Result<(), FrameError> {
        let _ = (moment, name, tolerance);
        Ok(())
    }

    /// A script pressed F12; `name` is the session's next `relief-NNN.png`. An Err stops the
    /// play as for `still`.
    fn f12(&mut self, moment: &mut Moment, name: &str) -> Result<(), FrameError> {
        let _ = (moment, name);
        Ok(())
    }

    /// Whether `name` is taken where F12's frames go (the window does not overwrite an
    /// earlier session's shots; the session then counts on to the next free name).
    fn taken(&self, name: &str) -> bool {
        let _ = name;
        false
    }

    /// An assert that did not hold or an event that failed, each distinct line once.
    fn error(&mut self, e: &ScriptError);

    /// A key effect beyond the scene, told before the session acts on it (the window opens
    /// its panels and recording on F1, F2 and F9; the test runner traces it).
    fn effect(&mut self, effect: Effect) {
        let _ = effect;
    }

    /// A step begins at this moment (a recording's chapter, the test runner's failure
    /// lines). An Err stops the play as for `still`.
    fn step(&mut self, moment: &mut Moment, step: &StepBegun) -> Result<(), FrameError> {
        let _ = (moment, step);
        Ok(())
    }
}

/// A presenter's step as it begins.
pub struct StepBegun<'a> {
    /// Its place in the play, from 0.
    pub index: usize,
    pub title: &'a str,
    /// Its moment, in timeline seconds.
    pub t: f64,
}

/// Why [`Session::play`] returned.
#[derive(Debug)]
pub enum Played {
    /// The timeline reached the time asked for.
    Reached,
    /// A script pressed q: nothing after it runs.
    Quit,
    /// A script pressed v: re-read the workspace ([`Session::reload`]), then play on.
    Reload,
    /// A frame could not go where the mode puts it; the play stopped there.
    Stopped(FrameError),
    /// The play stopped at the moment a step began: a hold in a presenting session, or the
    /// step [`Session::go_to_step`] plays to.
    Held,
}

/// Two plays ended alike; a stop is alike when its reason reads the same (the errors of
/// modes need not compare).
impl PartialEq for Played {
    fn eq(&self, other: &Played) -> bool {
        match (self, other) {
            (Played::Stopped(a), Played::Stopped(b)) => a.to_string() == b.to_string(),
            _ => std::mem::discriminant(self) == std::mem::discriminant(other),
        }
    }
}

/// A cue's moment: the scene and the captions as its event fired (not as later events of the
/// same step leave them), and the canvas to take that moment's frame.
pub struct Moment<'a> {
    pub scene: &'a Scene,
    pub captions: &'a [&'a str],
    canvas: Option<canvas::CanvasParts<'a>>,
}

impl Moment<'_> {
    /// The frame of this moment, captions included (what a `screenshot(name)` shows).
    pub fn frame(&mut self) -> Result<RgbaImage, super::SessionError> {
        match &mut self.canvas {
            Some((gpu, renderer, textures, views)) => {
                canvas::color_frame(gpu, renderer, textures, views, self.scene, self.captions)
            }
            None => Err(super::SessionError::NoRenderer(
                "a screenshot needs a renderer",
            )),
        }
    }

    /// The context the frame is drawn with (a failure's line names its renderer).
    pub fn gpu(&self) -> Option<&Gpu> {
        self.canvas.as_ref().map(|(gpu, ..)| &**gpu)
    }
}

impl Session {
    /// Plays the timeline on to `t` seconds; each cue means what this module's header says,
    /// and its frames and lines go to `frames`. Stops early on q, v, or a frame that could not
    /// go where `frames` puts it; the next call goes on from the event after it.
    pub fn play(&mut self, t: f64, frames: &mut dyn Frames) -> Played {
        let Session {
            scene,
            scripts,
            player,
            canvas,
            shots,
            reported,
            stops,
            ..
        } = self;
        let scripts: &crate::script::ScriptSet = scripts;
        let mut stopped = None;
        let mut on_cue = |mut moment: Moment, cue: Cue| {
            // Once stopped, the rest of the event's cues are dropped: nothing after q runs.
            if stopped.is_some() {
                return false;
            }
            stopped = meaning(cue, &mut moment, frames, (shots, reported, stops));
            stopped.is_none()
        };
        let going = match canvas {
            None => player.advance_each(scripts, scene, t, None, &mut |now, captions, cue| {
                let moment = Moment {
                    scene: now,
                    captions,
                    canvas: None,
                };
                on_cue(moment, cue)
            }),
            Some(canvas) => {
                let (gpu, renderer, textures, views) = canvas.parts();
                let mut host = RenderHost::new(gpu, renderer, scripts, textures);
                let going = player.advance_each(
                    scripts,
                    scene,
                    t,
                    Some(&mut host),
                    &mut |now, captions, cue| {
                        let moment = Moment {
                            scene: now,
                            captions,
                            canvas: Some((gpu, renderer, textures, &mut *views)),
                        };
                        on_cue(moment, cue)
                    },
                );
                let seen = host.seen();
                if seen != 0 {
                    canvas.observed =
                        crate::capture::host::mixed(canvas.observed, &seen.to_le_bytes());
                }
                going
            }
        };
        match stopped {
            // A step's frame is its instant's: the events at the same moment after it (the
            // changes the step is about) fire before the play stops.
            Some(Played::Held) => match self.play(self.player.now(), frames) {
                Played::Reached | Played::Held => Played::Held,
                other => other,
            },
            Some(why) => why,
            None => {
                debug_assert!(going, "the player stops only when a cue says so");
                Played::Reached
            }
        }
    }

    /// [`Session::play`] for a mode that reads the workspace once (`shot`, `record`): v
    /// changes nothing there, and the play goes on to `t`.
    pub fn play_on(&mut self, t: f64, frames: &mut dyn Frames) -> Played {
        loop {
            match self.play(t, frames) {
                Played::Reload => {}
                played => return played,
            }
        }
    }

    /// The session's next F12 name that `taken` does not refuse: the window's own F12 key
    /// counts on from the timeline's, and the other way round.
    pub fn next_f12(&mut self, taken: &dyn Fn(&str) -> bool) -> String {
        next_f12(&mut self.shots, taken)
    }
}

/// What one cue does in `frames`: Some, why the play stops here.
fn meaning(
    cue: Cue,
    moment: &mut Moment,
    frames: &mut dyn Frames,
    (shots, reported, stops): (&mut usize, &mut HashSet<String>, &mut super::steps::Stops),
) -> Option<Played> {
    match cue {
        Cue::Step {
            index,
            title,
            hold,
            t,
        } => match frames.step(
            moment,
            &StepBegun {
                index,
                title: &title,
                t,
            },
        ) {
            Err(e) => Some(Played::Stopped(e)),
            Ok(()) => stops.stop_at(index, &title, hold).then_some(Played::Held),
        },
        Cue::Screenshot {
            name, tolerance, ..
        } => frames
            .still(moment, &name, &tolerance)
            .err()
            .map(Played::Stopped),
        Cue::Failure(e) | Cue::Error(e) => {
            if reported.insert(e.to_string()) {
                frames.error(&e);
            }
            None
        }
        Cue::Effect(effect) => {
            frames.effect(effect);
            match effect {
                Effect::Quit => Some(Played::Quit),
                Effect::Reload => Some(Played::Reload),
                Effect::Screenshot => {
                    let name = next_f12(shots, &|n| frames.taken(n));
                    frames.f12(moment, &name).err().map(Played::Stopped)
                }
                // The step keys are the presenter's, not a timeline's: a timeline that went to
                // its own steps would play itself again from within.
                Effect::ToggleHud
                | Effect::ToggleChecklist
                | Effect::ToggleSteps
                | Effect::FullScreen
                | Effect::Record
                | Effect::NextStep
                | Effect::PreviousStep
                | Effect::FirstStep
                | Effect::None => None,
            }
        }
    }
}

fn next_f12(shots: &mut usize, taken: &dyn Fn(&str) -> bool) -> String {
    loop {
        *shots += 1;
        let name = super::f12_name(*shots);
        if !taken(&name) {
            return name;
        }
    }
}
