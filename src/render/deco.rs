//! The decoration pass: the box, the axes (wide lines), the light spheres and rays.

use super::{Kind, Renderer, AXES_WIDTH};
use crate::scene::Scene;
use glam::{Mat4, Vec3};

impl Renderer {
    /// The box, the axes, the light spheres and rays; `viewport` is the eye's size in pixels.
    pub(super) fn draw_decorations(
        &self,
        scene: &Scene,
        view: Mat4,
        proj: Mat4,
        viewport: (u32, u32),
    ) {
        // A program whose link failed (logged once) draws nothing.
        let Ok(d) = self.programs[Kind::Deco as usize].program.get() else {
            return;
        };
        if !scene.decorations {
            return;
        }
        d.bind();
        d.set_mat4("uView", &view);
        d.set_mat4("uProj", &proj);
        d.set_mat4("uModel", &Mat4::IDENTITY);
        d.set_i32("uMode", 0);
        self.cube.draw();
        let wide = self.programs[Kind::DecoWide as usize].program.get();
        if let (true, Ok(wide)) = (scene.axes, wide) {
            // Wider than the 1-px lines every core context has: the geometry stage widens them.
            wide.bind();
            wide.set_mat4("uView", &view);
            wide.set_mat4("uProj", &proj);
            wide.set_mat4("uModel", &Mat4::IDENTITY);
            wide.set_i32("uMode", 0);
            wide.set_vec2("uViewport", viewport.0 as f32, viewport.1 as f32);
            wide.set_f32("uHalfWidth", AXES_WIDTH * scene.scale / 2.0);
            self.axes.draw();
            d.bind();
        }
        for light in scene.lights {
            d.set_i32("uMode", 1);
            d.set_vec3("uColor", Vec3::new(1.0, 1.0, 0.5));
            let model = Mat4::from_translation(light) * Mat4::from_scale(Vec3::splat(0.1));
            d.set_mat4("uModel", &model);
            self.sphere.draw();
            if !scene.light_positional {
                d.set_i32("uMode", 2);
                d.set_vec3("uColor", Vec3::new(1.0, 1.0, 0.0));
                d.set_mat4("uModel", &Mat4::from_scale(2.0 * light));
                self.ray.draw();
            }
        }
    }
}
