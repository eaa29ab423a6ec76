// E4: the normals are the numerical derivative of the surface, normalised, with z = -1.
fn worst_normal_angle() {
    let worst = 0.0;
    let hits = 0;
    let h = 1e-3;
    for py in [180, 240, 300, 360, 420, 480] {
        for px in [270, 330, 390, 450, 510, 570, 630] {
            let p = probe(px, py);
            if p.hit && abs(p.z) < 1.9 {
                hits += 1;
                let gx = (height(p.x + h, p.y) - height(p.x - h, p.y)) / (2 * h);
                let gy = (height(p.x, p.y + h) - height(p.x, p.y - h)) / (2 * h);
                let len = sqrt(gx * gx + gy * gy + 1);
                let ln = sqrt(p.nx * p.nx + p.ny * p.ny + p.nz * p.nz);
                let dot = (gx * p.nx + gy * p.ny - p.nz) / (len * ln);
                worst = max(worst, acos(clamp(dot, -1, 1)) * 180 / PI);
            }
        }
    }
    if hits < 10 { throw `only ${hits} probes hit the surface`; }
    worst
}
set("camera_phi", 40);
at(0, || {
    for f in 1..7 {
        set("function", f);
        let a = worst_normal_angle();
        assert(a < 2.0, `function ${f}: normals off by ${a} degrees`);
    }
});
