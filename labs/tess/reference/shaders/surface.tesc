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
    //@lab T1 The corner on screen, in logical pixels from the frame's centre: its clip-space
    //@lab T1 position (toClip) over its w (at least 1e-3), times half of uLevelViewport.
    vec4 clip = toClip(corner);
    return clip.xy / max(clip.w, 1e-3) * 0.5 * uLevelViewport;
    //@stub return vec2(0.0);
    //@end
}

// An edge's length on screen: the displaced curve between corners a and b, followed in
// EDGE_STEPS straight pieces, so an edge that bends over a bump counts what it shows.
const int EDGE_STEPS = 8;

float screenLength(vec4 a, vec4 b) {
    //@lab T1 The displaced curve's length on screen from a to b: the sum of the EDGE_STEPS
    //@lab T1 straight pieces between onScreen(mix(a, b, k / EDGE_STEPS)), k = 0..EDGE_STEPS.
    float len = 0.0;
    vec2 prev = onScreen(a);
    for (int k = 1; k <= EDGE_STEPS; ++k) {
        vec2 next = onScreen(mix(a, b, float(k) / float(EDGE_STEPS)));
        len += length(next - prev);
        prev = next;
    }
    return len;
    //@stub return 0.0;
    //@end
}

// An edge's level from its two endpoints only, so the two patches that share it agree.
float edgeLevel(vec4 a, vec4 b) {
    //@lab T1 The edge's level (key a, adaptive): its length on screen over the target length
    //@lab T1 uTessPixels, kept within the tessellator's 1..64.
    return clamp(screenLength(a, b) / uTessPixels, 1.0, 64.0);
    //@stub return 1.0;
    //@end
}

// The fewest segments whose chords stay within uTessDeviation pixels of the displaced curve
// between corners a and b, on screen. Over EDGE_STEPS samples (step s = 1/EDGE_STEPS of the
// edge) the curve's second difference d is its second derivative times s², and a chord over
// 1/n of the edge leaves the curve by at most |c''| / (8 n²) at the same (x, y), so
// n = sqrt(d / (8 s² · uTessDeviation)). d is taken in clip space and projected at the
// middle sample, so a flat surface, whose clip-space samples lie evenly on a line, gets no
// levels from perspective alone. Like edgeLevel, from the two endpoints only.
float deviationLevel(vec4 a, vec4 b) {
    //@lab T3 The fewest segments n, in 1..64, whose chords stay within uTessDeviation pixels of
    //@lab T3 the curve from a to b on screen (key a twice): d, the largest on-screen second
    //@lab T3 difference of the EDGE_STEPS + 1 samples (taken in clip space, projected at the
    //@lab T3 middle one), gives n = ceil(sqrt(d / (8 s² uTessDeviation))).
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
    //@stub return 1.0;
    //@end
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
    //@lab T2 Invocation i (gl_InvocationID) levels the edge of gl_TessLevelOuter[i], from a to
    //@lab T2 b. For quads outer level 0 is the edge u = 0 (corners c0, c3), 1 is v = 0 (c0, c1),
    //@lab T2 2 is u = 1 (c1, c2), 3 is v = 1 (c3, c2). Two patches share an edge: both must level
    //@lab T2 it alike, from the same two corners in the same order (left to right, bottom to
    //@lab T2 top), or the seam between them cracks.
    // Outer level i is the edge u = 0, v = 0, u = 1, v = 1; each runs left to right or
    // bottom to top, as the neighbour's same edge does, so both compute it alike.
    int i = gl_InvocationID;
    vec4 a = i == 2 ? c1 : (i == 3 ? c3 : c0);
    vec4 b = i == 0 ? c3 : (i == 1 ? c1 : c2);
    //@stub int i = gl_InvocationID;
    //@stub vec4 a = gl_in[i].gl_Position;
    //@stub vec4 b = gl_in[(i + 1) % 4].gl_Position;
    //@end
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
            gl_TessLevelInner[0] = uTessInner;
            gl_TessLevelInner[1] = uTessInner;
            gl_TessLevelOuter[0] = uTessOuter;
            gl_TessLevelOuter[1] = uTessOuter;
            gl_TessLevelOuter[2] = uTessOuter;
            gl_TessLevelOuter[3] = uTessOuter;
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
