#version 410 core
// Blinn-Phong with one directional light, per pixel.
in vec3 vNormal;
in vec3 vPos;
out vec4 fragColor;
void main() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(vec3(0.3, 0.4, 1.0));
    vec3 h = normalize(l + vec3(0.0, 0.0, 1.0));
    float d = max(dot(n, l), 0.0);
    float sp = pow(max(dot(n, h), 0.0), 90.0);
    fragColor = vec4(vec3(0.1) + vec3(0.7, 0.6, 0.4) * d + vec3(sp), 1.0);
}
