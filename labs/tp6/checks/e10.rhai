// E10: displacement off (key z): the square is drawn flat, and z again turns it back on.
requirement("E10", "Displacement on and off (key z)", 5);

set("camera_phi", 45);
set("function", 3);
set("z_scale", 2);
at(0, || {
    press("z");
    assert(!get("displace"), "E10: z turns displacement off");
    let hits = 0;
    // Near the middle, where the square is whatever the model matrix does.
    for px in [380, 420, 460, 500, 540] {
        let p = probe(px, 305);
        if p.hit {
            hits += 1;
            assert(abs(p.z) < 1e-5, `E10: at (${p.x}, ${p.y}) z is ${p.z} with displacement off`);
        }
    }
    assert(hits >= 3, `E10: only ${hits} probes hit the flat square`);
    press("z");
    assert(get("displace"), "E10: z again turns it on");
    assert(abs(height(1.0, 0.5)) > 0.01, "E10: with displacement on, facteurZ·Fct is not flat");
});
