//! F2 in the window: the live checklist. The first F2 starts the worker
//! ([`crate::checklist`]); while the panel is shown, every good reload runs the checks again
//! (a save during a run supersedes it), and showing it again runs them as the files are now.
//! The worker's updates arrive as [`UserEvent::Checklist`].

use super::{App, UserEvent};
use crate::checklist::Checklist;
use crate::live::Outcome;

impl App {
    /// F2: shows or hides the panel; showing it runs the checks.
    pub(super) fn toggle_checklist(&mut self) {
        let Some(overlay) = &mut self.overlay else {
            eprintln!("relief: F2: the checklist needs the overlay, which could not start");
            return;
        };
        overlay.checklist = !overlay.checklist;
        if !overlay.checklist {
            return;
        }
        if self.checklist.is_none() {
            let proxy = self.proxy.clone();
            self.checklist = Some(Checklist::start(self.workspace.root(), move || {
                let _ = proxy.send_event(UserEvent::Checklist);
            }));
        }
        // Every F2 that shows the panel runs the checks: a check script edited meanwhile
        // (checks/ is not watched) is run as it is now.
        let textures = std::mem::take(&mut self.checks_textures);
        if let Some(list) = &mut self.checklist {
            list.request(textures);
        }
        self.redraw();
    }

    /// After a reload: a good one that changed something runs the checks now if the panel is
    /// shown (else the next F2 runs them).
    pub(super) fn checks_after_reload(&mut self, outcome: &Outcome) {
        let good = !outcome.shaders_failed && !outcome.scripts_failed;
        let changed = outcome
            .shaders
            .is_some_and(|r| matches!(r, crate::render::Refresh::Rebuilt { .. }))
            || outcome.surfaces.is_some()
            || outcome.textures_changed;
        if !good || !changed || self.checklist.is_none() {
            return;
        }
        self.checks_textures |= outcome.textures_changed;
        let shown = self.overlay.as_ref().is_some_and(|o| o.checklist);
        if let (true, Some(list)) = (shown, &mut self.checklist) {
            list.request(std::mem::take(&mut self.checks_textures));
        }
    }

    /// The worker has news.
    pub(super) fn on_checklist(&mut self) {
        let Some(list) = &mut self.checklist else {
            return;
        };
        let runs = list.state.runs;
        if !list.poll() {
            return;
        }
        if let (true, Some(r)) = (list.state.runs > runs, &list.state.results) {
            log::info!(
                "checklist: {} of {} points, {:.2} s after the request",
                r.earned,
                r.max,
                r.seconds
            );
        }
        self.redraw();
    }
}
