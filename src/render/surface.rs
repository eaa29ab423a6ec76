//! The surface pass: the tessellated square's program, its uniforms and the patch draw.

use super::{Kind, Output, Renderer};
use crate::gpu::{Gpu, Program};
use crate::scene::{self, Scene};
use glam::{Mat4, Vec3, Vec4};

impl Renderer {
    pub(super) fn draw_surface(
        &self,
        gpu: &Gpu,
        scene: &Scene,
        view: Mat4,
        proj: Mat4,
        output: Output,
        fixed: Option<&Program>,
    ) {
        let kind = if output == Output::Color {
            Kind::Surface
        } else {
            Kind::SurfaceAov
        };
        let p = fixed.unwrap_or(&self.programs[kind as usize].program);
        p.bind();
        p.set_mat4("uModel", &Mat4::from_scale(Vec3::splat(2.0)));
        p.set_mat4("uView", &view);
        p.set_mat4("uProj", &proj);
        p.set_f32("uTessInner", scene.tess_inner as f32);
        p.set_f32("uTessOuter", scene.tess_outer as f32);
        p.set_i32("uFunction", scene.active_function() as i32);
        p.set_f32("uZScale", scene.z_scale);
        p.set_f32(crate::uniforms::TIME, scene.time as f32);
        for param in &scene.params {
            p.set_f32_named(
                &crate::uniforms::param_uniform(&param.name),
                param.value as f32,
            );
        }
        p.set_bool("uDisplace", scene.displace);
        p.set_bool("uShowNormals", scene.show_normals);
        p.set_i32("uDisplaceMap", 0);
        p.set_i32("uColorMap", 1);
        // A unit the frame does not use gets the cheap placeholder, never the texture of an
        // earlier frame: the shaders sample both units whatever the flags say.
        let displace_map = self.texture(scene.displace_texture);
        displace_map.unwrap_or(&self.placeholder).bind(0);
        p.set_bool("uUseDisplaceMap", displace_map.is_some());
        let color_map = self.texture(scene.color_texture);
        color_map.unwrap_or(&self.placeholder).bind(1);
        p.set_bool("uUseColorMap", color_map.is_some());
        p.set_bool("uLocalViewer", scene.local_viewer);
        p.set_i32(
            "uOutput",
            match output {
                Output::Color => 0,
                Output::Position => 1,
                Output::Normal => 2,
                Output::SurfacePosition => 3,
                Output::SurfaceNormal => 4,
            },
        );
        let w = if scene.light_positional { 1.0 } else { 0.0 };
        // World space: lighting.glsl takes them to eye space with uView. uLightPosition is
        // the eye-space form that shaders written by an older `relief init` read.
        const WORLD: [&str; 2] = ["uLightWorld[0]", "uLightWorld[1]"];
        const POSITION: [&str; 2] = ["uLightPosition[0]", "uLightPosition[1]"];
        const AMBIENT: [&str; 2] = ["uLightAmbient[0]", "uLightAmbient[1]"];
        const DIFFUSE: [&str; 2] = ["uLightDiffuse[0]", "uLightDiffuse[1]"];
        const SPECULAR: [&str; 2] = ["uLightSpecular[0]", "uLightSpecular[1]"];
        for i in 0..2 {
            let light = Vec4::from((scene.lights[i], w));
            p.set_vec4(WORLD[i], light);
            p.set_vec4(POSITION[i], view * light);
            p.set_vec3(AMBIENT[i], Vec3::splat(scene::LIGHT_AMBIENT));
            p.set_vec3(DIFFUSE[i], Vec3::splat(scene::LIGHT_DIFFUSE));
            p.set_vec3(SPECULAR[i], Vec3::splat(scene::LIGHT_SPECULAR));
        }
        p.set_vec3("uGlobalAmbient", Vec3::ZERO);
        p.set_vec3("uMatAmbient", Vec3::splat(scene::MATERIAL_AMBIENT));
        p.set_vec3("uMatDiffuse", Vec3::splat(scene::MATERIAL_DIFFUSE));
        p.set_vec3("uMatSpecular", Vec3::splat(scene::MATERIAL_SPECULAR));
        p.set_f32("uMatShininess", scene::MATERIAL_SHININESS);
        gpu.clip_planes(true);
        gpu.wireframe(scene.wireframe);
        self.patch.draw();
        gpu.wireframe(false);
        gpu.clip_planes(false);
    }
}
