//! The kit's checks (checks/tp6/) against other students' work than relief's own:
//!
//! - correct solutions written another way pass every check: the course's own lighting
//!   (light directions computed per vertex, normalised and interpolated) and a normal
//!   normalised in the fragment stage instead of the evaluation stage;
//! - typical mistakes fail the check of the requirement they break, each named beside it.
//!
//! Each solution or mistake is a few exact edits of the reference shaders in a copy of the
//! workspace, run through one in-process runner (the way tests/mutants.rs runs its mutants).

#[allow(dead_code)] // its Mutant is the mutation suites'; the copying is shared
mod mutation;

use relief::testrun::{self, Options, Runner};
use std::path::{Path, PathBuf};

/// One edit: in `file` (under shaders/), `from` (exactly once) becomes `to`.
type Edit = (&'static str, &'static str, &'static str);

/// The course's lighting: L per vertex in the evaluation stage, interpolated.
const PER_VERTEX_LIGHTS: &[Edit] = &[
    (
        "surface.tese",
        "flat out vec4 vLightEye[2];",
        "flat out vec4 vLightEye[2];\nout vec3 vLightDir[2];",
    ),
    (
        "surface.tese",
        "vLightEye[i] = uView * uLightWorld[i];",
        "vLightEye[i] = uView * uLightWorld[i];\n        vLightDir[i] = normalize(vLightEye[i].w == 0.0 ? vLightEye[i].xyz : vLightEye[i].xyz - vPosEye);",
    ),
    (
        "lighting.glsl",
        "flat in vec4 vLightEye[2];",
        "flat in vec4 vLightEye[2];\nin vec3 vLightDir[2];",
    ),
    (
        "lighting.glsl",
        "vec3 L = normalize(light.w == 0.0 ? light.xyz : light.xyz - posEye);",
        "vec3 L = normalize(vLightDir[i]);",
    ),
];

/// The normal left unnormalised by the evaluation stage; the fragment stage normalises it.
const NORMALISED_LATER: &[Edit] = &[(
    "surface_common.glsl",
    "return normalize(vec3(gx, gy, -1.0));",
    "return vec3(gx, gy, -1.0);",
)];

struct Mistake {
    name: &'static str,
    edits: &'static [Edit],
    /// The check that must fail: checks/tp6/<check>.rhai.
    check: &'static str,
}

const MISTAKES: &[Mistake] = &[
    Mistake {
        name: "the outer levels from the inner uniform",
        edits: &[
            ("surface.tesc", "gl_TessLevelOuter[0] = uTessOuter;", "gl_TessLevelOuter[0] = uTessInner;"),
            ("surface.tesc", "gl_TessLevelOuter[1] = uTessOuter;", "gl_TessLevelOuter[1] = uTessInner;"),
            ("surface.tesc", "gl_TessLevelOuter[2] = uTessOuter;", "gl_TessLevelOuter[2] = uTessInner;"),
            ("surface.tesc", "gl_TessLevelOuter[3] = uTessOuter;", "gl_TessLevelOuter[3] = uTessInner;"),
        ],
        check: "e01",
    },
    Mistake {
        name: "a clip plane off by a sign",
        edits: &[(
            "surface.tese",
            "const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 2.0);",
            "const vec4 CLIP_TOP = vec4(0.0, 0.0, 1.0, 2.0);",
        )],
        check: "e02",
    },
    Mistake {
        name: "the model matrix applied after the displacement",
        edits: &[
            (
                "surface.tese",
                "vec2 xy = (uModel * mix(a, b, gl_TessCoord.y)).xy;",
                "vec2 xy = mix(a, b, gl_TessCoord.y).xy;",
            ),
            (
                "surface.tese",
                "vec3 world = surfacePoint(xy);",
                "vec3 world = (uModel * vec4(surfacePoint(xy), 1.0)).xyz;",
            ),
        ],
        check: "e03",
    },
    // E4 reads the drawn normal through relief's numeric output, which normalises it, so a
    // normal normalised nowhere shows in the lighting, E5's pictures.
    Mistake {
        name: "the normal normalised nowhere",
        edits: &[
            NORMALISED_LATER[0],
            ("surface.frag", "    vec3 n = normalize(vNormal);", "    vec3 n = vNormal;"),
        ],
        check: "e05",
    },
    Mistake {
        name: "a wrong ε (0.1)",
        edits: &[(
            "surface_common.glsl",
            "const float EPSILON = RELIEF_EPSILON;",
            "const float EPSILON = 0.1;",
        )],
        check: "e04",
    },
    Mistake {
        name: "a directional light treated as positional",
        edits: &[(
            "lighting.glsl",
            "vec3 L = normalize(light.w == 0.0 ? light.xyz : light.xyz - posEye);",
            "vec3 L = normalize(light.xyz - posEye);",
        )],
        check: "e05",
    },
    Mistake {
        name: "Phong's reflection vector in place of the half vector",
        edits: &[(
            "lighting.glsl",
            "pow(max(dot(N, H), 0.0), uMatShininess)",
            "pow(max(dot(reflect(-L, N), V), 0.0), uMatShininess)",
        )],
        check: "e05",
    },
    Mistake {
        name: "one light only",
        edits: &[(
            "lighting.glsl",
            "for (int i = 0; i < 2; ++i) {",
            "for (int i = 0; i < 1; ++i) {",
        )],
        check: "e05",
    },
    Mistake {
        name: "the local viewer ignored",
        edits: &[(
            "lighting.glsl",
            "vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);",
            "vec3 V = vec3(0.0, 0.0, 1.0);",
        )],
        check: "e06",
    },
    Mistake {
        name: "texture coordinates not shifted: (x, y) instead of ((x+2)/4, (y+2)/4)",
        edits: &[("surface_common.glsl", "return (p + 2.0) / 4.0;", "return p;")],
        check: "e07",
    },
    Mistake {
        name: "the texel sum divided by 3 instead of 30",
        edits: &[(
            "surface_common.glsl",
            "return uZScale * (t.r + t.g + t.b) / 30.0;",
            "return uZScale * (t.r + t.g + t.b) / 3.0;",
        )],
        check: "e08",
    },
    Mistake {
        name: "the colour texture ignored",
        edits: &[(
            "surface.frag",
            "vec3 diffuse = uUseColorMap ? texture(uColorMap, textureCoord(vParam)).rgb : uMatDiffuse;",
            "vec3 diffuse = uMatDiffuse;",
        )],
        check: "e09",
    },
];

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn checks() -> Vec<PathBuf> {
    testrun::collect(&[repo().join("checks/tp6")]).unwrap()
}

/// A copy of the repo's workspace to edit, and a runner on it.
fn workspace(name: &str) -> (PathBuf, Runner) {
    let ws = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("lab-solutions")
        .join(name);
    let _ = std::fs::remove_dir_all(&ws);
    for dir in ["shaders", "scripts", "textures"] {
        mutation::copy_files(&repo().join(dir), &ws.join(dir));
    }
    let runner = Runner::new(Options {
        out_dir: ws.join("out"),
        ..Options::new(&ws)
    })
    .unwrap();
    (ws, runner)
}

/// Applies `edits` to the copy's shaders; each original text must be there exactly once.
fn apply(ws: &Path, what: &str, edits: &[Edit]) {
    for (file, from, to) in edits {
        let path = ws.join("shaders").join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text.matches(from).count(),
            1,
            "{what}: shaders/{file} should hold {from:?} exactly once; update it with the shader"
        );
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    }
}

