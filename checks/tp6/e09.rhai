// E9: colouring by a texture (key c) on the displaced surface: the colour changes where the
// plain material is grey, and the picture matches the reference's.
requirement("E9", "Colour from a texture (key c)", 5);

size(450, 300);
tolerance(#{min_score: 0.97, pixel_threshold: 0.1, max_bad_fraction: 0.01});
set("camera_phi", 45);
set("z_scale", 2);
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || {
    let change = 0.0;
    for px in [180, 225, 270] {
        set("color_texture", 9);
        let tinted = probe(px, 200);
        set("color_texture", 0);
        let plain = probe(px, 200);
        assert(tinted.hit && plain.hit, "E9: the probes hit the surface");
        change += abs(tinted.r - plain.r) + abs(tinted.g - plain.g) + abs(tinted.b - plain.b);
    }
    assert(change > 0.1,
        `E9: the colour texture changes the colour by only ${change} over 3 pixels: with uUseColorMap the diffuse colour is the texel at textureCoord(vParam)?`);
});
set("color_texture", 9);
screenshot("colour-9");
