#version 410 core
// The heat view's colour: the triangle's area on a perceptual ramp (viridis), bright yellow
// for the smallest triangles, dark violet for the largest. The renderer passes the ramp's
// ends and stops, the same numbers as the HUD's legend (docs/tessellation.md).
flat in float gArea;

uniform vec2 uHeatRange;      // log2 of the area in px² at the ramp's large and small ends
uniform vec3 uHeatStops[5];   // the ramp from large (0) to small (1) triangles

out vec4 fragColor;

void main() {
    float t = clamp((uHeatRange.y - log2(max(gArea, 1e-30))) / (uHeatRange.y - uHeatRange.x), 0.0, 1.0);
    float x = t * 4.0;
    int i = min(int(floor(x)), 3);
    fragColor = vec4(mix(uHeatStops[i], uHeatStops[i + 1], x - float(i)), 1.0);
}
