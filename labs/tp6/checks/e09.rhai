// E9: colouring by a texture (key c) on the displaced surface: the texel at the drawn point's
// texture coordinates takes the material's diffuse colour's place. On what was drawn: the
// drawn colour against Blinn-Phong computed on the CPU (shade()) from the drawn point and
// normal with the texel that texel() samples at the drawn coordinates (probe's u, v). Seen
// from this distance a texel covers more than a pixel, so the GPU reads level 0 bilinearly,
// as texel() does. The bound, 3 levels plus the specular's slope times 2e-4 of N·H, is
// checks/e05.rhai's with a level more for another GPU's filtering.
requirement("E9", "Colour from a texture (key c)", 5);

set("tess_inner", 64);
set("tess_outer", 64);
set("decorations", false);
set("function", 3);
set("z_scale", 0.5);
set("camera_phi", 20);

// How a failure line shows a colour (0-255) and a point (3 decimals).
fn levels(r, g, b) {
    `(${(r * 255.0).round().to_int()}, ${(g * 255.0).round().to_int()}, ${(b * 255.0).round().to_int()})`
}

fn point(p) {
    `(${(p.x * 1000.0).round() / 1000.0}, ${(p.y * 1000.0).round() / 1000.0}, ${(p.z * 1000.0).round() / 1000.0})`
}

fn worst(t, state, hint) {
    let hits = 0;
    let over = 0.0;
    let line = "";
    for py in range(15, 600, 30) {
        for px in range(15, 900, 30) {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                let diffuse = if t == 0 { [1.0, 1.0, 1.0] } else { texel(t, p.u, p.v) };
                let s = shade(p, diffuse);
                let bound = 3.0 / 255.0 + s.slope * 2e-4;
                let off = max(abs(p.r - s.r), max(abs(p.g - s.g), abs(p.b - s.b)));
                if off - bound > over {
                    over = off - bound;
                    line = `E9: ${state}: at pixel (${px}, ${py}), world ${point(p)}, the colour is ${levels(p.r, p.g, p.b)} of 255, lit with diffuse ${levels(diffuse[0], diffuse[1], diffuse[2])} it is ${levels(s.r, s.g, s.b)}: ${hint}`;
                }
            }
        }
    }
    if hits < 120 { return `E9: ${state}: only ${hits} probes hit the surface`; }
    line
}

at(0, || {
    set("color_texture", 9);
    let line = worst(9, "colour texture 9 (key c)",
        "with uUseColorMap, the diffuse colour is texture(uColorMap, textureCoord(vParam)).rgb in place of uMatDiffuse?");
    assert(line == "", line);
});
at(0, || {
    set("color_texture", 4);
    let line = worst(4, "colour texture 4 (key c)",
        "with uUseColorMap, the diffuse colour is texture(uColorMap, textureCoord(vParam)).rgb in place of uMatDiffuse?");
    assert(line == "", line);
});
at(0, || {
    set("color_texture", 0);
    let line = worst(0, "no colour texture",
        "without uUseColorMap, the diffuse colour is the material's, uMatDiffuse?");
    assert(line == "", line);
});
