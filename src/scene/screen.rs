//! The scene on screen: its view and projections, logical pixels, the eye under a mouse
//! column, and the mouse's light picking and moving (README, Keys and mouse).

use super::camera::{self, Eye};
use super::{Scene, Stereo};
use glam::{Mat4, Vec3};

impl Scene {
    /// The view matrix and the projection for one eye over the full viewport.
    pub fn view(&self) -> Mat4 {
        self.camera.view()
    }

    pub fn projection(&self, eye: Eye) -> Mat4 {
        let (w, h) = self.logical_size(self.viewport.0, self.viewport.1);
        camera::projection(w, h, eye)
    }

    /// A `width`×`height` device-pixel frame in logical pixels (the frustum's units).
    pub fn logical_size(&self, width: u32, height: u32) -> (f32, f32) {
        (
            width.max(1) as f32 / self.scale,
            height.max(1) as f32 / self.scale,
        )
    }

    /// The eye that shows logical column `x`, its view-projection, and `x` in that eye's
    /// full-size frame: double stereo squeezes each eye into half the width (the renderer's
    /// device-pixel halves), and a single-eye mode draws that eye's frustum (anaglyph picks
    /// with the mono one).
    pub fn eye_at(&self, x: f32) -> (Eye, Mat4, f32) {
        let (w, _) = self.logical_size(self.viewport.0, self.viewport.1);
        let (eye, x) = match self.stereo {
            Stereo::Double => {
                let half = (self.viewport.0 / 2) as f32 / self.scale;
                if x < half {
                    (Eye::Left, x * w / half.max(1.0))
                } else {
                    (Eye::Right, (x - half) * w / (w - half).max(1.0))
                }
            }
            Stereo::Left => (Eye::Left, x),
            Stereo::Right => (Eye::Right, x),
            Stereo::Mono | Stereo::Anaglyph => (Eye::Mono, x),
        };
        (eye, self.projection(eye) * self.view(), x)
    }

    pub(super) fn pick_light(&mut self, x: f32, y: f32) {
        let (_, vp, x) = self.eye_at(x);
        let (w, h) = self.logical_size(self.viewport.0, self.viewport.1);
        let distance = |p: Vec3| {
            camera::project(vp, w, h, p)
                .map(|(px, py, _)| (px - x).hypot(py - y))
                .unwrap_or(f32::INFINITY)
        };
        if distance(self.lights[1]) < distance(self.lights[0]) {
            self.light = 1;
        } else {
            self.light = 0;
        }
    }

    pub(super) fn light_to_cursor(&mut self, x: f32, y: f32) {
        let (_, vp, x) = self.eye_at(x);
        let (w, h) = self.logical_size(self.viewport.0, self.viewport.1);
        if let Some((_, _, depth)) = camera::project(vp, w, h, self.lights[self.light]) {
            let p = camera::unproject(vp, w, h, x, y, depth);
            if p.is_finite() {
                self.lights[self.light] = p;
            }
        }
    }
}
