// E7: the nine textures can be shown on the square, each once over [-2, 2]²: the colour
// texture on the flat square, against the reference's picture of each.
requirement("E7", "The nine textures on the square", 10);

size(240, 160);
tolerance(#{min_score: 0.97, pixel_threshold: 0.1, max_bad_fraction: 0.01});
set("function", 0);
set("camera_phi", 20);
for i in 1..10 {
    set("color_texture", i);
    screenshot(`texture-${i}`);
}
