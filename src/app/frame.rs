//! One window frame: the session's clock moves on by the time since the last frame (its
//! screenshots and F12 frames saved into the workspace as they fire), the session draws into
//! the F9 recording and the window's surface, the overlay's panels go on top, and what the
//! timeline asked of the window follows.

use super::{say, shots, App};
use crate::gpu::Target;
use crate::overlay::Figures;
use crate::scene::Effect;
use crate::script::ScriptError;
use crate::session::{FrameError, Frames, Moment};
use crate::tolerance::Tolerance;
use std::io::Write;
use std::path::Path;
use std::time::Duration;
use std::time::Instant;
use winit::event_loop::ActiveEventLoop;

/// The HUD's clock: swap-to-swap frame time (what a user waits per frame), the CPU's share
/// of it before the swap, and when the last swap returned.
#[derive(Default)]
pub(super) struct FrameTimes {
    last_present: Option<Instant>,
    /// Smoothed over about ten frames, so the number can be read.
    frame_ms: Option<f64>,
    cpu_ms: f64,
}

impl FrameTimes {
    fn presented(&mut self, at: Instant, cpu: Duration) {
        self.cpu_ms = cpu.as_secs_f64() * 1e3;
        if let Some(last) = self.last_present {
            let ms = at.duration_since(last).as_secs_f64() * 1e3;
            // A pause (the scene waiting for input) is not a frame time.
            if ms < 1000.0 {
                self.frame_ms = Some(self.frame_ms.map_or(ms, |avg| 0.9 * avg + 0.1 * ms));
            }
        }
        self.last_present = Some(at);
    }
}

impl App {
    /// One frame: the clock, the timeline's tick, the recording's frame, the scene, the
    /// panels, the swap, then what the timeline asked of the window.
    pub(super) fn draw(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        self.pace.began();
        let dt = self.step(now);
        // Programs built in the background go live on the first frame after they are ready.
        self.poll_builds();
        if self.gl.is_none() || self.session.canvas().is_none() {
            return;
        }
        // A script with steps, even one whose first step is in a closure that has just begun,
        // makes the window a presenter's: it waits at the holds (app/present.rs).
        self.session.present(self.presenting());
        let mut frames = WindowFrames::new(self.workspace.root());
        let played = self.session.tick(dt, &mut frames);
        let WindowFrames {
            effects,
            errors,
            saved,
            ..
        } = frames;
        for line in saved {
            say!(self, "{line}");
        }
        let stop_recording = !self.record_frame();
        let Some((width, height)) = self.gl.as_ref().map(|gl| gl.size()) else {
            return;
        };
        if let Err(e) = self.session.draw(&Target::Window { width, height }) {
            log::warn!("{e}");
        }
        self.paint_overlay((width, height));
        self.present(now);
        self.request_next();
        if stop_recording {
            self.toggle_recording();
        }
        self.after_timeline(event_loop, played, effects, errors);
    }

    /// The seconds the session's clock moves on by this frame.
    fn step(&mut self, now: Instant) -> f64 {
        let dt = now.duration_since(self.last_frame).as_secs_f64();
        self.last_frame = now;
        // Long stalls (a dragged window, a debugger) should not make the animation jump. While
        // F9 records, each frame is one frame of the recording (app/recording.rs).
        match self.recording {
            Some(_) => 1.0 / super::recording::RECORD_FPS,
            None => dt.min(0.1),
        }
    }

    /// The overlay's panels over the scene; a slider moved sets its property.
    fn paint_overlay(&mut self, size: (u32, u32)) {
        let (Some(gl), Some(overlay), Some(live)) = (&self.gl, &mut self.overlay, &self.live)
        else {
            return;
        };
        let canvas = self.session.canvas();
        let names = canvas
            .map(|c| c.renderer.texture_names())
            .unwrap_or_default();
        if overlay.hud {
            // GPU counters from the first F1 on: non-blocking queries, read late.
            if let Some(c) = canvas {
                c.renderer.enable_stats(&c.gpu);
            }
        }
        let workspace = self.workspace.describe();
        let steps = overlay.steps.then(|| super::present::panel(&self.session));
        let figures = Figures {
            status: &live.status,
            frame_ms: self.frame_times.frame_ms,
            pace_hz: self.pace.rate(),
            cpu_ms: self.frame_times.cpu_ms,
            gpu: canvas.and_then(|c| c.renderer.stats()),
            texture_names: &names,
            workspace: &workspace,
            checklist: self.checklist.as_ref().map(|c| &c.state),
            steps: steps.as_ref(),
        };
        let painted = overlay.paint(gl.window(), size, &self.session.scene, &figures);
        if let Some(c) = canvas {
            c.renderer.stamp_overlay();
        }
        if painted.repaint || !painted.changes.is_empty() {
            gl.window().request_redraw();
        }
        for (name, v) in painted.changes {
            let value = crate::scene::props::Value::Float(v);
            if let Err(e) = self.session.scene.set(&name, value) {
                log::warn!("{e}");
            }
        }
    }

