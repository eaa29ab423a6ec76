#version 410 core
// Evaluates the subdivided square: model matrix first, then z = facteurZ * Fct(x, y), the
// numerical normal, and the two clip distances that keep -2 <= z <= 2 (E1-E4).
layout(quads, equal_spacing, ccw) in;

#include "surface_common.glsl"

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProj;

out vec3 vWorldPos;
out vec3 vNormal;   // world space, the lab's numerical normal (docs/cli.md; z component negative)
out vec2 vParam;    // (x, y) before displacement
out vec3 vPosEye;   // eye space, for the lighting (interpolates like vWorldPos: uView is affine)

// The lights, in world space; lighting.glsl reads them in eye space, from here.
uniform vec4 uLightWorld[2];
flat out vec4 vLightEye[2];

out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[2];
};

const vec4 CLIP_TOP = vec4(0.0, 0.0, -1.0, 2.0);
const vec4 CLIP_BOTTOM = vec4(0.0, 0.0, 1.0, 2.0);

void main() {
    vec4 a = mix(gl_in[0].gl_Position, gl_in[1].gl_Position, gl_TessCoord.x);
    vec4 b = mix(gl_in[3].gl_Position, gl_in[2].gl_Position, gl_TessCoord.x);
    //@lab E3 The model matrix takes the square to [-2, 2]²: apply it to the interpolated
    //@lab E3 corner *before* Fct is evaluated.
    vec2 xy = (uModel * mix(a, b, gl_TessCoord.y)).xy;
    //@stub vec2 xy = mix(a, b, gl_TessCoord.y).xy;
    //@end

    vec3 world = surfacePoint(xy);
    vWorldPos = world;
    vNormal = surfaceNormal(xy);
    vParam = xy;
    vPosEye = (uView * vec4(world, 1.0)).xyz;
    for (int i = 0; i < 2; ++i) {
        vLightEye[i] = uView * uLightWorld[i];
    }

    //@lab E2 Two clip planes keep -2 <= z <= 2: gl_ClipDistance[0] and [1] from the world
    //@lab E2 position and the planes CLIP_TOP and CLIP_BOTTOM (a distance < 0 is cut).
    gl_ClipDistance[0] = dot(CLIP_TOP, vec4(world, 1.0));
    gl_ClipDistance[1] = dot(CLIP_BOTTOM, vec4(world, 1.0));
    //@stub gl_ClipDistance[0] = 1.0;
    //@stub gl_ClipDistance[1] = 1.0;
    //@end
    gl_Position = uProj * uView * vec4(world, 1.0);
}
