#version 410 core
// The shot bench's prototype (src/gpu/bench/prototype.rs): one patch's corners, passed through.
layout(location = 0) in vec2 aCorner;
void main() {
    gl_Position = vec4(aCorner, 0.0, 1.0);
}
