//! Shader programs: compile assembled sources stage by stage, link, report driver logs mapped
//! back to the user's files, and set uniforms by name (locations are looked up once).

use super::{Context, Gpu};
use crate::shader_pp::{Assembled, Columns, Diagnostic};
use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

/// Programs alive right now (leak checks).
pub static LIVE_PROGRAMS: AtomicUsize = AtomicUsize::new(0);
/// Shader objects alive right now (leak checks). Every shader is deleted before the call
/// that created it returns, on success and failure alike, so this is 0 between builds.
pub static LIVE_SHADERS: AtomicUsize = AtomicUsize::new(0);
/// The highest program or shader name the driver has given relief (bounds [`driver_counts`]).
static HIGHEST_NAME: AtomicU32 = AtomicU32::new(0);

fn shader_created(sh: glow::Shader) {
    LIVE_SHADERS.fetch_add(1, Ordering::Relaxed);
    HIGHEST_NAME.fetch_max(sh.0.get(), Ordering::Relaxed);
}

/// # Safety
/// `sh` is a shader of the current context, detached from every program.
unsafe fn delete_shader(gl: &glow::Context, sh: glow::Shader) {
    LIVE_SHADERS.fetch_sub(1, Ordering::Relaxed);
    gl.delete_shader(sh);
}

/// How many program and shader objects the driver itself says exist among the names it has
/// ever given relief (`glIsProgram`/`glIsShader` over 1..=highest). A check of the
/// [`LIVE_PROGRAMS`] and [`LIVE_SHADERS`] counters that does not trust them; for leak tests.
#[doc(hidden)]
pub fn driver_counts(gpu: &Gpu) -> (usize, usize) {
    let highest = HIGHEST_NAME.load(Ordering::Relaxed);
    let (mut programs, mut shaders) = (0, 0);
    for name in (1..=highest).filter_map(std::num::NonZeroU32::new) {
        // SAFETY: pure queries; any name is a valid argument.
        unsafe {
            programs += gpu.gl.is_program(glow::NativeProgram(name)) as usize;
            shaders += gpu.gl.is_shader(glow::NativeShader(name)) as usize;
        }
    }
    (programs, shaders)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Vertex,
    TessControl,
    TessEval,
    Geometry,
    Fragment,
}

impl Stage {
    fn gl(self) -> u32 {
        match self {
            Stage::Vertex => glow::VERTEX_SHADER,
            Stage::TessControl => glow::TESS_CONTROL_SHADER,
            Stage::TessEval => glow::TESS_EVALUATION_SHADER,
            Stage::Geometry => glow::GEOMETRY_SHADER,
            Stage::Fragment => glow::FRAGMENT_SHADER,
        }
    }
}

/// A failed compile or link, with every message in `file:line:col: error: text` form.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", diagnostics.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("\n"))]
pub struct ProgramError {
    pub diagnostics: Vec<Diagnostic>,
}

/// Finds out once how this driver counts columns, by compiling a shader whose error sits
/// after a run of blanks (Mesa 22 counts such a run as one column).
fn column_style(gl: &glow::Context) -> Columns {
    static STYLE: std::sync::OnceLock<Columns> = std::sync::OnceLock::new();
    *STYLE.get_or_init(|| {
        const PROBE: &str = "#version 410 core\nvoid main() {\n      relief_probe_undeclared;\n}\n";
        // SAFETY: a throwaway shader object, deleted before returning.
        let log = unsafe {
            let Ok(sh) = gl.create_shader(glow::FRAGMENT_SHADER) else {
                return Columns::Exact;
            };
            shader_created(sh);
            gl.shader_source(sh, PROBE);
            gl.compile_shader(sh);
            let log = gl.get_shader_info_log(sh);
            delete_shader(gl, sh);
            log
        };
        // The identifier starts at column 7; a driver that collapses blanks says 2.
        if log.contains("3(2)") {
            Columns::CollapsedBlanks
        } else {
            Columns::Exact
        }
    })
}

/// One stage's source: the assembled text and the file it is named after in messages.
pub struct StageSource<'a> {
    pub stage: Stage,
    pub source: &'a Assembled,
    pub file: &'a str,
}

pub struct Program {
    pub(super) gl: Rc<Context>,
    pub(super) raw: glow::Program,
    locations: RefCell<HashMap<&'static str, Option<glow::UniformLocation>>>,
    /// Locations of uniforms named at run time (script params).
    named: RefCell<HashMap<String, Option<glow::UniformLocation>>>,
    /// The name went to another context of the share group (`gpu::share`): not deleted here.
    pub(super) handed_over: bool,
}

fn error(file: &str, message: String) -> ProgramError {
    ProgramError {
        diagnostics: vec![Diagnostic {
            file: file.to_string(),
            line: None,
            col: None,
            severity: "error".to_string(),
            message,
        }],
    }
}

/// Each diagnostic once, in order: a file that several stages include (surface_common.glsl)
/// fails in each of them with the same message at the same place.
fn distinct(diagnostics: Vec<Diagnostic>) -> Vec<Diagnostic> {
    let mut once: Vec<Diagnostic> = Vec::with_capacity(diagnostics.len());
    for d in diagnostics {
        if !once.contains(&d) {
            once.push(d);
        }
    }
    once
}

