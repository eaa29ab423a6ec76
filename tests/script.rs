//! Differential test of the Rhai → GLSL translator: every surface of a corpus is evaluated
//! on the GPU (a fragment shader over a 64×64 grid of [-2, 2]², float32) and on the CPU by
//! the Rhai interpreter; they must agree within 1e-4·max(1, |z|) at every pixel.

use relief::gpu::headless::Headless;
use relief::gpu::program::StageSource;
use relief::gpu::{Framebuffer, Mesh, PixelFormat, Primitive, Program, Stage, Target};
use relief::script::Script;
use relief::shader_pp::{self, Loader, PpError};
use std::collections::HashMap;

const N: u32 = 64;

struct Files(HashMap<&'static str, String>);

impl Loader for Files {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        self.0
            .get(name)
            .map(|t| (t.clone(), format!("<test>/{name}")))
            .ok_or_else(|| PpError::Read {
                file: name.into(),
                reason: "missing".into(),
            })
    }
}

const VERT: &str = "#version 410 core\nlayout(location = 0) in vec2 aPosition;\nvoid main() { gl_Position = vec4(aPosition, 0.0, 1.0); }\n";

fn frag(call: &str) -> String {
    format!(
        "#version 410 core\nuniform float uTime;\n#include \"gen.glsl\"\nout vec4 o;\nvoid main() {{\n    vec2 p = gl_FragCoord.xy / {N}.0 * 4.0 - 2.0;\n    o = vec4(p, {call}(p.x, p.y), 1.0);\n}}\n"
    )
}

/// Evaluates surface `index` of `script` over the grid on the GPU; returns (x, y, z) texels.
fn gpu_eval(h: &Headless, script: &Script, index: usize) -> Vec<[f32; 3]> {
    let files = Files(HashMap::from([
        ("eval.vert", VERT.to_string()),
        ("eval.frag", frag(&script.surfaces[index].glsl)),
        ("gen.glsl", script.glsl.clone()),
    ]));
    let vs = shader_pp::assemble(&files, "eval.vert", &[]).unwrap();
    let fs = shader_pp::assemble(&files, "eval.frag", &[]).unwrap();
    let program = Program::new(
        &h.gpu,
        &[
            StageSource {
                stage: Stage::Vertex,
                source: &vs,
                file: "eval.vert",
            },
            StageSource {
                stage: Stage::Fragment,
                source: &fs,
                file: "eval.frag",
            },
        ],
    )
    .unwrap_or_else(|e| panic!("generated GLSL does not compile:\n{e}\n{}", script.glsl));
    let quad = Mesh::new(
        &h.gpu,
        Primitive::Triangles,
        &[-1., -1., 3., -1., -1., 3.],
        &[2],
        None,
    )
    .unwrap();
    let fb = Framebuffer::new(&h.gpu, N, N, PixelFormat::Rgba32F).unwrap();
    h.gpu.bind_target(&Target::Offscreen(&fb));
    h.gpu.clear([0.0; 4]);
    program.bind();
    program.set_f32("uTime", 0.0);
    quad.draw();
    fb.read_rgba32f()
        .pixels()
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

const CORPUS: &str = include_str!("scripts/corpus.rhai");

#[test]
fn gpu_and_cpu_agree_on_every_surface() {
    let h = Headless::new().unwrap_or_else(|e| panic!("no headless GL: {e}"));
    for (file, source) in [
        (
            "scripts/surfaces.rhai",
            include_str!("../scripts/surfaces.rhai"),
        ),
        ("tests/scripts/corpus.rhai", CORPUS),
    ] {
        let script = Script::load(file, source).unwrap_or_else(|e| panic!("{e}"));
        for (i, s) in script.surfaces.iter().enumerate() {
            let texels = gpu_eval(&h, &script, i);
            let mut worst = 0f64;
            for t in &texels {
                let cpu = script.eval(i, t[0] as f64, t[1] as f64).unwrap();
                let gpu = t[2] as f64;
                let tol = 1e-4 * cpu.abs().max(1.0);
                assert!(
                    (gpu - cpu).abs() <= tol,
                    "{file} surface {:?} at ({}, {}): GPU {gpu} vs CPU {cpu}",
                    s.name,
                    t[0],
                    t[1]
                );
                worst = worst.max((gpu - cpu).abs());
            }
            assert_eq!(texels.len(), (N * N) as usize);
            eprintln!("{:<20} worst |gpu - cpu| = {worst:.2e}", s.name);
        }
    }
}
