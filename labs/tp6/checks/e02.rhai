// E2: two clip planes keep -2 <= z <= 2. A steep surface reaches the planes: every drawn
// point is within them, and some are at them.
requirement("E2", "Clip planes limit the surface to -2 <= z <= 2", 5);

// A number as a failure line shows it: 3 decimals.
fn r3(x) {
    (x * 1000.0).round() / 1000.0
}

set("z_scale", 5);
set("tess_inner", 32);
set("tess_outer", 32);
at(0, || {
    set("camera_phi", 40);
    let hits = 0;
    let highest = 0.0;
    for j in 0..16 {
        for i in 0..24 {
            let px = 30 + i * 35;
            let py = 20 + j * 36;
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                highest = max(highest, abs(p.z));
                assert(p.z >= -2.001 && p.z <= 2.001,
                    `E2: at pixel (${px}, ${py}) the surface is drawn at z = ${r3(p.z)} (world (${r3(p.x)}, ${r3(p.y)})), outside [-2, 2]: are both gl_ClipDistance set, with the planes' signs right?`);
            }
        }
    }
    assert(hits >= 50, `E2: only ${hits} of 384 probes hit the surface: is it clipped away?`);
    assert(highest > 1.9,
        `E2: no drawn point comes near the planes (highest |z| = ${r3(highest)}) although facteurZ·Fct reaches far beyond 2: is the displacement (E3) there?`);
});