impl Program {
    pub fn new(gpu: &Gpu, stages: &[StageSource]) -> Result<Program, ProgramError> {
        let gl = gpu.gl.clone();
        let first = stages.first().map_or("<program>", |s| s.file);
        // SAFETY: object creation and queries on the current context; every object created
        // here is deleted on every path out.
        unsafe {
            let program = gl.create_program().map_err(|e| error(first, e))?;
            HIGHEST_NAME.fetch_max(program.0.get(), Ordering::Relaxed);
            let mut shaders = Vec::new();
            let mut diagnostics = Vec::new();
            for s in stages {
                let shader = match gl.create_shader(s.stage.gl()) {
                    Ok(sh) => {
                        shader_created(sh);
                        sh
                    }
                    Err(e) => {
                        diagnostics.push(error(s.file, e).diagnostics.remove(0));
                        continue;
                    }
                };
                gl.shader_source(shader, &s.source.source);
                gl.compile_shader(shader);
                if !gl.get_shader_compile_status(shader) {
                    let log = gl.get_shader_info_log(shader);
                    let mut d = s.source.diagnostics(&log, s.file, column_style(&gl));
                    if d.is_empty() {
                        d = error(s.file, "compile failed with an empty log".into()).diagnostics;
                    }
                    diagnostics.extend(d);
                }
                gl.attach_shader(program, shader);
                shaders.push(shader);
            }
            if diagnostics.is_empty() {
                gl.link_program(program);
                if !gl.get_program_link_status(program) {
                    let log = gl.get_program_info_log(program);
                    diagnostics = log
                        .lines()
                        .filter(|l| !l.trim().is_empty())
                        .map(|l| {
                            error(first, format!("link: {}", l.trim()))
                                .diagnostics
                                .remove(0)
                        })
                        .collect();
                    if diagnostics.is_empty() {
                        diagnostics =
                            error(first, "link failed with an empty log".into()).diagnostics;
                    }
                }
            }
            for sh in shaders {
                gl.detach_shader(program, sh);
                delete_shader(&gl, sh);
            }
            if !diagnostics.is_empty() {
                gl.delete_program(program);
                return Err(ProgramError {
                    diagnostics: distinct(diagnostics),
                });
            }
            Ok(Program::wrap(gpu, program))
        }
    }

    /// Owns `raw`, a program of `gpu`'s context (or its share group) from now on.
    pub(super) fn wrap(gpu: &Gpu, raw: glow::Program) -> Program {
        LIVE_PROGRAMS.fetch_add(1, Ordering::Relaxed);
        Program {
            gl: gpu.gl.clone(),
            raw,
            locations: RefCell::new(HashMap::new()),
            named: RefCell::new(HashMap::new()),
            handed_over: false,
        }
    }

    pub fn bind(&self) {
        // SAFETY: binding a program we own.
        unsafe { self.gl.use_program(Some(self.raw)) }
    }

    fn location(&self, name: &'static str) -> Option<glow::UniformLocation> {
        *self
            .locations
            .borrow_mut()
            .entry(name)
            // SAFETY: a query on a program we own.
            .or_insert_with(|| unsafe { self.gl.get_uniform_location(self.raw, name) })
    }

    // The setters below assume the program is bound (the renderer binds before setting).
    // SAFETY for all: uniform calls with a location of this program, or none (a no-op when
    // the uniform was optimised away).

    pub fn set_mat4(&self, name: &'static str, m: &Mat4) {
        let loc = self.location(name);
        unsafe {
            self.gl
                .uniform_matrix_4_f32_slice(loc.as_ref(), false, &m.to_cols_array())
        }
    }

    pub fn set_f32(&self, name: &'static str, v: f32) {
        let loc = self.location(name);
        unsafe { self.gl.uniform_1_f32(loc.as_ref(), v) }
    }

    /// A float uniform whose name is only known at run time.
    pub fn set_f32_named(&self, name: &str, v: f32) {
        let mut named = self.named.borrow_mut();
        let loc = match named.get(name) {
            Some(loc) => *loc,
            None => {
                let loc = unsafe { self.gl.get_uniform_location(self.raw, name) };
                named.insert(name.to_string(), loc);
                loc
            }
        };
        unsafe { self.gl.uniform_1_f32(loc.as_ref(), v) }
    }

    pub fn set_i32(&self, name: &'static str, v: i32) {
        let loc = self.location(name);
        unsafe { self.gl.uniform_1_i32(loc.as_ref(), v) }
    }

    pub fn set_bool(&self, name: &'static str, v: bool) {
        self.set_i32(name, v as i32)
    }

    pub fn set_vec2(&self, name: &'static str, x: f32, y: f32) {
        let loc = self.location(name);
        unsafe { self.gl.uniform_2_f32(loc.as_ref(), x, y) }
    }

    pub fn set_vec3(&self, name: &'static str, v: Vec3) {
        let loc = self.location(name);
        unsafe { self.gl.uniform_3_f32(loc.as_ref(), v.x, v.y, v.z) }
    }

    pub fn set_vec4(&self, name: &'static str, v: Vec4) {
        let loc = self.location(name);
        unsafe { self.gl.uniform_4_f32(loc.as_ref(), v.x, v.y, v.z, v.w) }
    }
}

impl Drop for Program {
    fn drop(&mut self) {
        LIVE_PROGRAMS.fetch_sub(1, Ordering::Relaxed);
        if self.handed_over {
            return;
        }
        // SAFETY: deleting our own program; the owner keeps the context current until then.
        unsafe { self.gl.delete_program(self.raw) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_of_an_included_file_is_kept_once_per_program() {
        let at = |line: u32, message: &str| Diagnostic {
            file: "shaders/surface_common.glsl".into(),
            line: Some(line),
            col: Some(1),
            severity: "error".into(),
            message: message.into(),
        };
        let (a, b) = (at(40, "syntax error"), at(40, "another message"));
        let repeated = vec![
            a.clone(),
            b.clone(),
            a.clone(),
            at(41, "syntax error"),
            b.clone(),
        ];
        assert_eq!(distinct(repeated), vec![a, b, at(41, "syntax error")]);
    }
}
