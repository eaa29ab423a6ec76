#version 410 core
// Wide lines (the axes): each segment becomes a quad uHalfWidth pixels to either side,
// widened the way OpenGL widens its own lines, across the minor axis (up and down for a
// mostly horizontal line, sideways for a mostly vertical one). glLineWidth above 1 is an
// error in a forward-compatible core context, the only kind macOS offers.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

in DecoVertex {
    vec3 color;
} gIn[];
out DecoVertex {
    vec3 color;
} gOut;

uniform vec2 uViewport;    // the viewport's size in pixels
uniform float uHalfWidth;  // half the line width in pixels

void main() {
    vec4 a = gl_in[0].gl_Position;
    vec4 b = gl_in[1].gl_Position;
    vec3 ca = gIn[0].color;
    vec3 cb = gIn[1].color;
    // Clip to the near plane (z = -w) first: past it the division by w below would flip.
    float da = a.z + a.w;
    float db = b.z + b.w;
    if (da < 0.0 && db < 0.0) {
        return;
    }
    if (da < 0.0) {
        float t = da / (da - db);
        a = mix(a, b, t);
        ca = mix(ca, cb, t);
    } else if (db < 0.0) {
        float t = db / (db - da);
        b = mix(b, a, t);
        cb = mix(cb, ca, t);
    }
    vec2 pixels = b.xy / b.w * 0.5 * uViewport - a.xy / a.w * 0.5 * uViewport;
    vec2 across = abs(pixels.x) >= abs(pixels.y) ? vec2(0.0, 1.0) : vec2(1.0, 0.0);
    // Half the width in normalized device coordinates; times w in clip space.
    vec2 offset = across * uHalfWidth * 2.0 / uViewport;
    gl_Position = vec4(a.xy - offset * a.w, a.zw);
    gOut.color = ca;
    EmitVertex();
    gl_Position = vec4(a.xy + offset * a.w, a.zw);
    gOut.color = ca;
    EmitVertex();
    gl_Position = vec4(b.xy - offset * b.w, b.zw);
    gOut.color = cb;
    EmitVertex();
    gl_Position = vec4(b.xy + offset * b.w, b.zw);
    gOut.color = cb;
    EmitVertex();
    EndPrimitive();
}
