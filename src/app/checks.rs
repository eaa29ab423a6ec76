//! F2 in the window: the live checklist. The first F2 starts the worker
//! ([`crate::checklist`]); while the panel is shown, every good reload runs the checks again
//! (a save during a run supersedes it), and showing it again runs them as the files are now.
//! The worker's updates arrive as [`UserEvent::Checklist`].

use super::{say, App, UserEvent};
use crate::checklist::{Broken, Checklist};
use crate::live::Outcome;
use std::io::Write;

impl App {
    /// F2: shows or hides the panel; showing it runs the checks.
    pub(super) fn toggle_checklist(&mut self) {
        let Some(overlay) = &mut self.overlay else {
            say!(
                self,
                "relief: F2: the checklist needs the overlay, which could not start"
            );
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
        // (checks/ is not watched) is run as it is now; while the workspace is broken, at the
        // next good save.
        let textures = std::mem::take(&mut self.checks_textures);
        let broken = self.broken();
        if let Some(list) = &mut self.checklist {
            list.after_reload(broken, Some(textures));
        }
        self.redraw();
    }

    /// What the workspace's current errors leave broken: the shaders (the build of the
    /// last save failed, or the window started on the defaults) or a script.
    fn broken(&self) -> Option<Broken> {
        let status = &self.live.as_ref()?.status;
        Broken::of(
            !status.shader_errors.is_empty(),
            !status.script_errors.is_empty(),
        )
    }

    /// After a reload: a good one that changed something, or the first good one after a
    /// broken one, runs the checks now if the panel is shown (else the next F2 runs them); a
    /// broken one makes the panel say so, and the checks wait for the next good save.
    pub(super) fn checks_after_reload(&mut self, outcome: &Outcome) {
        let changed = outcome
            .shaders
            .is_some_and(|r| matches!(r, crate::build::Refresh::Rebuilt { .. }))
            || outcome.scripts.is_some()
            || outcome.textures.is_some();
        let broken = self.broken();
        let shown = self.overlay.as_ref().is_some_and(|o| o.checklist);
        let Some(list) = &mut self.checklist else {
            return;
        };
        if changed {
            self.checks_textures |= outcome.textures.is_some();
        }
        // The first good save after a broken one runs them, even one that puts back the
        // sources of the results on screen: the panel then says they are up to date.
        let was = list.state.broken;
        let fixed = was.is_some() && broken.is_none();
        let run = ((changed || fixed) && shown).then(|| std::mem::take(&mut self.checks_textures));
        list.after_reload(broken, run);
        if list.state.broken != was {
            match list.state.broken {
                Some(b) => log::info!("checklist: {}", b.status()),
                None => log::info!("checklist: the workspace is good again"),
            }
            self.redraw();
        }
    }

    /// The worker has news.
    pub(super) fn on_checklist(&mut self) {
        let Some(list) = &mut self.checklist else {
            return;
        };
        let runs = list.state.runs;
        let changed = list.poll();
        for line in list.take_warnings() {
            say!(self, "{line}");
        }
        if !changed {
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
