//! The benchmark's reference: the same frame drawn with bare glow calls and no abstraction.
//!
//! Programs are compiled from the same assembled shader files, every uniform location and
//! value is resolved once up front, and the loop issues only the draw calls. `benches/render.rs`
//! times this against [`crate::render::Renderer::draw`] to price the renderer's structure.

use super::{Gpu, Target};
use crate::render::{geometry, Kind};
use crate::scene::{self, camera::Eye, Scene};
use crate::shader_pp::{self, Loader};
use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;

/// GL objects of the baseline; freed by [`Baseline::destroy`].
pub struct Baseline {
    surface: glow::Program,
    deco: glow::Program,
    /// The decorations with the geometry stage that widens the axes (as the renderer does).
    deco_wide: glow::Program,
    vaos: Vec<glow::VertexArray>,
    buffers: Vec<glow::Buffer>,
    sphere_count: i32,
    deco_model: Option<glow::UniformLocation>,
    deco_mode: Option<glow::UniformLocation>,
    deco_color: Option<glow::UniformLocation>,
    lights: [Vec3; 2],
}

fn compile(gl: &glow::Context, loader: &dyn Loader, kind: Kind) -> Result<glow::Program, String> {
    // SAFETY: object creation on the current context; failures return before use.
    unsafe {
        let program = gl.create_program()?;
        let mut shaders = Vec::new();
        let mut result = Ok(());
        for (stage, file) in kind.stages() {
            let source = match shader_pp::assemble(loader, file, &kind.defines()) {
                Ok(s) => s,
                Err(e) => {
                    result = Err(e.to_string());
                    break;
                }
            };
            let shader = match gl.create_shader(stage_enum(*stage)) {
                Ok(s) => s,
                Err(e) => {
                    result = Err(e);
                    break;
                }
            };
            shaders.push(shader);
            gl.shader_source(shader, &source.source);
            gl.compile_shader(shader);
            if !gl.get_shader_compile_status(shader) {
                result = Err(gl.get_shader_info_log(shader));
                break;
            }
            gl.attach_shader(program, shader);
        }
        if result.is_ok() {
            gl.link_program(program);
            if !gl.get_program_link_status(program) {
                result = Err(gl.get_program_info_log(program));
            }
        }
        // The program keeps what it linked; the shader objects go either way.
        for s in shaders {
            gl.delete_shader(s);
        }
        match result {
            Ok(()) => Ok(program),
            Err(e) => {
                gl.delete_program(program);
                Err(e)
            }
        }
    }
}

fn stage_enum(stage: super::Stage) -> u32 {
    match stage {
        super::Stage::Vertex => glow::VERTEX_SHADER,
        super::Stage::TessControl => glow::TESS_CONTROL_SHADER,
        super::Stage::TessEval => glow::TESS_EVALUATION_SHADER,
        super::Stage::Geometry => glow::GEOMETRY_SHADER,
        super::Stage::Fragment => glow::FRAGMENT_SHADER,
    }
}

unsafe fn upload(
    gl: &glow::Context,
    data: &[f32],
    layout: &[i32],
    indices: Option<&[u32]>,
) -> Result<(glow::VertexArray, Vec<glow::Buffer>), String> {
    let vao = gl.create_vertex_array()?;
    gl.bind_vertex_array(Some(vao));
    let vbo = gl.create_buffer()?;
    gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
    gl.buffer_data_u8_slice(
        glow::ARRAY_BUFFER,
        bytemuck::cast_slice::<f32, u8>(data),
        glow::STATIC_DRAW,
    );
    let stride: i32 = layout.iter().sum();
    let mut offset = 0;
    for (i, size) in layout.iter().enumerate() {
        gl.enable_vertex_attrib_array(i as u32);
        gl.vertex_attrib_pointer_f32(i as u32, *size, glow::FLOAT, false, stride * 4, offset * 4);
        offset += size;
    }
    let mut buffers = vec![vbo];
    if let Some(idx) = indices {
        let ebo = gl.create_buffer()?;
        gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ebo));
        gl.buffer_data_u8_slice(
            glow::ELEMENT_ARRAY_BUFFER,
            bytemuck::cast_slice(idx),
            glow::STATIC_DRAW,
        );
        buffers.push(ebo);
    }
    gl.bind_vertex_array(None);
    Ok((vao, buffers))
}

