#version 410 core
// Lights the surface, or writes the numeric outputs (world position or normal, float32).
#include "surface_common.glsl"
#include "lighting.glsl"

in vec3 vWorldPos;
in vec3 vNormal;
in vec2 vParam;
in vec3 vPosEye;

// uView comes from lighting.glsl
#if RELIEF_FIXED
const vec3 uMatDiffuse = vec3(RELIEF_MAT_DIFFUSE);  // see lighting.glsl
#else
uniform vec3 uMatDiffuse;
#endif
// uUseColorMap (key c: the texture replaces the diffuse colour, E9), uShowNormals: surface_common
uniform sampler2D uColorMap;
uniform int uOutput;        // with RELIEF_AOV: 1 position, 2 normal, 3 and 4 the exact surface's, 5 textureCoord

out vec4 fragColor;

void main() {
#if RELIEF_AOV
    if (uOutput == 5) {
        // The coordinates the colour texture is read at (E7), at the drawn point.
        fragColor = vec4(textureCoord(vParam), 0.0, 1.0);
        return;
    }
    if (uOutput <= 2) {
        // What was drawn: the evaluation stage's outputs, interpolated over the rasterised
        // triangle and cut by its clip planes (the normal renormalised after interpolation).
        fragColor = vec4(uOutput == 1 ? vWorldPos : normalize(vNormal), 1.0);
        return;
    }
    // The exact surface at this pixel's (x, y), not its tessellated chords, for tests of the
    // Rhai -> GLSL translator against the CPU function.
    vec3 p = surfacePoint(vParam);
    if (abs(p.z) > 2.0) discard;
    fragColor = vec4(uOutput == 3 ? p : surfaceNormal(vParam), 1.0);
#else
    vec3 n = normalize(vNormal);
    if (uShowNormals) {
        fragColor = vec4(0.5 + 0.5 * n, 1.0);
        return;
    }
    vec3 posEye = vPosEye;
    //@lab E9 Colour by the texture uColorMap at textureCoord(vParam) when uUseColorMap is on
    //@lab E9 (key c); else the material's diffuse colour.
    vec3 diffuse = uUseColorMap ? texture(uColorMap, textureCoord(vParam)).rgb : uMatDiffuse;
    //@stub vec3 diffuse = uMatDiffuse;
    //@end
    fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);
#endif
}
