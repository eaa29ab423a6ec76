#version 410 core
// Passes the four corners through and sets the tessellation levels (E1).
layout(vertices = 4) out;

uniform float uTessInner;
uniform float uTessOuter;

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        gl_TessLevelInner[0] = uTessInner;
        gl_TessLevelInner[1] = uTessInner;
        gl_TessLevelOuter[0] = uTessOuter;
        gl_TessLevelOuter[1] = uTessOuter;
        gl_TessLevelOuter[2] = uTessOuter;
        gl_TessLevelOuter[3] = uTessOuter;
    }
}
