//! `relief record`'s timeline loop: a session played with a fixed timestep, every frame
//! drawn by the session into the recorder (the writer threads are in
//! [`crate::capture::record`]), each `screenshot(name)` written as a still.

use super::Session;
use crate::capture::record::{frame_count, Recorder, Writer, MAX_UNTIL_END};
use crate::scene::Effect;
use crate::script::player::Cue;
use std::path::PathBuf;

/// How to record, besides the frames' destination (the [`Writer`]).
pub struct Take {
    pub fps: f64,
    /// How many frames; None: until the timeline ends (closures may extend it as it plays),
    /// at most [`MAX_UNTIL_END`] seconds of it.
    pub frames: Option<usize>,
    /// Where `screenshot(name)` stills go (`<dir>/<name>.png`).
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
}

impl Session {
    /// Draws the scene now, captions included, into the recorder and queues the frame.
    pub fn record_frame(&mut self, recorder: &mut Recorder) -> Result<(), String> {
        recorder.frame(|target| self.draw(target))
    }

    /// Plays the timeline from where it is with a fixed timestep (frame i at i/fps) and
    /// records every frame at the scene's viewport size. `progress` sees (frames done, frames
    /// expected); `report` each failure or error. Each `screenshot(name)` is taken as its
    /// event fires, before later events of the same frame; q stops the recording.
    pub fn record(
        &mut self,
        take: &Take,
        writer: Writer,
        progress: &mut dyn FnMut(usize, usize),
        report: &mut dyn FnMut(Cue),
    ) -> Result<Recorded, String> {
        let (w, h) = self.scene.viewport;
        let gpu = &self.canvas().ok_or("record: no renderer")?.gpu;
        let mut recorder = Recorder::new(gpu, w, h, writer)?;
        let mut failed: Option<String> = None;
        let mut errors = 0;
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
                return Err(format!(
                    "the timeline is still going after {MAX_UNTIL_END} s (does a closure keep scheduling itself?); give --duration SECONDS"
                ));
            }
            let going = self.play_to(t, &mut |moment, cue| match cue {
                Cue::Screenshot { name, .. } => {
                    let saved = moment.frame().and_then(|img| {
                        std::fs::create_dir_all(&take.stills)
                            .map_err(|e| format!("{}: {e}", take.stills.display()))?;
                        let path = take.stills.join(format!("{name}.png"));
                        crate::capture::write_png(&img, &path)
                            .map_err(|e| format!("{}: {e}", path.display()))
                    });
                    if let Err(e) = saved {
                        failed = Some(e);
                        return false;
                    }
                    true
                }
                // q stops the recording: nothing after it runs.
                Cue::Effect(Effect::Quit) => false,
                Cue::Failure(_) | Cue::Error(_) => {
                    errors += 1;
                    report(cue);
                    true
                }
                Cue::Effect(_) => true,
            });
            if let Some(e) = failed {
                return Err(e);
            }
            if !going {
                break;
            }
            self.record_frame(&mut recorder)?;
            i += 1;
            progress(i, expected.max(i));
        }
        let frames = recorder.finish()?;
        Ok(Recorded {
            frames,
            seconds: frames.saturating_sub(1) as f64 / take.fps,
            errors,
        })
    }
}
