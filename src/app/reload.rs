//! Live reload in the window: the watcher's batches and key `v` go through the session
//! (which applies what changed to the scene); here they are reported: each error once on
//! stderr, in the title and the overlay's panel, and "all good again" when they clear.

use super::{say, App, TITLE};
use crate::live::Outcome;
use crate::watch::Batch;

impl App {
    /// Key `v`: re-read everything now.
    pub(super) fn reload(&mut self) {
        let Some(live) = &mut self.live else {
            return;
        };
        let outcome = self.session.reload(live, &mut self.workspace, None);
        self.after_reload(outcome);
    }

    pub(super) fn on_files(&mut self, batch: Batch) {
        let Some(live) = &mut self.live else {
            return;
        };
        let outcome = self.session.reload(live, &mut self.workspace, Some(&batch));
        if !outcome.is_nothing() {
            log::info!(
                "reload {:.1} ms after the first file event",
                batch.first_event.elapsed().as_secs_f64() * 1e3
            );
            self.after_reload(outcome);
        }
    }

    /// The background builds have news (also polled every frame): a save that finished
    /// building is reported like a reload.
    pub(super) fn on_built(&mut self) {
        self.poll_builds();
        self.redraw();
    }

    /// The 100 ms tick while a save builds: the builds are polled (a worker stuck in a
    /// superseded compile is replaced there), and the window redraws only for the HUD's
    /// compile time. A frame nobody looks at would take the cores from the compile.
    pub(super) fn on_build_tick(&mut self) {
        if self.building() {
            log::trace!("build tick");
        }
        self.poll_builds();
        if self.hud_shown() {
            self.redraw();
        }
    }

    /// Whether F1's HUD, the one panel that shows a compile's time, is on screen.
    fn hud_shown(&self) -> bool {
        self.overlay.as_ref().is_some_and(|o| o.hud)
    }

    pub(super) fn poll_builds(&mut self) {
        let (Some(live), Some(canvas)) = (&mut self.live, self.session.canvas_mut()) else {
            return;
        };
        let outcome = live.poll(
            &canvas.gpu.clone(),
            (&mut canvas.builder, &mut canvas.renderer),
        );
        if let Some(outcome) = outcome {
            self.after_reload(outcome);
        }
    }

    /// Whether a save is building in the background.
    pub(super) fn building(&self) -> bool {
        self.live
            .as_ref()
            .is_some_and(|l| l.status.compiling.is_some())
    }

    /// Reports the reload on stderr (each error once) and in the title, and redraws.
    pub(super) fn after_reload(&mut self, outcome: Outcome) {
        self.checks_after_reload(&outcome);
        if let Some(set) = &outcome.scripts {
            for w in set.warnings() {
                say!(self, "{w}");
            }
            // The window's timeline follows the new scripts (bound keys press them); a test
            // run's plays on with the script it started (testrun/play.rs).
            self.session.follow(set);
        }
        let (Some(gl), Some(live)) = (&self.gl, &self.live) else {
            return;
        };
        let status = &live.status;
        let errors: Vec<String> = status
            .script_errors
            .iter()
            .chain(&status.shader_errors)
            .chain(&status.texture_errors)
            .cloned()
            .collect();
        if errors != self.reported {
            for e in errors.iter().filter(|e| !self.reported.contains(e)) {
                say!(self, "{e}");
            }
            if errors.is_empty() {
                say!(self, "relief: all good again");
            }
            self.reported = errors;
        }
        if let Some(crate::build::Refresh::Rebuilt { compile_ms, .. }) = outcome.shaders {
            say!(self, "relief: shaders rebuilt in {compile_ms:.1} ms");
            // An include from a folder not watched yet: saves there reload from now on.
            if let Some(watcher) = &mut self.watcher {
                for e in live.follow(watcher) {
                    say!(
                        self,
                        "relief: {e}; saves there will not reload by themselves (press v)"
                    );
                }
            }
        }
        let title = match status
            .script_errors
            .first()
            .or(status.shader_errors.first())
        {
            Some(first) => format!("{TITLE} — error: {first}"),
            None => TITLE.to_string(),
        };
        gl.window().set_title(&title);
        // A save that has only started building changes nothing on screen but the HUD's
        // compile line: a frame now would only take the cores from the compile.
        let started_building = outcome.only_started_building();
        if !started_building || self.hud_shown() {
            gl.window().request_redraw();
        }
    }
}
