//! What the bare-GL baseline draws, prepared as the renderer would: the same assembled shader
//! files, the scene's uniforms and the renderer's geometry. The GL calls themselves are in
//! `relief::gpu::bench::baseline` (all unsafe GL stays in src/gpu).

use glam::{Mat4, Vec3, Vec4};
use relief::gpu::bench::baseline::{Geometry, Pass, Setup, Uniform};
use relief::gpu::Stage;
use relief::render::{geometry, Kind, AXES_WIDTH};
use relief::scene::{self, camera::Eye, Scene};
use relief::shader_pp::{self, Loader};

fn sources(loader: &dyn Loader, kind: Kind) -> Result<Vec<(Stage, String)>, String> {
    kind.stages()
        .iter()
        .map(|(stage, file)| {
            shader_pp::assemble(loader, file, &kind.defines())
                .map(|a| (*stage, a.source))
                .map_err(|e| e.to_string())
        })
        .collect()
}

/// The default scene's frame in mono, colour output.
pub fn setup(loader: &dyn Loader, scene: &Scene) -> Result<Setup, String> {
    let view = scene.view();
    let proj = scene.projection(Eye::Mono);
    let mut uniforms = Vec::new();
    let mut set = |pass, name: &str, value| uniforms.push((pass, name.to_string(), value));
    use Pass::{Deco, DecoWide, Surface};
    set(
        Surface,
        "uModel",
        Uniform::Mat4(Mat4::from_scale(Vec3::splat(2.0))),
    );
    set(Surface, "uView", Uniform::Mat4(view));
    set(Surface, "uProj", Uniform::Mat4(proj));
    set(Surface, "uTessInner", Uniform::F32(scene.tess_inner as f32));
    set(Surface, "uTessOuter", Uniform::F32(scene.tess_outer as f32));
    // One patch at the fixed levels (scene::TessMode::Fixed is 0), as the default scene has.
    set(Surface, "uPatches", Uniform::I32(scene.patches as i32));
    set(Surface, "uTessMode", Uniform::I32(scene.tess_mode as i32));
    set(
        Surface,
        "uFunction",
        Uniform::I32(scene.active_function() as i32),
    );
    set(Surface, "uZScale", Uniform::F32(scene.z_scale));
    set(Surface, "uDisplace", Uniform::I32(scene.displace as i32));
    set(Surface, "uOutput", Uniform::I32(0));
    let w = if scene.light_positional { 1.0 } else { 0.0 };
    for i in 0..2 {
        let p = Vec4::from((scene.lights[i], w));
        set(Surface, &format!("uLightWorld[{i}]"), Uniform::Vec4(p));
        for (name, v) in [
            ("uLightAmbient", scene::LIGHT_AMBIENT),
            ("uLightDiffuse", scene::LIGHT_DIFFUSE),
            ("uLightSpecular", scene::LIGHT_SPECULAR),
        ] {
            set(
                Surface,
                &format!("{name}[{i}]"),
                Uniform::Vec3(Vec3::splat(v)),
            );
        }
    }
    for (name, v) in [
        ("uMatAmbient", scene::MATERIAL_AMBIENT),
        ("uMatDiffuse", scene::MATERIAL_DIFFUSE),
        ("uMatSpecular", scene::MATERIAL_SPECULAR),
    ] {
        set(Surface, name, Uniform::Vec3(Vec3::splat(v)));
    }
    set(
        Surface,
        "uMatShininess",
        Uniform::F32(scene::MATERIAL_SHININESS),
    );
    set(Deco, "uView", Uniform::Mat4(view));
    set(Deco, "uProj", Uniform::Mat4(proj));
    set(DecoWide, "uView", Uniform::Mat4(view));
    set(DecoWide, "uProj", Uniform::Mat4(proj));
    set(DecoWide, "uModel", Uniform::Mat4(Mat4::IDENTITY));
    set(DecoWide, "uMode", Uniform::I32(0));
    let (vw, vh) = scene.viewport;
    set(DecoWide, "uViewport", Uniform::Vec2(vw as f32, vh as f32));
    set(DecoWide, "uHalfWidth", Uniform::F32(AXES_WIDTH / 2.0));
    let lines = |data| Geometry {
        data,
        layout: vec![3, 3],
        indices: None,
    };
    let (sv, si) = geometry::sphere(12, 24);
    Ok(Setup {
        surface: sources(loader, Kind::Surface)?,
        deco: sources(loader, Kind::Deco)?,
        deco_wide: sources(loader, Kind::DecoWide)?,
        uniforms,
        patch: Geometry {
            data: geometry::PATCH.to_vec(),
            layout: vec![2],
            indices: None,
        },
        box_lines: lines(geometry::box_lines()),
        axes: lines(geometry::axes_lines()),
        sphere: Geometry {
            data: sv,
            layout: vec![3, 3],
            indices: Some(si),
        },
        lights: scene.lights,
    })
}
