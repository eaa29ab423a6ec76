//! F12 and the timeline's `screenshot(name)` in the window: the session's frame of that
//! moment, captions included, written to the workspace (the frame `relief shot` renders).

use super::{say, App};
use crate::capture::Frame;
use crate::session::SessionError;
use image::RgbaImage;
use std::io::Write;
use std::path::Path;

impl App {
    /// F12: the frame now as `relief-NNN.png`, the next name not taken yet (so an earlier
    /// session's shots are not overwritten).
    pub(super) fn screenshot(&mut self) {
        if self.session.canvas().is_none() {
            return;
        }
        let root = self.workspace.root();
        let name = self.session.next_f12(&|name| root.join(name).exists());
        let line = save(self.session.frame(), &root.join(name));
        say!(self, "{line}");
    }
}

/// Writes a screenshot; the line that says where, or why not.
pub(super) fn save(frame: Result<RgbaImage, SessionError>, path: &Path) -> String {
    match frame.map(|img| Frame::Color(img).save(path)) {
        Ok(Ok(())) => format!("relief: saved {}", path.display()),
        Err(e) => format!("relief: screenshot failed: {e}"),
        Ok(Err(e)) => format!("relief: screenshot failed: {e}"),
    }
}
