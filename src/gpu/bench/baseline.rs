//! The benchmark's reference: the renderer's frame drawn with bare glow calls and no
//! abstraction. Built only with the `bench` feature (`cargo bench --bench render --features
//! bench`); benches/baseline/ prepares what it draws from the scene, the same assembled shader
//! files and the renderer's geometry, so this module needs nothing above the GL layer.
//!
//! Every uniform is set once up front and the loop issues only the draw calls.
//! `benches/render.rs` times this against `Renderer::draw` to price the renderer's structure.

use super::BenchError;
use crate::gpu::{Gpu, Mesh, Primitive, Stage, Target};
use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;

/// The baseline's three programs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    Surface,
    Deco,
    /// The decorations with the geometry stage that widens the axes (as the renderer does).
    DecoWide,
}

/// A uniform value, set once.
#[derive(Clone, Copy, Debug)]
pub enum Uniform {
    F32(f32),
    I32(i32),
    Vec2(f32, f32),
    Vec3(Vec3),
    Vec4(Vec4),
    Mat4(Mat4),
}

/// Vertex data: interleaved floats, the size of each attribute, and indices if any.
#[derive(Clone)]
pub struct Geometry {
    pub data: Vec<f32>,
    pub layout: Vec<i32>,
    pub indices: Option<Vec<u32>>,
}

/// Everything the baseline draws, as plain data.
#[derive(Clone)]
pub struct Setup {
    /// Each program's (stage, assembled GLSL).
    pub surface: Vec<(Stage, String)>,
    pub deco: Vec<(Stage, String)>,
    pub deco_wide: Vec<(Stage, String)>,
    /// Set once, in order.
    pub uniforms: Vec<(Pass, String, Uniform)>,
    /// The surface's patch (2 floats a vertex), drawn as one patch of 4 vertices.
    pub patch: Geometry,
    /// The box's and the axes' lines (position and colour).
    pub box_lines: Geometry,
    pub axes: Geometry,
    /// The light sphere (indexed triangles), drawn once per light.
    pub sphere: Geometry,
    pub lights: [Vec3; 2],
}

/// GL objects of the baseline; its programs are freed by [`Baseline::destroy`], its meshes
/// (uploaded as the renderer's are, `gpu::Mesh`) when it drops.
pub struct Baseline {
    surface: glow::Program,
    deco: glow::Program,
    deco_wide: glow::Program,
    /// The patch, the box, the axes and the light sphere.
    meshes: [Mesh; 4],
    deco_model: Option<glow::UniformLocation>,
    deco_mode: Option<glow::UniformLocation>,
    deco_color: Option<glow::UniformLocation>,
    lights: [Vec3; 2],
}

pub(super) fn compile(
    gl: &glow::Context,
    stages: &[(Stage, String)],
) -> Result<glow::Program, BenchError> {
    // SAFETY: object creation on the current context; failures return before use.
    unsafe {
        let program = gl.create_program().map_err(BenchError::Program)?;
        let mut shaders = Vec::new();
        let mut result = Ok(());
        for (stage, source) in stages {
            let shader = match gl.create_shader(stage_enum(*stage)) {
                Ok(s) => s,
                Err(e) => {
                    result = Err(e);
                    break;
                }
            };
            shaders.push(shader);
            gl.shader_source(shader, source);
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
                Err(BenchError::Program(e))
            }
        }
    }
}

fn stage_enum(stage: Stage) -> u32 {
    match stage {
        Stage::Vertex => glow::VERTEX_SHADER,
        Stage::TessControl => glow::TESS_CONTROL_SHADER,
        Stage::TessEval => glow::TESS_EVALUATION_SHADER,
        Stage::Geometry => glow::GEOMETRY_SHADER,
        Stage::Fragment => glow::FRAGMENT_SHADER,
    }
}

