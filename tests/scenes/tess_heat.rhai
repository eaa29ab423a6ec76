// The heat view (docs/tessellation.md; key h): each triangle coloured by its area
// on screen, bright yellow for the smallest. Higher levels make smaller triangles, so the
// surface gets brighter; a closer camera makes them larger, so it gets darker. With every
// function, texture and stereo mode.
fn brightness(x, y) {
    let p = probe(x, y);
    p.r + p.g + p.b
}
press("h");
at(0, || assert(get("view") == "heat", "h shows the heat view"));
screenshot("heat-default");
at(0, || {
    set("tess_inner", 8);
    set("tess_outer", 8);
    let coarse = brightness(450, 400);
    set("tess_inner", 64);
    set("tess_outer", 64);
    let fine = brightness(450, 400);
    assert(fine > coarse + 0.3, `level 64 (${fine}) not brighter than level 8 (${coarse})`);
    set("camera_dist", 4);
    let near = brightness(450, 400);
    assert(near < fine, `a closer camera (${near}) not darker than the default (${fine})`);
    set("camera_dist", 10);
    set("tess_inner", 40);
    set("tess_outer", 40);
});
set("function", "sombrero");
screenshot("heat-sombrero");
wait(0.1);
set("displace_texture", 1);
set("color_texture", 1);
screenshot("heat-texture");
wait(0.1);
set("color_texture", 0);
set("function", "sombrero");
set("stereo", "anaglyph");
screenshot("heat-anaglyph");
wait(0.1);
set("stereo", "double");
screenshot("heat-double");
wait(0.1);
set("stereo", "mono");
press("h");
at(0, || assert(get("view") == "shaded", "h again: shaded"));
