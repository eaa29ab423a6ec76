#version 410 core
// Level 40 everywhere, relief's default.
layout(vertices = 4) out;
void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    gl_TessLevelOuter[0] = 40.0;
    gl_TessLevelOuter[1] = 40.0;
    gl_TessLevelOuter[2] = 40.0;
    gl_TessLevelOuter[3] = 40.0;
    gl_TessLevelInner[0] = 40.0;
    gl_TessLevelInner[1] = 40.0;
}