impl Baseline {
    /// Compiles the shaders and sets every uniform for `scene` once (mono, colour output).
    pub fn new(gpu: &Gpu, loader: &dyn Loader, scene: &Scene) -> Result<Baseline, String> {
        let gl = &*gpu.gl;
        let surface = compile(gl, loader, Kind::Surface)?;
        let deco = compile(gl, loader, Kind::Deco)?;
        let deco_wide = compile(gl, loader, Kind::DecoWide)?;
        let view = scene.view();
        let proj = scene.projection(Eye::Mono);
        let (sv, si) = geometry::sphere(12, 24);
        // SAFETY: uniform and buffer setup on programs and objects created just above.
        unsafe {
            let loc = |p, n: &str| gl.get_uniform_location(p, n);
            gl.use_program(Some(surface));
            let m4 = |p, n: &str, m: Mat4| {
                gl.uniform_matrix_4_f32_slice(loc(p, n).as_ref(), false, &m.to_cols_array())
            };
            m4(surface, "uModel", Mat4::from_scale(Vec3::splat(2.0)));
            m4(surface, "uView", view);
            m4(surface, "uProj", proj);
            gl.uniform_1_f32(loc(surface, "uTessInner").as_ref(), scene.tess_inner as f32);
            gl.uniform_1_f32(loc(surface, "uTessOuter").as_ref(), scene.tess_outer as f32);
            gl.uniform_1_i32(
                loc(surface, "uFunction").as_ref(),
                scene.active_function() as i32,
            );
            gl.uniform_1_f32(loc(surface, "uZScale").as_ref(), scene.z_scale);
            gl.uniform_1_i32(loc(surface, "uDisplace").as_ref(), scene.displace as i32);
            gl.uniform_1_i32(loc(surface, "uOutput").as_ref(), 0);
            let w = if scene.light_positional { 1.0 } else { 0.0 };
            for i in 0..2 {
                let p = Vec4::from((scene.lights[i], w));
                gl.uniform_4_f32(
                    loc(surface, &format!("uLightWorld[{i}]")).as_ref(),
                    p.x,
                    p.y,
                    p.z,
                    p.w,
                );
                for (name, v) in [
                    ("uLightAmbient", scene::LIGHT_AMBIENT),
                    ("uLightDiffuse", scene::LIGHT_DIFFUSE),
                    ("uLightSpecular", scene::LIGHT_SPECULAR),
                ] {
                    gl.uniform_3_f32(loc(surface, &format!("{name}[{i}]")).as_ref(), v, v, v);
                }
            }
            for (name, v) in [
                ("uMatAmbient", scene::MATERIAL_AMBIENT),
                ("uMatDiffuse", scene::MATERIAL_DIFFUSE),
                ("uMatSpecular", scene::MATERIAL_SPECULAR),
            ] {
                gl.uniform_3_f32(loc(surface, name).as_ref(), v, v, v);
            }
            gl.uniform_1_f32(
                loc(surface, "uMatShininess").as_ref(),
                scene::MATERIAL_SHININESS,
            );
            gl.use_program(Some(deco));
            m4(deco, "uView", view);
            m4(deco, "uProj", proj);
            gl.use_program(Some(deco_wide));
            m4(deco_wide, "uView", view);
            m4(deco_wide, "uProj", proj);
            m4(deco_wide, "uModel", Mat4::IDENTITY);
            gl.uniform_1_i32(loc(deco_wide, "uMode").as_ref(), 0);
            let (w, h) = scene.viewport;
            gl.uniform_2_f32(loc(deco_wide, "uViewport").as_ref(), w as f32, h as f32);
            let half = crate::render::AXES_WIDTH / 2.0;
            gl.uniform_1_f32(loc(deco_wide, "uHalfWidth").as_ref(), half);

            let mut vaos = Vec::new();
            let mut buffers = Vec::new();
            for (data, layout, idx) in [
                (geometry::PATCH.to_vec(), &[2][..], None),
                (geometry::box_lines(), &[3, 3][..], None),
                (geometry::axes_lines(), &[3, 3][..], None),
                (sv, &[3, 3][..], Some(&si[..])),
            ] {
                let (vao, b) = upload(gl, &data, layout, idx)?;
                vaos.push(vao);
                buffers.extend(b);
            }
            Ok(Baseline {
                surface,
                deco,
                deco_wide,
                vaos,
                buffers,
                sphere_count: si.len() as i32,
                deco_model: loc(deco, "uModel"),
                deco_mode: loc(deco, "uMode"),
                deco_color: loc(deco, "uColor"),
                lights: scene.lights,
            })
        }
    }

    /// Draws one frame: the surface patch, the box, the axes and the two light spheres.
    pub fn draw(&self, gpu: &Gpu, target: &Target) {
        let gl = &*gpu.gl;
        gpu.bind_target(target);
        // SAFETY: draws with objects owned by this baseline.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.clear_color(0.2, 0.2, 0.2, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.use_program(Some(self.surface));
            gl.enable(glow::CLIP_DISTANCE0);
            gl.enable(glow::CLIP_DISTANCE1);
            gl.bind_vertex_array(Some(self.vaos[0]));
            gl.patch_parameter_i32(glow::PATCH_VERTICES, 4);
            gl.draw_arrays(glow::PATCHES, 0, 4);
            gl.disable(glow::CLIP_DISTANCE0);
            gl.disable(glow::CLIP_DISTANCE1);
            gl.use_program(Some(self.deco));
            gl.uniform_matrix_4_f32_slice(
                self.deco_model.as_ref(),
                false,
                &Mat4::IDENTITY.to_cols_array(),
            );
            gl.uniform_1_i32(self.deco_mode.as_ref(), 0);
            gl.bind_vertex_array(Some(self.vaos[1]));
            gl.draw_arrays(glow::LINES, 0, 24);
            gl.use_program(Some(self.deco_wide));
            gl.bind_vertex_array(Some(self.vaos[2]));
            gl.draw_arrays(glow::LINES, 0, 6);
            gl.use_program(Some(self.deco));
            gl.uniform_1_i32(self.deco_mode.as_ref(), 1);
            gl.uniform_3_f32(self.deco_color.as_ref(), 1.0, 1.0, 0.5);
            gl.bind_vertex_array(Some(self.vaos[3]));
            for light in self.lights {
                let m = Mat4::from_translation(light) * Mat4::from_scale(Vec3::splat(0.1));
                gl.uniform_matrix_4_f32_slice(self.deco_model.as_ref(), false, &m.to_cols_array());
                gl.draw_elements(glow::TRIANGLES, self.sphere_count, glow::UNSIGNED_INT, 0);
            }
        }
    }

    pub fn destroy(self, gpu: &Gpu) {
        let gl = &*gpu.gl;
        // SAFETY: deleting objects owned by this baseline.
        unsafe {
            gl.delete_program(self.surface);
            gl.delete_program(self.deco);
            gl.delete_program(self.deco_wide);
            for v in self.vaos {
                gl.delete_vertex_array(v);
            }
            for b in self.buffers {
                gl.delete_buffer(b);
            }
        }
    }
}
