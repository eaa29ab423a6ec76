//! The cases tests/it/lab_solutions/mod.rs grades: correct solutions written another way, two
//! stand-ins for another GPU, typical mistakes inside the TODO parts and in the given code,
//! and a student's real solution ported; each a few exact edits of the reference shaders.

/// One edit: in `file` (under shaders/), `from` (exactly once) becomes `to`.
pub type Edit = (&'static str, &'static str, &'static str);

/// The course's lighting: L per vertex in the evaluation stage, interpolated.
pub const PER_VERTEX_LIGHTS: &[Edit] = &[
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
pub const NORMALISED_LATER: &[Edit] = &[(
    "surface_common.glsl",
    "return normalize(vec3(gx, gy, -1.0));",
    "return vec3(gx, gy, -1.0);",
)];

/// Another GPU's rasteriser: every vertex moved on screen by up to 0.9 pixel of the largest
/// frame the checks draw (900 pixels wide: 2/900 in normalised device coordinates), in a
/// direction that changes from vertex to vertex.
pub const VERTICES_MOVED: &[Edit] = &[(
    "surface.tese",
    "gl_Position = uProj * uView * vec4(world, 1.0);",
    "gl_Position = uProj * uView * vec4(world, 1.0);\n    float turn = fract(sin(dot(xy, vec2(12.9898, 78.233))) * 43758.5453) * 6.2831853;\n    gl_Position.xy += 0.9 * (2.0 / 900.0) * gl_Position.w * vec2(cos(turn), sin(turn));",
)];

/// Another GPU's arithmetic: every lit colour off by up to 1.5 levels of 255 per channel.
pub const COLOURS_CHANGED: &[Edit] = &[(
    "surface.frag",
    "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);",
    "vec3 off = fract(sin(vec3(dot(vParam, vec2(12.9898, 78.233)), dot(vParam, vec2(39.3468, 11.135)), dot(vParam, vec2(73.156, 52.235)))) * 43758.5453);\n    fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse) + (off * 2.0 - 1.0) * 1.5 / 255.0, 1.0);",
)];

pub struct Mistake {
    pub name: &'static str,
    pub edits: &'static [Edit],
    /// The requirements it loses, and no other.
    pub loses: &'static [&'static str],
}

pub const MISTAKES: &[Mistake] = &[
    Mistake {
        name: "the outer levels from the inner uniform",
        edits: &[
            ("surface.tesc", "gl_TessLevelOuter[0] = uTessOuter;", "gl_TessLevelOuter[0] = uTessInner;"),
            ("surface.tesc", "gl_TessLevelOuter[1] = uTessOuter;", "gl_TessLevelOuter[1] = uTessInner;"),
            ("surface.tesc", "gl_TessLevelOuter[2] = uTessOuter;", "gl_TessLevelOuter[2] = uTessInner;"),
            ("surface.tesc", "gl_TessLevelOuter[3] = uTessOuter;", "gl_TessLevelOuter[3] = uTessInner;"),
        ],
        loses: &["E1"],
    },
    Mistake {
        name: "the model matrix left out",
        edits: &[(
            "surface.tese",
            "vec2 xy = (uModel * mix(a, b, gl_TessCoord.y)).xy;",
            "vec2 xy = mix(a, b, gl_TessCoord.y).xy;",
        )],
        loses: &["E3"],
    },
    Mistake {
        name: "a wrong ε (0.1)",
        edits: &[
            ("surface_common.glsl", "vec2 dx = vec2(EPSILON, 0.0);", "vec2 dx = vec2(0.1, 0.0);"),
            ("surface_common.glsl", "vec2 dy = vec2(0.0, EPSILON);", "vec2 dy = vec2(0.0, 0.1);"),
            (
                "surface_common.glsl",
                "float gx = (displacement(p + dx) - displacement(p - dx)) / (2.0 * EPSILON);",
                "float gx = (displacement(p + dx) - displacement(p - dx)) / (2.0 * 0.1);",
            ),
            (
                "surface_common.glsl",
                "float gy = (displacement(p + dy) - displacement(p - dy)) / (2.0 * EPSILON);",
                "float gy = (displacement(p + dy) - displacement(p - dy)) / (2.0 * 0.1);",
            ),
        ],
        loses: &["E4"],
    },
    Mistake {
        name: "a directional light treated as positional",
        edits: &[(
            "lighting.glsl",
            "vec3 L = normalize(light.w == 0.0 ? light.xyz : light.xyz - posEye);",
            "vec3 L = normalize(light.xyz - posEye);",
        )],
        loses: &["E5"],
    },
    Mistake {
        name: "Phong's reflection vector in place of the half vector",
        edits: &[(
            "lighting.glsl",
            "pow(max(dot(N, H), 0.0), uMatShininess)",
            "pow(max(dot(reflect(-L, N), V), 0.0), uMatShininess)",
        )],
        loses: &["E5"],
    },
    Mistake {
        name: "one light only",
        edits: &[(
            "lighting.glsl",
            "for (int i = 0; i < 2; ++i) {",
            "for (int i = 0; i < 1; ++i) {",
        )],
        loses: &["E5"],
    },
    Mistake {
        name: "the local viewer ignored",
        edits: &[(
            "lighting.glsl",
            "vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);",
            "vec3 V = vec3(0.0, 0.0, 1.0);",
        )],
        loses: &["E6"],
    },
    Mistake {
        name: "texture coordinates not shifted: (x, y) instead of ((x+2)/4, (y+2)/4)",
        edits: &[("surface_common.glsl", "return (p + 2.0) / 4.0;", "return p;")],
        loses: &["E7"],
    },
    Mistake {
        name: "the texel sum divided by 3 instead of 30",
        edits: &[(
            "surface_common.glsl",
            "return uZScale * (t.r + t.g + t.b) / 30.0;",
            "return uZScale * (t.r + t.g + t.b) / 3.0;",
        )],
        loses: &["E8"],
    },
    Mistake {
        name: "the colour texture ignored",
        edits: &[(
            "surface.frag",
            "vec3 diffuse = uUseColorMap ? texture(uColorMap, textureCoord(vParam)).rgb : uMatDiffuse;",
            "vec3 diffuse = uMatDiffuse;",
        )],
        loses: &["E9"],
    },
    // A cascade's favourites: levels that every probe of E3, E4, E5, E8 and E9 draws with,
    // and coordinates that E8's and E9's textures are read at.
    Mistake {
        name: "the inner levels left at 1",
        edits: &[
            ("surface.tesc", "gl_TessLevelInner[0] = uTessInner;", "gl_TessLevelInner[0] = 1.0;"),
            ("surface.tesc", "gl_TessLevelInner[1] = uTessInner;", "gl_TessLevelInner[1] = 1.0;"),
        ],
        loses: &["E1"],
    },
];

/// A mistake in the given code (outside the TODO parts): it loses at least `loses`, and every
/// requirement it loses names the given line, `line` (file:line in the student's workspace).
pub struct GivenMistake {
    pub name: &'static str,
    pub edits: &'static [Edit],
    pub loses: &'static str,
    pub line: &'static str,
}

pub const GIVEN_MISTAKES: &[GivenMistake] = &[
    GivenMistake {
        name: "the lights passed through the model matrix",
        edits: &[(
            "surface.tese",
            "vLightEye[i] = uView * uLightWorld[i];",
            "vLightEye[i] = uView * uModel * uLightWorld[i];",
        )],
        loses: "E5",
        line: "surface.tese:",
    },
    GivenMistake {
        name: "the given ε changed to 0.1",
        edits: &[(
            "surface_common.glsl",
            "const float EPSILON = RELIEF_EPSILON;",
            "const float EPSILON = 0.1;",
        )],
        loses: "E4",
        line: "surface_common.glsl:",
    },
    GivenMistake {
        name: "a clip plane off by a sign",
        edits: &[(
            "surface.tese",
            "const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 2.0);",
            "const vec4 CLIP_TOP = vec4(0.0, 0.0, 1.0, 2.0);",
        )],
        loses: "E2",
        line: "surface.tese:26 ",
    },
    GivenMistake {
        name: "a loose clip plane",
        edits: &[(
            "surface.tese",
            "const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 2.0);",
            "const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 2.5);",
        )],
        loses: "E2",
        line: "surface.tese:26 ",
    },
    // The model matrix moved from the TODO part to the given line: E3's code and the
    // given code both changed, so everything drawn from the surface may fail.
    GivenMistake {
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
        loses: "E3",
        line: "surface.tese:",
    },
    GivenMistake {
        name: "Fct taken before the model matrix",
        edits: &[(
            "surface.tese",
            "vec3 world = surfacePoint(xy);",
            "vec3 world = surfacePoint(mix(a, b, gl_TessCoord.y).xy);",
        )],
        loses: "E3",
        line: "surface.tese:",
    },
];

/// The course's student solution (github bilal684/INF2705, TP6), each part ported into relief's TODO
/// (TP6/tp6-surfaces/src/nuanceur{TessCtrl,TessEval,Fragments}.glsl at 3f79fa5), bugs kept:
///
/// - E1, E2, E3, E9: equivalent to the reference, no edit (levels from the two uniforms; the
///   planes (0, 0, ∓1, 2) dotted with the modelled point; the model matrix before FctMath;
///   the texel at the interpolated texture coordinate replaces the material's diffuse colour).
/// - E4: `normalize(N);` is a statement whose result is thrown away, so the evaluation stage
///   never normalises (the fragment stage does: correct, as NORMALISED_LATER); but with a
///   texture (key t) the differences are taken at the *texture coordinates* ± ε, not at the
///   point that FctText displaced, so the texture mode's normal belongs to another height
///   field (e04 tests only the functions: uncaught, so E4 is not in PORTED_LOSES).
/// - E5: the light direction ignores w (a directional light becomes a point at vLightEye.xyz,
///   i.e. at the camera + its direction), and is taken from uView·uModel·(uModel·p): the model
///   matrix applied twice, the point at 2·world (= 2·posEye − uView[3].xyz, uModel being
///   scale 2). Per fragment here; the student's per-vertex directions are not renormalised
///   after interpolation (a tessellation-level difference, not ported). Clamped, as theirs.
/// - E6: the local viewer's direction from the same doubled point: normalize(-(2·posEye − t)).
/// - E7: texture coordinates 0.5·(s − 1) of the unscaled square s = p/2, i.e. (p − 2)/4, in
///   [-1, 0]²: invisible under the course's default GL_REPEAT, but relief's textures are
///   CLAMP_TO_EDGE, so the square shows its corner texel.
/// - E8: the displacement texture sampled at the modelled point p itself, in [-2, 2]²,
///   not at textureCoord(p) (tiled 4×4 under REPEAT; under CLAMP_TO_EDGE only p in [0, 1]²).
///
/// The E4 edit relies on the E8 one (displacement(q) samples uDisplaceMap at q) and the E7 one
/// (textureCoord), to differentiate FctText at coordTexture ± ε as the student does. Graded
/// whole, its E5 and E7 mistakes would cost E9 too, whose own code is right; each requirement
/// graded on its own code, they do not.
pub const PORTED: &[Edit] = &[
    // E4 (nuanceurTessEval.glsl:148-165): ε = 0.01 and -1 in z as the reference, but in
    // texture mode the differences are taken at coordTexture, and N is never normalised here.
    (
        "surface_common.glsl",
        "float gx = (displacement(p + dx) - displacement(p - dx)) / (2.0 * EPSILON);",
        "// The student's: with a texture, differences at the texture coordinates, not at p.\n    vec2 q = uUseDisplaceMap ? textureCoord(p) : p;\n    float gx = (displacement(q + dx) - displacement(q - dx)) / (2.0 * EPSILON);",
    ),
    (
        "surface_common.glsl",
        "float gy = (displacement(p + dy) - displacement(p - dy)) / (2.0 * EPSILON);",
        "float gy = (displacement(q + dy) - displacement(q - dy)) / (2.0 * EPSILON);",
    ),
    (
        "surface_common.glsl",
        "return normalize(vec3(gx, gy, -1.0));",
        "return vec3(gx, gy, -1.0);  // the student's `normalize(N);` discards its result",
    ),
    // E5 (nuanceurTessEval.glsl:171-173, nuanceurFragments.glsl:63-95): w ignored, and the
    // point taken as uView·uModel·(uModel·p) = 2·posEye − uView[3].xyz (uModel = scale 2).
    (
        "lighting.glsl",
        "vec3 L = normalize(light.w == 0.0 ? light.xyz : light.xyz - posEye);",
        "vec3 L = normalize(light.xyz - (2.0 * posEye - uView[3].xyz));",
    ),
    (
        "lighting.glsl",
        "    return color;",
        "    return clamp(color, 0.0, 1.0);",
    ),
    // E6 (nuanceurTessEval.glsl:175): the local viewer from the same doubled point.
    (
        "lighting.glsl",
        "vec3 V = uLocalViewer ? toEye : vec3(0.0, 0.0, 1.0);",
        "vec3 V = uLocalViewer ? normalize(-(2.0 * posEye - uView[3].xyz)) : vec3(0.0, 0.0, 1.0);",
    ),
    // E7 (nuanceurTessEval.glsl:126-127): 0.5·(s − 1) with s = p/2 the point before uModel.
    ("surface_common.glsl", "return (p + 2.0) / 4.0;", "return (p - 2.0) / 4.0;"),
    // E8 (nuanceurTessEval.glsl:112-113, 138): FctText(sommet.xy), sommet after matrModel.
    (
        "surface_common.glsl",
        "vec3 t = textureLod(uDisplaceMap, textureCoord(p), 0.0).rgb;",
        "vec3 t = textureLod(uDisplaceMap, p, 0.0).rgb;",
    ),
];
/// The requirements its own code gets wrong.
pub const PORTED_LOSES: &[&str] = &["E5", "E6", "E7", "E8"];