    /// Swaps the frame begun at `began` onto the screen, on its beat, and times it.
    fn present(&mut self, began: Instant) {
        let Some(gl) = &self.gl else {
            return;
        };
        let cpu = began.elapsed();
        // A frame that follows the last within a refresh (an animation's, a drag's) waits for
        // its beat (app/pace.rs), rasterised meanwhile; the first after a pause goes at once.
        if let Some(hold) = self.pace.hold(Instant::now()) {
            gl.gpu.flush();
            std::thread::sleep(hold);
        }
        let swap = Instant::now();
        if let Err(e) = gl.present() {
            log::warn!("{e}");
        }
        self.pace.presented(swap.elapsed());
        let since = self.frame_times.last_present.map(|last| last.elapsed());
        self.frame_times.presented(Instant::now(), cpu);
        if let Some(canvas) = self.session.canvas_mut() {
            canvas.builder.prime(&canvas.renderer);
        }
        // With the time since the last frame: the window tests count frames and their pace
        // from these lines, not from their own clock.
        match since {
            Some(d) => log::trace!(
                "frame presented {:.1} ms after the last",
                d.as_secs_f64() * 1e3
            ),
            None => log::trace!("frame presented"),
        }
    }

    /// Asks for the next frame while the scene animates, a timeline plays or F9 records.
    fn request_next(&mut self) {
        let Some(gl) = &self.gl else {
            return;
        };
        let timeline = self.session.playing() && self.session.running();
        let animating = !self.session.scene.paused || timeline || self.recording.is_some();
        // The next frame is due a lead before its beat (app/pace.rs, App::about_to_wait).
        if animating && self.pace.want(Instant::now()) {
            gl.window().request_redraw();
        }
    }
}

/// The window's place for what the timeline asks: stills and F12 frames go into the
/// workspace as they fire; the panels, the recording and the errors wait for the frame's end
/// (they need the whole window).
pub(super) struct WindowFrames<'a> {
    root: &'a Path,
    effects: Vec<Effect>,
    pub(super) errors: Vec<String>,
    /// Where each still and F12 frame went, or why not: a line each, said at the frame's end.
    saved: Vec<String>,
}

impl WindowFrames<'_> {
    pub(super) fn new(root: &Path) -> WindowFrames<'_> {
        WindowFrames {
            root,
            effects: Vec::new(),
            errors: Vec::new(),
            saved: Vec::new(),
        }
    }
}

impl Frames for WindowFrames<'_> {
    fn still(&mut self, moment: &mut Moment, name: &str, _: &Tolerance) -> Result<(), FrameError> {
        let line = shots::save(moment.frame(), &self.root.join(format!("{name}.png")));
        self.saved.push(line);
        Ok(())
    }

    fn f12(&mut self, moment: &mut Moment, name: &str) -> Result<(), FrameError> {
        let line = shots::save(moment.frame(), &self.root.join(name));
        self.saved.push(line);
        Ok(())
    }

    fn taken(&self, name: &str) -> bool {
        self.root.join(name).exists()
    }

    fn error(&mut self, e: &ScriptError) {
        self.errors.push(e.to_string());
    }

    fn effect(&mut self, effect: Effect) {
        // The step keys are not among them: a timeline does not go to its own steps
        // (session/cues.rs).
        if matches!(
            effect,
            Effect::ToggleHud
                | Effect::ToggleChecklist
                | Effect::ToggleSteps
                | Effect::FullScreen
                | Effect::Record
        ) {
            self.effects.push(effect);
        }
    }
}
