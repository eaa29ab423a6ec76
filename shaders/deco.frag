#version 410 core
in DecoVertex {
    vec3 color;
} fIn;
out vec4 fragColor;

void main() {
    fragColor = vec4(fIn.color, 1.0);
}
