// E3: the GPU's heights are k*Fct(x, y) as the CPU evaluates it, for every function.
fn worst_height_error() {
    let worst = 0.0;
    let hits = 0;
    for py in [180, 240, 300, 360, 420, 480] {
        for px in [270, 330, 390, 450, 510, 570, 630] {
            let p = probe(px, py);
            if p.hit && abs(p.z) < 1.99 {
                hits += 1;
                worst = max(worst, abs(p.z - height(p.x, p.y)));
            }
        }
    }
    if hits < 10 { throw `only ${hits} probes hit the surface`; }
    worst
}
set("camera_phi", 40);
at(0, || {
    for f in 1..7 {
        for k in [1.0, -1.5, 0.5] {
            set("function", f);
            set("z_scale", k);
            let e = worst_height_error();
            assert(e < 1e-3, `function ${f}, z_scale ${k}: |z - k*Fct| reaches ${e}`);
        }
    }
});
