//! Mutation tests for the scene tests: each mutant is one line of a shader changed the way a
//! plausible bug would change it, applied to a copy of the workspace, and the scene scripts
//! of tests/scenes/ (through `relief test`'s runner) must fail on it. A mutant that survives
//! is a missing scene test.
//!
//! Each mutant runs its suspects first (the scripts most likely to catch it) and stops at
//! the first failing script; only a survivor plays every script. A mutant whose original
//! text is no longer in its shader fails this test, so mutants cannot rot silently.
//!
//! Two bugs of the kind are Rust-side and cannot be a shader line: the anaglyph colour masks
//! swapped and the double-stereo halves swapped (GL state that src/render/mod.rs sets).
//! tests/it/mutants_rust.rs mutates, builds and runs a copy of the crate for those.

use crate::mutation;
use relief::testrun::{self, Options, Runner};

use mutation::Mutant;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

const MUTANTS: &[Mutant] = &[
    Mutant {
        name: "no displacement in .tese",
        file: "surface.tese",
        from: "vec3 world = surfacePoint(xy);",
        to: "vec3 world = vec3(xy, 0.0);",
        suspects: &["e03_heights", "e01_default"],
    },
    Mutant {
        name: "facteurZ ignored",
        file: "surface_common.glsl",
        from: "return uZScale * Fct(uFunction, p);",
        to: "return Fct(uFunction, p);",
        suspects: &["e11_z_scale", "e03_heights"],
    },
    Mutant {
        name: "the model matrix applied twice",
        file: "surface.tese",
        from: "vec2 xy = (uModel * mix(a, b, gl_TessCoord.y)).xy;",
        to: "vec2 xy = (uModel * uModel * mix(a, b, gl_TessCoord.y)).xy;",
        suspects: &["e01_default", "e03_heights"],
    },
    Mutant {
        name: "top clip plane removed",
        file: "surface.tese",
        from: "gl_ClipDistance[0] = dot(CLIP_TOP, vec4(world, 1.0));",
        to: "gl_ClipDistance[0] = 1.0;",
        suspects: &["e02_clipping"],
    },
    Mutant {
        name: "bottom clip plane removed",
        file: "surface.tese",
        from: "gl_ClipDistance[1] = dot(CLIP_BOTTOM, vec4(world, 1.0));",
        to: "gl_ClipDistance[1] = 1.0;",
        suspects: &["e02_clipping"],
    },
    Mutant {
        name: "top clip plane at z = 1",
        file: "surface.tese",
        from: "const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 2.0);",
        to: "const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 1.0);",
        suspects: &["e02_clipping"],
    },
    Mutant {
        name: "bottom clip plane at z = -1",
        file: "surface.tese",
        from: "const vec4 CLIP_BOTTOM = vec4(0.0, 0.0, 1.0, 2.0);",
        to: "const vec4 CLIP_BOTTOM = vec4(0.0, 0.0, 1.0, 1.0);",
        suspects: &["e02_clipping"],
    },
    Mutant {
        name: "the normal's sign flipped",
        file: "surface_common.glsl",
        from: "return normalize(vec3(gx, gy, -1.0));",
        to: "return -normalize(vec3(gx, gy, -1.0));",
        suspects: &["key_n_normals", "e04_normals"],
    },
    Mutant {
        name: "the finite-difference step x100",
        file: "surface_common.glsl",
        from: "const float EPSILON = RELIEF_EPSILON;",
        to: "const float EPSILON = RELIEF_EPSILON * 100.0;",
        suspects: &["e04_normals", "key_n_normals"],
    },
    Mutant {
        name: "lights not moved into eye space",
        file: "surface.tese",
        from: "vLightEye[i] = uView * uLightWorld[i];",
        to: "vLightEye[i] = uLightWorld[i];",
        suspects: &["e05_lights_positional", "e05_light_keys", "e01_default"],
    },
    Mutant {
        name: "directional lights treated as positional",
        file: "lighting.glsl",
        from: "vec3 L = normalize(light.w == 0.0 ? light.xyz : light.xyz - posEye);",
        to: "vec3 L = normalize(light.xyz - posEye);",
        suspects: &["e05_lights_positional", "e05_light_keys"],
    },
    Mutant {
        name: "the local viewer ignored",
        file: "lighting.glsl",
        from: "vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);",
        to: "vec3 V = vec3(0.0, 0.0, 1.0);",
        suspects: &["e06_local_viewer"],
    },
    Mutant {
        name: "the viewer always local",
        file: "lighting.glsl",
        from: "vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);",
        to: "vec3 V = toEye;",
        suspects: &["e06_local_viewer", "e01_default"],
    },
    Mutant {
        name: "texture displacement sampled without (x + 2)/4",
        file: "surface_common.glsl",
        from: "vec3 t = textureLod(uDisplaceMap, textureCoord(p), 0.0).rgb;",
        to: "vec3 t = textureLod(uDisplaceMap, p, 0.0).rgb;",
        suspects: &["e08_displace_texture", "e07_textures"],
    },
    Mutant {
        name: "the colour texture ignored",
        file: "surface.frag",
        from: "vec3 diffuse = uUseColorMap ? texture(uColorMap, textureCoord(vParam)).rgb : uMatDiffuse;",
        to: "vec3 diffuse = uMatDiffuse;",
        suspects: &["e09_color_texture", "e07_textures"],
    },
    Mutant {
        name: "one inner tessellation level ignored (stays at the default 40)",
        file: "surface.tesc",
        from: "gl_TessLevelInner[1] = uTessInner;",
        to: "gl_TessLevelInner[1] = 40.0;",
        suspects: &["e01_tessellation_keys", "e03_heights"],
    },
    Mutant {
        name: "one outer tessellation level ignored (stays at the default 40)",
        file: "surface.tesc",
        from: "gl_TessLevelOuter[3] = uTessOuter;",
        to: "gl_TessLevelOuter[3] = 40.0;",
        suspects: &["e01_tessellation_keys", "key_g_wireframe"],
    },
    // Beyond the list: bugs as plausible as those above.
    Mutant {
        name: "fractional even spacing (odd levels round up)",
        file: "surface.tese",
        from: "layout(quads, equal_spacing, ccw) in;",
        to: "layout(quads, fractional_even_spacing, ccw) in;",
        suspects: &["e01_tessellation_keys", "e03_heights"],
    },
    Mutant {
        name: "the z key ignored (always displaced)",
        file: "surface_common.glsl",
        from: "return vec3(p, uDisplace ? displacement(p) : 0.0);",
        to: "return vec3(p, displacement(p));",
        suspects: &["e10_displace_toggle"],
    },
    Mutant {
        name: "one-sided lighting",
        file: "lighting.glsl",
        from: "if (dot(N, posEye) > 0.0) N = -N;",
        to: "",
        suspects: &["e01_default"],
    },
    Mutant {
        name: "the colour texture sampled without (x + 2)/4",
        file: "surface.frag",
        from: "texture(uColorMap, textureCoord(vParam))",
        to: "texture(uColorMap, vParam)",
        suspects: &["e09_color_texture", "e07_textures"],
    },
    // Tessellation you can see (docs/tessellation.md): patches, adaptive levels, the heat view.
    Mutant {
        name: "every patch drawn at the first patch's place",
        file: "surface.vert",
        from: "ivec2 cell = ivec2(gl_InstanceID % uPatches, gl_InstanceID / uPatches);",
        to: "ivec2 cell = ivec2(0);",
        suspects: &["tess_patches"],
    },
    Mutant {
        name: "adaptive: a seam's two sides get different levels",
        file: "surface.tesc",
        from: "float right = tcsEdge[2];",
        to: "float right = tcsEdge[2] + 1.0;",
        suspects: &["tess_adaptive"],
    },
    Mutant {
        name: "adaptive: tess_pixels ignored",
        file: "surface.tesc",
        from: "return clamp(screenLength(a, b) / uTessPixels, 1.0, 64.0);",
        to: "return clamp(screenLength(a, b) / 8.0, 1.0, 64.0);",
        suspects: &["tess_adaptive"],
    },
    Mutant {
        name: "deviation: tess_deviation ignored",
        file: "surface.tesc",
        from: "return clamp(ceil(sqrt(d / (8.0 * s2 * uTessDeviation))), 1.0, 64.0);",
        to: "return clamp(ceil(sqrt(d / (8.0 * s2 * 0.25))), 1.0, 64.0);",
        suspects: &["tess_deviation"],
    },
    Mutant {
        name: "deviation: an inner level from all four edges (a surface bent one way cut both ways)",
        file: "surface.tesc",
        from: "gl_TessLevelInner[1] = max(max(left, right), alongV);",
        to: "gl_TessLevelInner[1] = max(max(max(left, right), max(bottom, top)), alongV);",
        suspects: &["tess_deviation"],
    },
    Mutant {
        name: "deviation: the inner levels' directions swapped",
        file: "surface.tesc",
        from: "gl_TessLevelInner[0] = max(max(bottom, top), alongU);",
        to: "gl_TessLevelInner[0] = max(max(left, right), alongV);",
        suspects: &["tess_deviation"],
    },
    Mutant {
        name: "deviation: the patch's middle lines ignored (a bump inside a patch missed)",
        file: "surface.tesc",
        from: "gl_TessLevelInner[1] = max(max(left, right), alongV);",
        to: "gl_TessLevelInner[1] = max(left, right);",
        suspects: &["tess_deviation"],
    },
    Mutant {
        name: "deviation: the clip-space difference divided by w without its w part",
        file: "surface.tesc",
        from: "vec2 onScreenDiff = (dd.xy - p1.xy / w * dd.w) / w * 0.5 * uLevelViewport;",
        to: "vec2 onScreenDiff = dd.xy / w * 0.5 * uLevelViewport;",
        suspects: &["tess_deviation"],
    },
    Mutant {
        name: "heat: the area measured in clip space, not pixels",
        file: "heat.geom",
        from: "return clip.xy / max(clip.w, 1e-6) * 0.5 * uViewport;",
        to: "return clip.xy / max(clip.w, 1e-6);",
        suspects: &["tess_heat"],
    },
    Mutant {
        name: "heat: the parallelogram's area, not the triangle's",
        file: "heat.geom",
        from: "float area = 0.5 * abs(u.x * v.y - u.y * v.x);",
        to: "float area = abs(u.x * v.y - u.y * v.x);",
        suspects: &["tess_heat"],
    },
    Mutant {
        name: "the light spheres drawn at the origin",
        file: "deco.vert",
        from: "mat4 modelView = uView * uModel;",
        to: "mat4 modelView = uView;",
        suspects: &["e05_light_keys", "mouse_light"],
    },
];

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap().to_string_lossy().to_string()
}

