//! `relief record`'s timeline loop: a session played with a fixed timestep, every frame
//! drawn by the session into the recorder (the writer threads are in
//! [`crate::capture::record`]), each `screenshot(name)` written as a still.

use super::{FrameError, Frames, Moment, Played, Session, SessionError, StepBegun};
use crate::capture::record::chapters::Chapter;
use crate::capture::record::{frame_count, RecordError, Recorder, Writer, MAX_UNTIL_END};
use crate::script::ScriptError;
use crate::tolerance::Tolerance;
use std::path::{Path, PathBuf};

/// How to record, besides the frames' destination (the [`Writer`]).
pub struct Take {
    pub fps: f64,
    /// How many frames; None: until the timeline ends (closures may extend it as it plays),
    /// at most [`MAX_UNTIL_END`] seconds of it.
    pub frames: Option<usize>,
    /// Where `screenshot(name)` stills go (`<dir>/<name>.png`), and a script's F12 frames
    /// (`<dir>/relief-NNN.png`).
    pub stills: PathBuf,
}

/// How a recording went.
#[derive(Debug, Default)]
pub struct Recorded {
    pub frames: usize,
    /// Seconds of timeline recorded.
    pub seconds: f64,
    /// Events that failed and asserts that did not hold (each was also reported).
    pub errors: usize,
    /// The presenter's steps, as chapters from the recording's start.
    pub chapters: Vec<Chapter>,
}

impl Session {
    /// Draws the scene now, captions included, into the recorder and queues the frame.
    pub fn record_frame(&mut self, recorder: &mut Recorder) -> Result<(), SessionError> {
        recorder.frame(|target| self.draw(target))
    }

    /// Plays the timeline from where it is with a fixed timestep (frame i at i/fps) and
    /// records every frame at the scene's viewport size. `progress` sees (frames done, frames
    /// expected); `report` each failure or error, once. Each `screenshot(name)` (and a script's
    /// F12) is taken as its event fires, before later events of the same frame; q stops the
    /// recording; v changes nothing (a recording reads the workspace once).
    pub fn record(
        &mut self,
        take: &Take,
        writer: Writer,
        progress: &mut dyn FnMut(usize, usize),
        report: &mut dyn FnMut(&ScriptError),
    ) -> Result<Recorded, SessionError> {
        let (w, h) = self.scene.viewport;
        let gpu = &self
            .canvas()
            .ok_or(SessionError::NoRenderer("record: no renderer"))?
            .gpu;
        let mut recorder = Recorder::new(gpu, w, h, writer)?;
        let mut stills = Stills {
            dir: &take.stills,
            report,
            errors: 0,
            from: self.player.now(),
            chapters: Vec::new(),
        };
        let mut i = 0;
        loop {
            let expected = take
                .frames
                .unwrap_or_else(|| frame_count(self.player.end(), take.fps));
            let done = match take.frames {
                Some(n) => i >= n,
                None => i >= expected && self.player.finished(),
            };
            if done {
                break;
            }
            let t = i as f64 / take.fps;
            if take.frames.is_none() && t > MAX_UNTIL_END {
                return Err(SessionError::Endless);
            }
            match self.play_on(t, &mut stills) {
                Played::Reached | Played::Reload | Played::Held => {}
                // q stops the recording: nothing after it runs.
                Played::Quit => break,
                Played::Stopped(e) => return Err(SessionError::Stopped(e)),
            }
            self.record_frame(&mut recorder)?;
            i += 1;
            progress(i, expected.max(i));
        }
        let frames = recorder.finish()?;
        Ok(Recorded {
            frames,
            seconds: frames.saturating_sub(1) as f64 / take.fps,
            errors: stills.errors,
            chapters: stills.chapters,
        })
    }
}

/// A recording's stills and F12 frames go into one folder; its errors to the caller.
struct Stills<'a> {
    dir: &'a Path,
    report: &'a mut dyn FnMut(&ScriptError),
    errors: usize,
    /// The timeline's time when the recording began.
    from: f64,
    chapters: Vec<Chapter>,
}

impl Stills<'_> {
    fn save(&self, moment: &mut Moment, file: &str) -> Result<(), FrameError> {
        let img = moment.frame()?;
        std::fs::create_dir_all(self.dir).map_err(|source| RecordError::File {
            path: self.dir.to_path_buf(),
            source,
        })?;
        let path = self.dir.join(file);
        crate::capture::write_png(&img, &path)
            .map_err(|source| RecordError::Encode { path, source })?;
        Ok(())
    }
}

impl Frames for Stills<'_> {
    fn still(&mut self, moment: &mut Moment, name: &str, _: &Tolerance) -> Result<(), FrameError> {
        self.save(moment, &format!("{name}.png"))
    }

    fn f12(&mut self, moment: &mut Moment, name: &str) -> Result<(), FrameError> {
        self.save(moment, name)
    }

    fn error(&mut self, e: &ScriptError) {
        self.errors += 1;
        (self.report)(e);
    }

    fn step(&mut self, _: &mut Moment, step: &StepBegun) -> Result<(), FrameError> {
        self.chapters.push(Chapter {
            title: step.title.to_string(),
            start: (step.t - self.from).max(0.0),
        });
        Ok(())
    }
}