/// Sets one uniform of `program` (made current).
///
/// # Safety
/// `program` is a linked program of `gl`'s context.
unsafe fn set_uniform(gl: &glow::Context, program: glow::Program, name: &str, value: Uniform) {
    gl.use_program(Some(program));
    let loc = gl.get_uniform_location(program, name);
    let loc = loc.as_ref();
    match value {
        Uniform::F32(v) => gl.uniform_1_f32(loc, v),
        Uniform::I32(v) => gl.uniform_1_i32(loc, v),
        Uniform::Vec2(x, y) => gl.uniform_2_f32(loc, x, y),
        Uniform::Vec3(v) => gl.uniform_3_f32(loc, v.x, v.y, v.z),
        Uniform::Vec4(v) => gl.uniform_4_f32(loc, v.x, v.y, v.z, v.w),
        Uniform::Mat4(m) => gl.uniform_matrix_4_f32_slice(loc, false, &m.to_cols_array()),
    }
}

impl Baseline {
    /// Compiles the programs, sets every uniform once and uploads the geometry.
    pub fn new(gpu: &Gpu, setup: &Setup) -> Result<Baseline, BenchError> {
        let gl = &*gpu.gl;
        let surface = compile(gl, &setup.surface)?;
        let deco = compile(gl, &setup.deco)?;
        let deco_wide = compile(gl, &setup.deco_wide)?;
        // SAFETY: uniform and buffer setup on programs and objects created just above.
        unsafe {
            for (pass, name, value) in &setup.uniforms {
                let program = match pass {
                    Pass::Surface => surface,
                    Pass::Deco => deco,
                    Pass::DecoWide => deco_wide,
                };
                set_uniform(gl, program, name, *value);
            }
            let mesh = |primitive, g: &Geometry| {
                Mesh::new(gpu, primitive, &g.data, &g.layout, g.indices.as_deref())
            };
            let meshes = [
                mesh(Primitive::Patches4, &setup.patch)?,
                mesh(Primitive::Lines, &setup.box_lines)?,
                mesh(Primitive::Lines, &setup.axes)?,
                mesh(Primitive::Triangles, &setup.sphere)?,
            ];
            Ok(Baseline {
                surface,
                deco,
                deco_wide,
                meshes,
                deco_model: gl.get_uniform_location(deco, "uModel"),
                deco_mode: gl.get_uniform_location(deco, "uMode"),
                deco_color: gl.get_uniform_location(deco, "uColor"),
                lights: setup.lights,
            })
        }
    }

    /// Replaces the surface program with one compiled from `setup.surface` and sets its
    /// uniforms again: what a save of a surface shader costs a bare program (the floor that
    /// `cargo bench --bench reload` sets relief's reload against).
    pub fn rebuild_surface(&mut self, gpu: &Gpu, setup: &Setup) -> Result<(), BenchError> {
        let gl = &*gpu.gl;
        let surface = compile(gl, &setup.surface)?;
        // SAFETY: the old program is this baseline's own; the new one was linked just above.
        unsafe {
            gl.delete_program(self.surface);
            for (pass, name, value) in &setup.uniforms {
                if *pass == Pass::Surface {
                    set_uniform(gl, surface, name, *value);
                }
            }
        }
        self.surface = surface;
        Ok(())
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
            self.meshes[0].draw();
            gl.disable(glow::CLIP_DISTANCE0);
            gl.disable(glow::CLIP_DISTANCE1);
            gl.use_program(Some(self.deco));
            gl.uniform_matrix_4_f32_slice(
                self.deco_model.as_ref(),
                false,
                &Mat4::IDENTITY.to_cols_array(),
            );
            gl.uniform_1_i32(self.deco_mode.as_ref(), 0);
            self.meshes[1].draw();
            gl.use_program(Some(self.deco_wide));
            self.meshes[2].draw();
            gl.use_program(Some(self.deco));
            gl.uniform_1_i32(self.deco_mode.as_ref(), 1);
            gl.uniform_3_f32(self.deco_color.as_ref(), 1.0, 1.0, 0.5);
            for light in self.lights {
                let m = Mat4::from_translation(light) * Mat4::from_scale(Vec3::splat(0.1));
                gl.uniform_matrix_4_f32_slice(self.deco_model.as_ref(), false, &m.to_cols_array());
                self.meshes[3].draw();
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
        }
    }
}
