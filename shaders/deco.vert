#version 410 core
// Decorations: the box, the axes, the light spheres and the directional-light lines.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aColor;  // a colour, or the normal for shaded meshes

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProj;
uniform int uMode;    // 0: vertex colour, 1: uColor shaded by the normal, 2: flat uColor
uniform vec3 uColor;

// A block, so that the wide-line variant's geometry stage (deco_wide.geom) can pass it on.
out DecoVertex {
    vec3 color;
} vOut;

void main() {
    mat4 modelView = uView * uModel;
    gl_Position = uProj * modelView * vec4(aPosition, 1.0);
    if (uMode == 0) {
        vOut.color = aColor;
    } else if (uMode == 1) {
        vec3 n = normalize(mat3(modelView) * aColor);
        vOut.color = uColor * (0.4 + 0.6 * max(n.z, 0.0));
    } else {
        vOut.color = uColor;
    }
}
