//! The spherical camera and the course's physical-screen projection (pure math, no GL).

use glam::{Mat4, Vec3, Vec4Swizzles};

/// Logical pixels per world unit on the physical screen (a HiDPI window has more device
/// pixels per logical pixel, so it shows the same picture, sharper).
pub const RESOLUTION: f32 = 100.0;
pub const NEAR: f32 = 4.0;
pub const FAR: f32 = 20.0;
/// Distance from the eye to the physical screen.
pub const SCREEN_DISTANCE: f32 = 10.0;
/// Distance between the two eyes (stereo).
pub const EYE_SEPARATION: f32 = 0.8;
pub const PHI_MIN: f32 = 0.01;
pub const PHI_MAX: f32 = 179.99;

/// Which eye a projection is for: e = 0 for mono, −1 left, +1 right.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Eye {
    Mono,
    Left,
    Right,
}

impl Eye {
    pub fn offset(self) -> f32 {
        match self {
            Eye::Mono => 0.0,
            Eye::Left => -1.0,
            Eye::Right => 1.0,
        }
    }
}

/// A camera on a sphere around the origin, angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub theta: f32,
    pub phi: f32,
    pub dist: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            theta: -90.0,
            phi: 80.0,
            dist: 10.0,
        }
    }
}

impl Camera {
    /// eye = d·(cosθ·sinφ, sinθ·sinφ, cosφ).
    pub fn eye(&self) -> Vec3 {
        let (t, p) = (self.theta.to_radians(), self.phi.to_radians());
        self.dist * Vec3::new(t.cos() * p.sin(), t.sin() * p.sin(), p.cos())
    }

    /// Looks at the origin with up = +z.
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), Vec3::ZERO, Vec3::Z)
    }

    /// A left drag: θ −= dx/3, φ −= dy/3, φ clamped.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.theta -= dx / 3.0;
        self.phi = (self.phi - dy / 3.0).clamp(PHI_MIN, PHI_MAX);
    }
}

/// The physical-screen frustum for a viewport of `w`×`h` logical pixels, shared by mono and
/// both eyes:
/// P = frustum((−w/2R − shift)k, (w/2R − shift)k, −h/2R·k, h/2R·k, near, far) · translate(−shift).
pub fn projection(width: f32, height: f32, eye: Eye) -> Mat4 {
    let shift = 0.5 * eye.offset() * EYE_SEPARATION;
    let k = NEAR / SCREEN_DISTANCE;
    let half_w = 0.5 * width.max(1.0) / RESOLUTION;
    let half_h = 0.5 * height.max(1.0) / RESOLUTION;
    Mat4::frustum_rh_gl(
        (-half_w - shift) * k,
        (half_w - shift) * k,
        -half_h * k,
        half_h * k,
        NEAR,
        FAR,
    ) * Mat4::from_translation(Vec3::new(-shift, 0.0, 0.0))
}

/// Projects a world point to window pixels (origin top-left, y down) of a `width`×`height`
/// frame, with its NDC depth.
pub fn project(view_proj: Mat4, width: f32, height: f32, p: Vec3) -> Option<(f32, f32, f32)> {
    let clip = view_proj * p.extend(1.0);
    if clip.w <= 1e-6 {
        return None;
    }
    let ndc = clip.xyz() / clip.w;
    let x = (ndc.x * 0.5 + 0.5) * width;
    let y = (1.0 - (ndc.y * 0.5 + 0.5)) * height;
    Some((x, y, ndc.z))
}

/// The inverse of [`project`]: a window pixel and an NDC depth back to world space.
pub fn unproject(view_proj: Mat4, width: f32, height: f32, x: f32, y: f32, depth: f32) -> Vec3 {
    let ndc = glam::Vec4::new(
        2.0 * x / width.max(1.0) - 1.0,
        1.0 - 2.0 * y / height.max(1.0),
        depth,
        1.0,
    );
    let world = view_proj.inverse() * ndc;
    world.xyz() / world.w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_eye_is_in_front_and_above() {
        let eye = Camera::default().eye();
        assert!((eye.length() - 10.0).abs() < 1e-4);
        assert!(eye.y < -9.0 && eye.z > 1.0 && eye.x.abs() < 1e-4, "{eye}");
    }

    #[test]
    fn focal_length_is_1000_px_whatever_the_size() {
        for (w, h) in [(900.0, 600.0), (1800.0, 1200.0), (320.0, 200.0)] {
            let p = projection(w, h, Eye::Mono);
            // A point 1 unit right of the axis at depth 10 lands 100 px right of centre.
            let (x, _, _) = project(p, w, h, Vec3::new(1.0, 0.0, -10.0)).unwrap();
            assert!((x - (w / 2.0 + 100.0)).abs() < 1e-2, "{w}x{h}: {x}");
        }
    }

    #[test]
    fn eyes_agree_at_the_screen_distance() {
        // Zero parallax at zs: a point on the physical screen projects to the same pixel.
        let on_screen = Vec3::new(0.3, 0.2, -SCREEN_DISTANCE);
        let l = project(projection(900.0, 600.0, Eye::Left), 900.0, 600.0, on_screen).unwrap();
        let r = project(
            projection(900.0, 600.0, Eye::Right),
            900.0,
            600.0,
            on_screen,
        )
        .unwrap();
        assert!((l.0 - r.0).abs() < 1e-3 && (l.1 - r.1).abs() < 1e-3);
        let far = Vec3::new(0.3, 0.2, -15.0);
        let l = project(projection(900.0, 600.0, Eye::Left), 900.0, 600.0, far).unwrap();
        let r = project(projection(900.0, 600.0, Eye::Right), 900.0, 600.0, far).unwrap();
        assert!(r.0 > l.0 + 1.0, "a far point has positive parallax");
    }

    #[test]
    fn unproject_inverts_project() {
        let vp = projection(900.0, 600.0, Eye::Mono) * Camera::default().view();
        let p = Vec3::new(0.7, -1.0, 1.5);
        let (x, y, z) = project(vp, 900.0, 600.0, p).unwrap();
        assert!((unproject(vp, 900.0, 600.0, x, y, z) - p).length() < 1e-3);
    }

    #[test]
    fn orbit_clamps_phi() {
        let mut c = Camera::default();
        c.orbit(30.0, 3000.0);
        assert_eq!(c.theta, -100.0);
        assert_eq!(c.phi, PHI_MIN);
        c.orbit(0.0, -3000.0);
        assert_eq!(c.phi, PHI_MAX);
    }
}
