//! F9: the window's frames, as the session draws them (captions included), recorded to
//! `relief-rec-NNN/` through the recording pipeline of `relief record`. While it records, the
//! scene steps by one frame of the recording's rate each frame (app/frame.rs) and the window
//! is paced at that rate (app/pace.rs), so the frames play back at the speed they were drawn
//! at: a display faster than the rate would otherwise record more frames a second than they
//! play at, and a machine slower than it (each frame waits for its PNG) fewer.

use super::{say, App};
use crate::capture::record::{Recorder, Sink, Writer};
use std::io::Write;

/// The frame rate of an F9 recording.
pub(super) const RECORD_FPS: f64 = 60.0;

impl App {
    /// Starts recording to the next `relief-rec-NNN/`, or stops and says where it went.
    pub(super) fn toggle_recording(&mut self) {
        if let Some((recorder, dir)) = self.recording.take() {
            self.pace.record_at(None);
            match recorder.finish() {
                Ok(n) => say!(self, "relief: recorded {n} frames to {}", dir.display()),
                Err(e) => say!(self, "relief: recording failed: {e}"),
            }
            return;
        }
        let Some(gl) = &self.gl else {
            return;
        };
        let (w, h) = self.session.scene.viewport;
        // The next folder that does not exist yet: earlier sessions' recordings stay whole.
        let dir = loop {
            self.recordings += 1;
            let dir = self
                .workspace
                .root()
                .join(format!("relief-rec-{:03}", self.recordings));
            if !dir.exists() {
                break dir;
            }
        };
        let started = Writer::new(Sink::Pngs(dir.clone()), w, h, RECORD_FPS)
            .and_then(|writer| Recorder::new(&gl.gpu, w, h, writer));
        match started {
            Ok(r) => {
                say!(self, "relief: recording to {} (F9 stops)", dir.display());
                self.recording = Some((r, dir));
                self.pace.record_at(Some(RECORD_FPS));
                self.redraw();
            }
            Err(e) => say!(self, "relief: cannot record: {e}"),
        }
    }

    /// Queues this frame of the session to the recording; false when recording must stop
    /// (the window changed size, or writing failed), said on stderr.
    pub(super) fn record_frame(&mut self) -> bool {
        let Some((recorder, _)) = &mut self.recording else {
            return true;
        };
        if self.session.scene.viewport != recorder.size() {
            say!(self, "relief: the window changed size: recording stopped");
            return false;
        }
        if let Err(e) = self.session.record_frame(recorder) {
            say!(self, "relief: recording failed: {e}");
            return false;
        }
        true
    }
}
