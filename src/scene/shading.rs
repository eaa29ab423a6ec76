//! The lab's lighting computed on the CPU (docs/instructors.md, "Write your own checks"):
//! Blinn-Phong with the scene's two lights, its viewer and relief's material, at a drawn
//! point and normal, in world space. The lab's checks hold the drawn colour to it (E5, E6,
//! E9); it is written from the lab's statement, not from the shaders, so that it is an
//! independent evaluation.

use super::{
    Scene, GLOBAL_AMBIENT, LIGHT_AMBIENT, LIGHT_DIFFUSE, LIGHT_SPECULAR, MATERIAL_AMBIENT,
    MATERIAL_SHININESS, MATERIAL_SPECULAR,
};
use glam::Vec3;

/// What the lighting gives at one point, term by term, before the framebuffer clamps it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shade {
    /// The colour: ambient + diffuse + specular of both lights.
    pub color: Vec3,
    /// How much the colour may move per unit change of N·H (the specular's slope), for a
    /// bound on solutions that compute H another correct way (per vertex, interpolated).
    pub specular_slope: f32,
}

/// Blinn-Phong at world point `p` with world normal `n` (any length; flipped to face the
/// viewer, as a two-sided surface is lit) and diffuse colour `diffuse`, for the scene's
/// camera (mono), lights (positional: from the light to the point; directional: the
/// light's own xyz) and viewer (local: towards the eye; else the eye space's +z).
pub fn blinn_phong(scene: &Scene, p: Vec3, n: Vec3, diffuse: Vec3) -> Shade {
    let eye = scene.camera.eye();
    let to_eye = (eye - p).normalize_or_zero();
    let view = scene.camera.view();
    // The eye space's +z in world space: the direction an infinite viewer looks from.
    let backward = view
        .inverse()
        .transform_vector3(Vec3::Z)
        .normalize_or_zero();
    let v = if scene.local_viewer { to_eye } else { backward };
    let mut n = n.normalize_or_zero();
    if n.dot(p - eye) > 0.0 {
        n = -n;
    }
    let mut color = Vec3::splat(GLOBAL_AMBIENT * MATERIAL_AMBIENT);
    let mut slope = 0.0;
    for light in scene.lights {
        let l = if scene.light_positional {
            light - p
        } else {
            light
        }
        .normalize_or_zero();
        let n_dot_l = n.dot(l).max(0.0);
        color += Vec3::splat(LIGHT_AMBIENT * MATERIAL_AMBIENT) + LIGHT_DIFFUSE * diffuse * n_dot_l;
        if n_dot_l > 0.0 {
            let h = (l + v).normalize_or_zero();
            let n_dot_h = n.dot(h).max(0.0);
            let k = LIGHT_SPECULAR * MATERIAL_SPECULAR;
            color += Vec3::splat(k * n_dot_h.powf(MATERIAL_SHININESS));
            slope += k * MATERIAL_SHININESS * n_dot_h.powf(MATERIAL_SHININESS - 1.0);
        }
    }
    Shade {
        color,
        specular_slope: slope,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::default()
    }

    #[test]
    fn a_point_facing_nothing_has_the_ambient_terms_only() {
        let mut s = scene();
        // Both lights straight below a point whose normal faces up: no diffuse, no specular.
        s.lights = [Vec3::new(0.0, 0.0, -5.0); 2];
        let c = blinn_phong(&s, Vec3::ZERO, Vec3::Z, Vec3::ONE);
        let ambient = GLOBAL_AMBIENT * MATERIAL_AMBIENT + 2.0 * LIGHT_AMBIENT * MATERIAL_AMBIENT;
        // The normal faces the camera above, and the lights are behind the surface.
        assert!(
            (c.color - Vec3::splat(ambient)).abs().max_element() < 1e-6,
            "{c:?}"
        );
        assert_eq!(c.specular_slope, 0.0);
    }

    #[test]
    fn a_light_straight_above_along_the_normal_gives_its_full_diffuse() {
        let mut s = scene();
        s.camera.phi = 0.01;
        s.lights = [Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.0, 0.0, 3.0)];
        let red = Vec3::new(1.0, 0.0, 0.0);
        let c = blinn_phong(&s, Vec3::ZERO, -Vec3::Z, red).color;
        // The lab's normals point down (z < 0): flipped to face the eye above. N·L = 1, and
        // N·H = 1 for a light and an eye straight above: full specular.
        let ambient = 2.0 * LIGHT_AMBIENT * MATERIAL_AMBIENT;
        let spec = 2.0 * LIGHT_SPECULAR * MATERIAL_SPECULAR;
        let want = Vec3::splat(ambient + spec) + 2.0 * LIGHT_DIFFUSE * red;
        assert!((c - want).abs().max_element() < 1e-3, "{c} {want}");
        // A directional light: its xyz is the direction to it, wherever the point is.
        s.light_positional = false;
        let far = blinn_phong(&s, Vec3::new(1.5, 0.0, 0.0), Vec3::Z, red).color;
        let here = blinn_phong(&s, Vec3::ZERO, Vec3::Z, red).color;
        assert!((far.x - here.x).abs() < 1e-6, "{far} {here}");
    }

    #[test]
    fn the_viewer_moves_the_highlight_only_when_local() {
        let mut s = scene();
        s.lights = [Vec3::new(0.0, -1.0, 1.5), Vec3::new(0.0, -1.0, 1.5)];
        let p = Vec3::new(1.5, 1.0, 0.0);
        // The normal halfway between the light and the infinite viewer's direction (the
        // camera looks at the origin): N·H = 1 there, full specular.
        let backward = s.camera.eye().normalize();
        let n = ((s.lights[0] - p).normalize() + backward).normalize();
        let infinite = blinn_phong(&s, p, n, Vec3::ONE);
        s.local_viewer = true;
        let local = blinn_phong(&s, p, n, Vec3::ONE);
        let full = 2.0 * LIGHT_SPECULAR * MATERIAL_SPECULAR;
        assert!(
            infinite.color.x - local.color.x > 0.5 * full,
            "{infinite:?} {local:?}"
        );
        assert!(infinite.specular_slope > 100.0, "{infinite:?}");
        // The diffuse part does not depend on the viewer.
        s.lights = [Vec3::new(0.0, 0.0, -5.0); 2];
        let a = blinn_phong(&s, p, Vec3::Z, Vec3::ONE).color;
        s.local_viewer = false;
        assert_eq!(a, blinn_phong(&s, p, Vec3::Z, Vec3::ONE).color);
    }
}
