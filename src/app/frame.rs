//! One window frame: the session's clock moves on by the time since the last frame (its
//! screenshots taken as they fire), the session draws into the F9 recording and the window's
//! surface, the overlay's panels go on top, and what the timeline asked for follows.

use super::{shots, App};
use crate::gpu::Target;
use crate::overlay::Figures;
use crate::script::player::Cue;
use std::time::Duration;
use std::time::Instant;
use winit::event_loop::ActiveEventLoop;

/// The HUD's clock: swap-to-swap frame time (what a user waits per frame), the CPU's share
/// of it before the swap, and when the last swap returned.
#[derive(Default)]
pub(super) struct Timing {
    last_present: Option<Instant>,
    /// Smoothed over about ten frames, so the number can be read.
    frame_ms: Option<f64>,
    cpu_ms: f64,
}

impl Timing {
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
    pub(super) fn draw(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        let dt = now.duration_since(self.last_frame).as_secs_f64();
        self.last_frame = now;
        // Long stalls (a dragged window, a debugger) should not make the animation jump.
        let dt = dt.min(0.1);
        if let Some(set) = self.workspace.scripts() {
            self.session.follow(set);
        }
        // Programs built in the background go live on the first frame after they are ready.
        self.poll_builds();
        if self.gl.is_none() || self.session.canvas().is_none() {
            return;
        }
        let mut cues = Vec::new();
        let root = self.workspace.root().to_path_buf();
        self.session.tick(dt, &mut |moment, cue| {
            match cue {
                // Taken as its event fires, before later events of this frame.
                Cue::Screenshot { name, .. } => {
                    shots::save(moment.frame(), &root.join(format!("{name}.png")))
                }
                other => cues.push(other),
            }
            true
        });
        let stop_recording = !self.record_frame();
        let Some(gl) = &self.gl else {
            return;
        };
        let (width, height) = gl.size();
        if let Err(e) = self.session.draw(&Target::Window { width, height }) {
            log::warn!("{e}");
        }
        if let (Some(overlay), Some(live)) = (&mut self.overlay, &self.live) {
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
            let figures = Figures {
                status: &live.status,
                frame_ms: self.timing.frame_ms,
                cpu_ms: self.timing.cpu_ms,
                gpu: canvas.and_then(|c| c.renderer.stats()),
                texture_names: &names,
                workspace: &workspace,
                checklist: self.checklist.as_ref().map(|c| &c.state),
            };
            let painted =
                overlay.paint(gl.window(), (width, height), &self.session.scene, &figures);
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
        let cpu = now.elapsed();
        if let Err(e) = gl.present() {
            log::warn!("{e}");
        }
        self.timing.presented(Instant::now(), cpu);
        let timeline = self.session.playing() && self.session.running();
        if !self.session.scene.paused || timeline || self.recording.is_some() {
            gl.window().request_redraw();
        }
        if stop_recording {
            self.toggle_recording();
        }
        self.on_cues(event_loop, cues);
    }
}
