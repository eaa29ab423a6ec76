// E2: two clip planes keep the displayed height inside [-2, 2].
set("z_scale", 5);
screenshot("clipped");
at(0, || {
    set("camera_phi", 40);
    let hits = 0;
    for py in [100, 200, 300, 400, 500] {
        for px in [150, 300, 450, 600, 750] {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                assert(p.z >= -2.0001 && p.z <= 2.0001, `pixel (${px}, ${py}) shows z = ${p.z}, outside [-2, 2]`);
            }
        }
    }
    assert(hits >= 8, `only ${hits} probes hit the surface`);
});
