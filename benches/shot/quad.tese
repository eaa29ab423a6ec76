#version 410 core
// The saddle z = (x² - y²) / 2 over [-1, 1]², seen from above at an angle, with its normal.
layout(quads, equal_spacing, ccw) in;
uniform float uAspect;
out vec3 vNormal;
out vec3 vPos;
void main() {
    vec2 p = mix(vec2(-1.0), vec2(1.0), gl_TessCoord.xy);
    float z = 0.5 * (p.x * p.x - p.y * p.y);
    vNormal = normalize(vec3(-p.x, p.y, 1.0));
    // Tilt by 60° about x, then push back and project.
    float c = 0.5, s = 0.866;
    vec3 v = vec3(p.x, c * p.y - s * z, s * p.y + c * z);
    vPos = v;
    vec3 eye = v + vec3(0.0, 0.0, -3.0);
    gl_Position = vec4(eye.x * 1.8 / uAspect, eye.y * 1.8, eye.z * 0.2 - 0.4, -eye.z);
}
