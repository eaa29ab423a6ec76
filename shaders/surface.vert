#version 410 core
// One instance per patch: the square [-1, 1]^2 (before the model matrix) is cut into
// uPatches x uPatches patches, and this is corner aPosition (±1, ±1) of patch gl_InstanceID.
layout(location = 0) in vec2 aPosition;

uniform int uPatches;

void main() {
    ivec2 cell = ivec2(gl_InstanceID % uPatches, gl_InstanceID / uPatches);
    // The grid line's integer index first, so two patches that share a corner compute it
    // from the same integer, to the bit (no cracks between them).
    ivec2 line = cell + ivec2(step(0.0, aPosition));
    gl_Position = vec4(-1.0 + 2.0 * vec2(line) / float(uPatches), 0.0, 1.0);
}
