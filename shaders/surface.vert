#version 410 core
// The patch corners (±1, ±1); the tessellation stages do the rest.
layout(location = 0) in vec2 aPosition;

void main() {
    gl_Position = vec4(aPosition, 0.0, 1.0);
}
