//! The surface pass: the tessellated square's program, its uniforms and the patch draw.

use super::{Kind, Output, Renderer};
use crate::gpu::texture::Texture;
use crate::gpu::{Gpu, Mesh, Program};
use crate::scene::camera::{self, Eye};
use crate::scene::{self, tess, Scene, View};
use glam::{Mat4, Vec3, Vec4};

/// Where one eye draws: its matrices, its viewport and the whole target, in device pixels.
pub(super) struct EyeFrame {
    pub view: Mat4,
    pub proj: Mat4,
    pub viewport: (u32, u32),
    pub target: (u32, u32),
}

/// What the surface pass samples and draws besides its program.
pub(super) struct SurfaceInputs<'a> {
    pub patch: &'a Mesh,
    pub displace_map: Option<&'a Texture>,
    pub color_map: Option<&'a Texture>,
    /// Bound to the units the frame does not sample.
    pub placeholder: &'a Texture,
}

impl Renderer {
    pub(super) fn draw_surface(
        &self,
        gpu: &Gpu,
        scene: &Scene,
        eye: &EyeFrame,
        output: Output,
        fixed: Option<&Program>,
    ) {
        let heat = output == Output::Color && scene.view == View::Heat;
        let kind = match output {
            Output::Color if heat => Kind::SurfaceHeat,
            Output::Color => Kind::Surface,
            _ => Kind::SurfaceAov,
        };
        // A program whose link failed (logged once) draws nothing.
        let Some(p) = fixed.or_else(|| self.programs[kind as usize].program.get().ok()) else {
            return;
        };
        let inputs = SurfaceInputs {
            patch: &self.patch,
            displace_map: self.texture(scene.displace_texture),
            color_map: self.texture(scene.color_texture),
            placeholder: &self.placeholder,
        };
        draw_surface(gpu, p, scene, eye, output, &inputs);
    }
}

/// The surface pass with program `p` (a colour, numeric-output or heat surface program).
pub(super) fn draw_surface(
    gpu: &Gpu,
    p: &Program,
    scene: &Scene,
    eye: &EyeFrame,
    output: Output,
    inputs: &SurfaceInputs,
) {
    let (view, proj) = (eye.view, eye.proj);
    let heat = output == Output::Color && scene.view == View::Heat;
    p.bind();
    set_tessellation(p, scene, eye);
    if heat {
        set_heat(p, scene, eye);
    }
    p.set_mat4("uModel", &Mat4::from_scale(Vec3::splat(2.0)));
    p.set_mat4("uView", &view);
    p.set_mat4("uProj", &proj);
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
    set_maps(p, inputs);
    p.set_bool("uLocalViewer", scene.local_viewer);
    p.set_i32("uOutput", output_index(output));
    set_lighting(p, scene, view);
    gpu.clip_planes(true);
    gpu.wireframe(scene.wireframe);
    inputs.patch.draw_instanced(scene.patches * scene.patches);
    gpu.wireframe(false);
    gpu.clip_planes(false);
}

/// The heat view's uniforms: the viewport its edge lengths are measured in, the range and
/// the colour stops of its scale.
fn set_heat(p: &Program, scene: &Scene, eye: &EyeFrame) {
    let (lw, lh) = scene.logical_size(eye.viewport.0, eye.viewport.1);
    p.set_vec2("uViewport", lw, lh);
    let (lo, hi) = tess::HEAT_RANGE_LOG2;
    p.set_vec2("uHeatRange", lo, hi);
    const STOPS: [&str; 5] = [
        "uHeatStops[0]",
        "uHeatStops[1]",
        "uHeatStops[2]",
        "uHeatStops[3]",
        "uHeatStops[4]",
    ];
    for (name, c) in STOPS.iter().zip(tess::HEAT_STOPS) {
        p.set_vec3(name, Vec3::from(c));
    }
}

/// The displacement and colour maps on units 0 and 1.
fn set_maps(p: &Program, inputs: &SurfaceInputs) {
    p.set_i32("uDisplaceMap", 0);
    p.set_i32("uColorMap", 1);
    // A unit the frame does not use gets the cheap placeholder, never the texture of an
    // earlier frame: the shaders sample both units whatever the flags say.
    let displace_map = inputs.displace_map;
    displace_map.unwrap_or(inputs.placeholder).bind(0);
    p.set_bool("uUseDisplaceMap", displace_map.is_some());
    let color_map = inputs.color_map;
    color_map.unwrap_or(inputs.placeholder).bind(1);
    p.set_bool("uUseColorMap", color_map.is_some());
}

/// `uOutput`: which of the outputs the fragment stage writes.
fn output_index(output: Output) -> i32 {
    match output {
        Output::Color => 0,
        Output::Position => 1,
        Output::Normal => 2,
        Output::SurfacePosition => 3,
        Output::SurfaceNormal => 4,
        Output::TexCoord => 5,
    }
}

/// The two lights and the material.
fn set_lighting(p: &Program, scene: &Scene, view: Mat4) {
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
    p.set_vec3("uGlobalAmbient", Vec3::splat(scene::GLOBAL_AMBIENT));
    p.set_vec3("uMatAmbient", Vec3::splat(scene::MATERIAL_AMBIENT));
    p.set_vec3("uMatDiffuse", Vec3::splat(scene::MATERIAL_DIFFUSE));
    p.set_vec3("uMatSpecular", Vec3::splat(scene::MATERIAL_SPECULAR));
    p.set_f32("uMatShininess", scene::MATERIAL_SHININESS);
}

/// The levels' uniforms (surface.vert, surface.tesc): the patch grid, and fixed, adaptive
/// or deviation levels (surface.tesc reads uTessMode as the TessMode's index). Adaptive
/// and deviation levels come from the centre eye over the whole target, so both stereo
/// eyes draw the same triangles.
fn set_tessellation(p: &Program, scene: &Scene, eye: &EyeFrame) {
    p.set_i32("uPatches", scene.patches.max(1) as i32);
    p.set_f32("uTessInner", scene.tess_inner as f32);
    p.set_f32("uTessOuter", scene.tess_outer as f32);
    p.set_i32("uTessMode", scene.tess_mode as i32);
    p.set_f32("uTessPixels", scene.tess_pixels);
    p.set_f32("uTessDeviation", scene.tess_deviation);
    let (lw, lh) = scene.logical_size(eye.target.0, eye.target.1);
    let centre = camera::projection(lw, lh, Eye::Mono) * eye.view;
    p.set_mat4("uLevelViewProj", &centre);
    p.set_vec2("uLevelViewport", lw, lh);
}