/// A copy of the repo's shaders, scripts and textures to mutate, in a folder of its own.
fn workspace(tag: &str) -> PathBuf {
    let ws = std::env::temp_dir().join(format!("relief-mutants-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&ws);
    for dir in ["shaders", "scripts", "textures"] {
        mutation::copy_files(&repo().join(dir), &ws.join(dir));
    }
    ws
}

/// What hunting one mutant found: the script that killed it and its first failure, if any,
/// and how many scripts ran.
struct Hunt {
    killer: Option<(String, String)>,
    runs: usize,
}

/// Applies `m` to the workspace `ws`, runs its suspects and then the other scripts on
/// `runner` until one fails, and puts the shader back.
fn hunt(m: &Mutant, ws: &Path, runner: &mut Runner, scripts: &[PathBuf]) -> Hunt {
    let shader_dir = ws.join("shaders").display().to_string();
    let path = ws.join("shaders").join(m.file);
    let original = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, original.replacen(m.from, m.to, 1)).unwrap();
    let mut order: Vec<&PathBuf> = m
        .suspects
        .iter()
        .filter_map(|s| scripts.iter().find(|p| stem(p) == *s))
        .collect();
    order.extend(
        scripts
            .iter()
            .filter(|p| !m.suspects.contains(&stem(p).as_str())),
    );
    let mut hunt = Hunt {
        killer: None,
        runs: 0,
    };
    for script in order {
        hunt.runs += 1;
        let case = runner.run_one(script);
        if let Some(first) = case.failures.first() {
            assert!(
                !first.contains(&shader_dir),
                "mutant {:?} does not compile, so it tests nothing: {first}",
                m.name
            );
            hunt.killer = Some((stem(script), first.clone()));
            break;
        }
    }
    std::fs::write(&path, &original).unwrap();
    hunt
}

/// The mutants are hunted by workers side by side, each on a workspace copy and a context of
/// its own (a mutant's scripts are mostly one shader compile after another, on one core),
/// taking the next mutant of the list as each finishes.
const WORKERS: usize = 2;

#[test]
fn every_shader_mutant_fails_a_scene_test() {
    let started = Instant::now();
    let scripts = testrun::collect(&[repo().join("tests/scenes")]).unwrap();
    let stems: Vec<String> = scripts.iter().map(|s| stem(s)).collect();
    // Rot: every mutant's original text is still in its shader, once, and its suspects exist.
    for m in MUTANTS {
        let text = std::fs::read_to_string(repo().join("shaders").join(m.file)).unwrap();
        assert_eq!(
            text.matches(m.from).count(),
            1,
            "mutant {:?}: shaders/{} should hold {:?} exactly once; update the mutant with the shader",
            m.name,
            m.file,
            m.from
        );
        for s in m.suspects {
            assert!(
                stems.iter().any(|x| x == s),
                "mutant {:?}: no script {s}",
                m.name
            );
        }
    }
    let next = AtomicUsize::new(0);
    let hunts: Mutex<Vec<Option<Hunt>>> = Mutex::new((0..MUTANTS.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for w in 0..WORKERS {
            let (next, hunts, scripts) = (&next, &hunts, &scripts);
            scope.spawn(move || {
                let ws = workspace(&w.to_string());
                let mut runner = Runner::new(Options {
                    out_dir: ws.join("out"),
                    ..Options::new(&ws)
                })
                .unwrap();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(m) = MUTANTS.get(i) else { break };
                    let found = hunt(m, &ws, &mut runner, scripts);
                    hunts.lock().unwrap()[i] = Some(found);
                }
                drop(runner);
                let _ = std::fs::remove_dir_all(&ws);
            });
        }
    });
    let hunts: Vec<Hunt> = hunts
        .into_inner()
        .unwrap()
        .into_iter()
        .map(|h| h.expect("every mutant hunted"))
        .collect();
    let runs: usize = hunts.iter().map(|h| h.runs).sum();
    let mut survivors = Vec::new();
    eprintln!("\n{:<62} killed by", "mutant");
    for (m, h) in MUTANTS.iter().zip(&hunts) {
        match &h.killer {
            Some((script, line)) => {
                let line: String = line.chars().take(160).collect();
                eprintln!("{:<62} {script}: {line}", m.name);
            }
            None => survivors.push(m.name),
        }
    }
    eprintln!(
        "{} mutants, {} killed, {runs} script runs on {WORKERS} workers, {:.1} s",
        MUTANTS.len(),
        MUTANTS.len() - survivors.len(),
        started.elapsed().as_secs_f64()
    );
    assert!(
        survivors.is_empty(),
        "mutants no scene test caught (a missing test each): {survivors:?}"
    );
}
