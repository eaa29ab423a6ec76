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
    for p in &script.params {
        program.set_f32_named(&relief::uniforms::param_uniform(&p.name), p.default as f32);
    }
    quad.draw();
    fb.read_rgba32f()
        .pixels()
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

const CORPUS: &str = include_str!("../scripts/corpus.rhai");

#[test]
fn gpu_and_cpu_agree_on_every_surface() {
    let h = Headless::new().unwrap_or_else(|e| panic!("no headless GL: {e}"));
    for (file, source) in [
        (
            "scripts/surfaces.rhai",
            include_str!("../../scripts/surfaces.rhai"),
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

/// A small deterministic generator of random, well-conditioned Rhai expressions of (x, y)
/// (a property test without a framework: fixed seed, so CI sees the same cases every run).
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn pick(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    fn number(&mut self) -> String {
        match self.pick(3) {
            0 => format!("{}", self.pick(5)),
            1 => format!("{:.2}", self.pick(400) as f64 / 100.0 - 2.0),
            _ => format!("{:.1}", self.pick(30) as f64 / 10.0),
        }
    }

    fn expr(&mut self, depth: u32) -> String {
        if depth == 0 || self.pick(4) == 0 {
            return match self.pick(4) {
                0 => "x".into(),
                1 => "y".into(),
                2 => self.number(),
                _ => "PI".into(),
            };
        }
        let (a, b) = (self.expr(depth - 1), self.expr(depth - 1));
        match self.pick(16) {
            0 => format!("({a} + {b})"),
            1 => format!("({a} - {b})"),
            2 => format!("({a} * {b})"),
            3 => format!("({a} / (1.5 + abs({b})))"),
            4 => format!("(-{a})"),
            5 => format!("sin({a})"),
            6 => format!("cos({a}) * {b}"),
            7 => format!("tanh({a})"),
            8 => format!("min({a}, {b})"),
            9 => format!("max({a}, {b})"),
            10 => format!("clamp({a}, -1, 1)"),
            11 => format!("mix({a}, {b}, 0.25)"),
            12 => format!("smoothstep(-1, 1, {a})"),
            13 => format!("sqrt(abs({a}))"),
            14 => format!("(if {a} < {b} {{ {a} }} else {{ {b} }})"),
            _ => format!("exp(-abs({a}))"),
        }
    }
}

#[test]
fn random_expressions_translate_and_agree_or_are_rejected() {
    let h = Headless::new().unwrap_or_else(|e| panic!("no headless GL: {e}"));
    let mut g = Gen(0x9e37_79b9_7f4a_7c15);
    let mut source = String::new();
    for i in 0..60 {
        let e = g.expr(4);
        source.push_str(&format!("surface(\"r{i}\", |x, y| {e});\n"));
    }
    let script = Script::load("random.rhai", &source).unwrap_or_else(|e| panic!("{e}\n{source}"));
    assert_eq!(script.surfaces.len(), 60);
    for (i, s) in script.surfaces.iter().enumerate() {
        let texels = gpu_eval(&h, &script, i);
        for t in texels.iter().step_by(37) {
            let cpu = script.eval(i, t[0] as f64, t[1] as f64).unwrap();
            let gpu = t[2] as f64;
            let tol = 1e-4 * cpu.abs().max(1.0);
            assert!(
                (gpu - cpu).abs() <= tol,
                "{} at ({}, {}): GPU {gpu} vs CPU {cpu}\n{}",
                s.name,
                t[0],
                t[1],
                source.lines().nth(i).unwrap_or("")
            );
        }
    }
    // Untranslatable constructs mixed in are rejected with a position, never a panic or a
    // shader that fails to compile.
    for bad in [
        "x.abs()",
        "[x, y][0]",
        "\"s\"",
        "#{a: 1}.a",
        "x in [1]",
        "switch x { 1 => 2, _ => 3 }",
    ] {
        let src = format!("surface(\"bad\", |x, y| {bad});");
        match Script::load("bad.rhai", &src) {
            Err(e) => assert!(e.line == 1 && e.col > 0, "{bad}: {e}"),
            Ok(s) => {
                let texels = gpu_eval(&h, &s, 0);
                assert_eq!(texels.len(), (N * N) as usize, "{bad} compiled");
            }
        }
    }
}
