// E5: Blinn-Phong with both lights, positional (w = 1) or directional (w = 0, key p). On what
// was drawn: at each probed pixel, the drawn colour against Blinn-Phong computed on the CPU
// (shade()) from the drawn point and normal, the lights and the material. relief's own
// lighting agrees within half a level (the 8-bit rounding). The bound, 2.5 levels plus the
// specular's slope times 2e-4 of N·H, leaves room for another GPU's rounding (1.5 levels)
// and for light directions computed per vertex and interpolated (over a level-64 cell they
// move N·H by less than 2e-4); one light missing, a directional light taken as positional or
// Phong's reflection vector move whole regions by far more.
// relief's material is white (a unit diffuse colour), so a diffuse term that leaves out
// matDiffuse or divides by it draws the same there: the last pass lights the surface with a
// colour texture as the diffuse colour (E9's part, graded here as the reference has it),
// seen from above and close enough that a texel covers more than a pixel, so the GPU reads
// level 0 as texel() does. relief's lighting agrees there within half a level too (another
// GPU's within 2); a diffuse colour left out or divided by is off by over 150 levels.
requirement("E5", "Blinn-Phong lighting, positional and directional", 15);

size(450, 300);
set("tess_inner", 64);
set("tess_outer", 64);
set("decorations", false);
set("function", 3);

// How a failure line shows a colour (0-255) and a point (3 decimals).
fn levels(r, g, b) {
    `(${(r * 255.0).round().to_int()}, ${(g * 255.0).round().to_int()}, ${(b * 255.0).round().to_int()})`
}

fn point(p) {
    `(${(p.x * 1000.0).round() / 1000.0}, ${(p.y * 1000.0).round() / 1000.0}, ${(p.z * 1000.0).round() / 1000.0})`
}

// The probed pixel whose drawn colour is furthest beyond its bound, as a failure line, or
// "" when every one is within it. t: the colour texture that gives the diffuse colour, or 0
// for the material's.
fn worst(t, state, hint) {
    let hits = 0;
    let over = 0.0;
    let line = "";
    for py in range(8, 300, 14) {
        for px in range(8, 450, 14) {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                let diffuse = if t == 0 { [1.0, 1.0, 1.0] } else { texel(t, p.u, p.v) };
                let s = if t == 0 { shade(p) } else { shade(p, diffuse) };
                let bound = 2.5 / 255.0 + s.slope * 2e-4;
                let off = max(abs(p.r - s.r), max(abs(p.g - s.g), abs(p.b - s.b)));
                if off - bound > over {
                    over = off - bound;
                    line = `E5: ${state}: at pixel (${px}, ${py}), world ${point(p)}, the colour is ${levels(p.r, p.g, p.b)} of 255, Blinn-Phong with diffuse colour ${levels(diffuse[0], diffuse[1], diffuse[2])} gives ${levels(s.r, s.g, s.b)}: ${hint}`;
                }
            }
        }
    }
    if hits < 200 { return `E5: ${state}: only ${hits} probes hit the surface`; }
    line
}

at(0, || {
    let line = worst(0, "two positional lights (w = 1)",
        "for each of the two lights, L = normalize(light.xyz - posEye), then ambient + diffuse·max(N·L, 0) + specular·max(N·H, 0)^shininess with H = normalize(L + V)?");
    assert(line == "", line);
});
at(0, || {
    press("p");
    let line = worst(0, "two directional lights (w = 0, key p)",
        "a directional light (w = 0): the direction to it is its xyz, not xyz - posEye?");
    assert(line == "", line);
});
at(0, || {
    set("camera_phi", 20);
    set("camera_dist", 6);
    set("color_texture", 9);
    let line = worst(9, "colour texture 9 as the diffuse colour (key c), directional lights",
        "the diffuse term is the light's diffuse colour times matDiffuse (here the texel) times max(N·L, 0)?");
    assert(line == "", line);
});
