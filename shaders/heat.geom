#version 410 core
// The heat view (docs/tessellation.md): measures each triangle's area on screen
// for heat.frag to colour it by. Positions and clip distances pass through unchanged, so the
// heat image covers exactly the pixels of the lit one.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

uniform vec2 uViewport;   // the eye's viewport, in logical pixels

in gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[2];
} gl_in[];

out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[2];
};

flat out float gArea;     // the triangle's area in logical pixels²

vec2 toPixels(vec4 clip) {
    return clip.xy / max(clip.w, 1e-6) * 0.5 * uViewport;
}

void main() {
    vec2 a = toPixels(gl_in[0].gl_Position);
    vec2 b = toPixels(gl_in[1].gl_Position);
    vec2 c = toPixels(gl_in[2].gl_Position);
    vec2 u = b - a;
    vec2 v = c - a;
    float area = 0.5 * abs(u.x * v.y - u.y * v.x);
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_ClipDistance[0] = gl_in[i].gl_ClipDistance[0];
        gl_ClipDistance[1] = gl_in[i].gl_ClipDistance[1];
        gArea = area;
        EmitVertex();
    }
    EndPrimitive();
}