fn restore(ws: &Path) {
    mutation::copy_files(&repo().join("shaders"), &ws.join("shaders"));
}

#[test]
fn correct_solutions_written_another_way_pass_every_check() {
    let (ws, mut runner) = workspace("solutions");
    for (name, edits) in [
        (
            "the course's per-vertex light directions",
            PER_VERTEX_LIGHTS,
        ),
        (
            "the normal normalised in the fragment stage",
            NORMALISED_LATER,
        ),
    ] {
        restore(&ws);
        apply(&ws, name, edits);
        let failed: Vec<String> = checks()
            .iter()
            .map(|check| runner.run_one(check))
            .filter(|case| !case.failures.is_empty())
            .map(|case| format!("{}: {}", case.file, case.failures.join("\n    ")))
            .collect();
        assert!(failed.is_empty(), "{name} fails:\n{}", failed.join("\n"));
    }
}

#[test]
fn each_typical_mistake_fails_the_check_of_its_requirement() {
    let (ws, mut runner) = workspace("mistakes");
    let shader_dir = ws.join("shaders").display().to_string();
    let check = |stem: &str| repo().join("checks/tp6").join(format!("{stem}.rhai"));
    // The control, that the reference passes every check, is tests/lab.rs's.
    let mut survivors = Vec::new();
    for m in MISTAKES {
        restore(&ws);
        apply(&ws, m.name, m.edits);
        let case = runner.run_one(&check(m.check));
        match case.failures.first() {
            None => survivors.push(format!("{} (passes {})", m.name, m.check)),
            Some(first) => {
                assert!(
                    !first.contains(&shader_dir),
                    "mistake {:?} does not compile, so it tests nothing: {first}",
                    m.name
                );
                eprintln!(
                    "{:<70} {}: {}",
                    m.name,
                    m.check,
                    first.chars().take(140).collect::<String>()
                );
            }
        }
    }
    assert!(
        survivors.is_empty(),
        "mistakes their check lets through: {survivors:?}"
    );
}
