#version 410 core
// Passes the four corners through and sets the tessellation levels (E1): the fixed levels
// of the keys, adaptive ones from each edge's length on screen, or deviation ones from how
// far each edge's chords would leave the displaced curve on screen
// (docs/tessellation.md).
layout(vertices = 4) out;

#include "surface_common.glsl"

uniform float uTessInner;
uniform float uTessOuter;

#if RELIEF_FIXED
const int uTessMode = RELIEF_TESS_MODE;  // built in, like surface_common.glsl's flags
#else
uniform int uTessMode;          // 0 fixed, 1 adaptive, 2 deviation (scene::TessMode)
#endif
uniform float uTessPixels;      // adaptive: the target edge length in logical pixels
uniform float uTessDeviation;   // deviation: the most a chord may leave the curve, in pixels
uniform mat4 uModel;
uniform mat4 uLevelViewProj;    // the centre eye's, so both stereo eyes get the same levels
uniform vec2 uLevelViewport;    // the full target, in logical pixels

// A patch corner in clip space, displaced like the evaluation stage displaces it.
vec4 toClip(vec4 corner) {
    return uLevelViewProj * vec4(surfacePoint((uModel * corner).xy), 1.0);
}

// A patch corner on screen, in pixels.
vec2 onScreen(vec4 corner) {
    vec4 clip = toClip(corner);
    return clip.xy / max(clip.w, 1e-3) * 0.5 * uLevelViewport;
}

// An edge's length on screen: the displaced curve between corners a and b, followed in
// EDGE_STEPS straight pieces, so an edge that bends over a bump counts what it shows.
const int EDGE_STEPS = 8;

float screenLength(vec4 a, vec4 b) {
    float len = 0.0;
    vec2 prev = onScreen(a);
    for (int k = 1; k <= EDGE_STEPS; ++k) {
        vec2 next = onScreen(mix(a, b, float(k) / float(EDGE_STEPS)));
        len += length(next - prev);
        prev = next;
    }
    return len;
}

// An edge's level from its two endpoints only, so the two patches that share it agree.
float edgeLevel(vec4 a, vec4 b) {
    return clamp(screenLength(a, b) / uTessPixels, 1.0, 64.0);
}

// The fewest segments whose chords stay within uTessDeviation pixels of the displaced curve
// between corners a and b, on screen. Over EDGE_STEPS samples (step s = 1/EDGE_STEPS of the
// edge) the curve's second difference d is its second derivative times s², and a chord over
// 1/n of the edge leaves the curve by at most |c''| / (8 n²) at the same (x, y), so
// n = sqrt(d / (8 s² · uTessDeviation)). d is taken in clip space and projected at the
// middle sample, so a flat surface, whose clip-space samples lie evenly on a line, gets no
// levels from perspective alone. Like edgeLevel, from the two endpoints only.
float deviationLevel(vec4 a, vec4 b) {
    vec4 p0 = toClip(a);
    vec4 p1 = toClip(mix(a, b, 1.0 / float(EDGE_STEPS)));
    float d = 0.0;
    for (int k = 2; k <= EDGE_STEPS; ++k) {
        vec4 p2 = toClip(mix(a, b, float(k) / float(EDGE_STEPS)));
        vec4 dd = p0 - 2.0 * p1 + p2;
        float w = max(p1.w, 1e-3);
        // The world-space difference's image on screen, to first order: (dd.xy - ndc·dd.w) / w.
        vec2 onScreenDiff = (dd.xy - p1.xy / w * dd.w) / w * 0.5 * uLevelViewport;
        d = max(d, length(onScreenDiff));
        p0 = p1;
        p1 = p2;
    }
    float s2 = 1.0 / float(EDGE_STEPS * EDGE_STEPS);
    return clamp(ceil(sqrt(d / (8.0 * s2 * uTessDeviation))), 1.0, 64.0);
}

// Each invocation follows one line of the patch, the four run side by side: invocation i
// levels outer edge i, and in deviation mode invocations 0 and 1 also a middle line.
// Invocation 0 gathers them after the barrier.
out float tcsEdge[];
out float tcsMiddle[];

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    vec4 c0 = gl_in[0].gl_Position;
    vec4 c1 = gl_in[1].gl_Position;
    vec4 c2 = gl_in[2].gl_Position;
    vec4 c3 = gl_in[3].gl_Position;
    // Outer level i is the edge u = 0, v = 0, u = 1, v = 1; each runs left to right or
    // bottom to top, as the neighbour's same edge does, so both compute it alike.
    int i = gl_InvocationID;
    vec4 a = i == 2 ? c1 : (i == 3 ? c3 : c0);
    vec4 b = i == 0 ? c3 : (i == 1 ? c1 : c2);
    float level = 1.0;
    float middle = 1.0;
    if (uTessMode == 1) {
        level = edgeLevel(a, b);
    } else if (uTessMode == 2) {
        level = deviationLevel(a, b);
        // Invocation 0: the line v = ½, which runs along u; invocation 1: u = ½, along v.
        if (i == 0) middle = deviationLevel(mix(c0, c3, 0.5), mix(c1, c2, 0.5));
        if (i == 1) middle = deviationLevel(mix(c0, c1, 0.5), mix(c3, c2, 0.5));
    }
    tcsEdge[gl_InvocationID] = level;
    tcsMiddle[gl_InvocationID] = middle;
    barrier();
    if (gl_InvocationID == 0) {
        if (uTessMode == 0) {
            //@lab E1 Subdivide the square: both inner levels from uTessInner, the four outer
            //@lab E1 levels from uTessOuter (keys i/k, o/l, u/j).
            gl_TessLevelInner[0] = uTessInner;
            gl_TessLevelInner[1] = uTessInner;
            gl_TessLevelOuter[0] = uTessOuter;
            gl_TessLevelOuter[1] = uTessOuter;
            gl_TessLevelOuter[2] = uTessOuter;
            gl_TessLevelOuter[3] = uTessOuter;
            //@stub gl_TessLevelInner[0] = 1.0;
            //@stub gl_TessLevelInner[1] = 1.0;
            //@stub gl_TessLevelOuter[0] = 1.0;
            //@stub gl_TessLevelOuter[1] = 1.0;
            //@stub gl_TessLevelOuter[2] = 1.0;
            //@stub gl_TessLevelOuter[3] = 1.0;
            //@end
        } else {
            float left = tcsEdge[0];
            float bottom = tcsEdge[1];
            float right = tcsEdge[2];
            float top = tcsEdge[3];
            gl_TessLevelOuter[0] = left;
            gl_TessLevelOuter[1] = bottom;
            gl_TessLevelOuter[2] = right;
            gl_TessLevelOuter[3] = top;
            if (uTessMode == 1) {
                float inner = max(max(left, right), max(bottom, top));
                gl_TessLevelInner[0] = inner;
                gl_TessLevelInner[1] = inner;
            } else {
                // Each direction as fine as its own edges and its middle line need: inner 0
                // cuts along u (the bottom and top edges, and the line v = ½ between them),
                // inner 1 along v, so a surface curved one way is cut one way, and a bump
                // inside the patch that its edges miss is seen by a middle line through it.
                // The inner levels need no neighbour's agreement, so they may look inside.
                float alongU = tcsMiddle[0];
                float alongV = tcsMiddle[1];
                gl_TessLevelInner[0] = max(max(bottom, top), alongU);
                gl_TessLevelInner[1] = max(max(left, right), alongV);
            }
        }
    }
}
