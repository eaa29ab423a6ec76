// The displaced surface, shared by the evaluation and fragment stages so that the numeric
// outputs (AOVs) evaluate exactly the surface that the tessellation draws.
#include "surfaces.glsl"  // generated from scripts/*.rhai

uniform float uZScale;   // facteurZ
uniform sampler2D uDisplaceMap;

// The scene's state that the stages branch on. A window that holds one state draws with it
// built in as constants (RELIEF_FIXED 1, see the renderer): llvmpipe runs both sides of a
// branch on a uniform, for every vertex (each function of the f cycle, five times) and pixel.
// Key z (apply the displacement or keep the square flat) is built in only when on: off, the
// compiler would fold the flat square's z = 0 into its eye-space position, and its lighting
// would move by a level on a few pixels (tests/baked.rs).
#if RELIEF_FIXED && RELIEF_DISPLACE
const bool uDisplace = true;
#else
uniform bool uDisplace;
#endif
#if RELIEF_FIXED
const int uFunction = RELIEF_FUNCTION;
const bool uUseDisplaceMap = RELIEF_DISPLACE_MAP == 1;
const bool uShowNormals = RELIEF_SHOW_NORMALS == 1;
const bool uUseColorMap = RELIEF_COLOR_MAP == 1;
const bool uLocalViewer = RELIEF_LOCAL_VIEWER == 1;
#else
uniform int uFunction;         // which Fct (key f)
uniform bool uUseDisplaceMap;  // key t: displace by a texture instead of Fct
uniform bool uShowNormals;     // key n (surface.frag)
uniform bool uUseColorMap;     // key c (surface.frag)
uniform bool uLocalViewer;     // key w (lighting.glsl)
#endif

// The texture covers the square once: (x, y) in [-2, 2]^2 -> ((x + 2)/4, (y + 2)/4).
vec2 textureCoord(vec2 p) {
    //@lab E7 The texture coordinates of the square's point p in [-2, 2]²: (0, 0) at one
    //@lab E7 corner, (1, 1) at the other.
    return (p + 2.0) / 4.0;
    //@stub return vec2(0.0);
    //@end
}

const float EPSILON = RELIEF_EPSILON;  // finite-difference step in world units (0.01)

// F: the displacement actually applied (before the z key decides whether to use it).
float displacement(vec2 p) {
    if (uUseDisplaceMap) {
        //@lab E8 Displace by the texture uDisplaceMap (key t): facteurZ (uZScale) times the
        //@lab E8 texel's (r + g + b) / 30, read with textureLod at level 0 at textureCoord(p).
        // Level 0 everywhere, so every stage sees the same bilinear height (E8).
        vec3 t = textureLod(uDisplaceMap, textureCoord(p), 0.0).rgb;
        return uZScale * (t.r + t.g + t.b) / 30.0;
        //@stub return 0.0;
        //@end
    }
    //@lab E3 Displace by the function (key f): z = facteurZ (uZScale) times Fct(uFunction, p).
    return uZScale * Fct(uFunction, p);
    //@stub return 0.0;
    //@end
}

// N = normalize([ (F(x+e,y) - F(x-e,y)) / 2e, (F(x,y+e) - F(x,y-e)) / 2e, -1 ]) (E4).
vec3 surfaceNormal(vec2 p) {
    //@lab E4 The numerical normal: central differences of displacement() with step EPSILON
    //@lab E4 (0.01) in x and in y, -1 in z, normalised.
    vec2 dx = vec2(EPSILON, 0.0);
    vec2 dy = vec2(0.0, EPSILON);
    float gx = (displacement(p + dx) - displacement(p - dx)) / (2.0 * EPSILON);
    float gy = (displacement(p + dy) - displacement(p - dy)) / (2.0 * EPSILON);
    return normalize(vec3(gx, gy, -1.0));
    //@stub return vec3(0.0, 0.0, -1.0);
    //@end
}

// The world position of parameter p = (x, y) in [-2, 2]^2.
vec3 surfacePoint(vec2 p) {
    return vec3(p, uDisplace ? displacement(p) : 0.0);
}
