// E9 and key c: a colour texture as the diffuse colour, over any displacement.
set("camera_phi", 45);
set("z_scale", 4);
for n in 0..9 { press("c"); }
screenshot("c-relief-on-saddle");
at(0, || {
    assert(get("color_texture") == 9 && get("function") == 1, "c changes only the colour");
    let change = 0.0;
    let grey = 0.0;
    for px in [350, 400, 450, 500] {
        set("color_texture", 9);
        let tinted = probe(px, 450);
        set("color_texture", 0);
        let plain = probe(px, 450);
        assert(tinted.hit && plain.hit, "probes hit");
        grey = max(grey, max(abs(plain.r - plain.g), abs(plain.g - plain.b)));
        change += abs(tinted.r - plain.r) + abs(tinted.g - plain.g) + abs(tinted.b - plain.b);
    }
    assert(grey < 0.02, `the plain material is grey (channels differ by ${grey})`);
    assert(change > 0.1, `the colour texture changes the colour (${change} summed over 4 pixels)`);
    set("color_texture", 9);
    press("c");
    assert(get("color_texture") == 0, "c wraps to the plain material");
});
