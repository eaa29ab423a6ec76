// A script surface joins the f cycle, is translated to GLSL, and the GPU agrees with Rhai.
// The probes read the exact surface (p.sx, p.sy, p.sz), so this checks the translator;
// the tessellated geometry is e03_heights' job.
fn ripple(x, y) {
    let r = sqrt(x * x + y * y);
    0.6 * cos(3.0 * r) * exp(-0.3 * r)
}
surface("ripple", ripple);
set("function", "ripple");
screenshot("ripple");
at(0, || {
    assert(get("function") == 7, "the script's surface comes after the six course functions");
    set("camera_phi", 40);
    let worst = 0.0;
    let hits = 0;
    for py in [180, 240, 300, 360, 420, 480] {
        for px in [270, 330, 390, 450, 510, 570, 630] {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                worst = max(worst, abs(p.sz - ripple(p.sx, p.sy)));
            }
        }
    }
    assert(hits >= 20, `only ${hits} probes hit`);
    assert(worst < 1e-4, `GPU vs Rhai: ${worst}`);
});
