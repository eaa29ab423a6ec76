// E4: the numerical normal N = normalize(((F(x+ε,y) − F(x−ε,y))/2ε, (F(x,y+ε) − F(x,y−ε))/2ε, −1)),
// ε = 0.01, on what was drawn: the drawn normal blends the normals at its triangle's vertices
// (corners of its level-L cell), so it lies within the largest angle between N(x, y) and the
// corners' N, plus 0.05° for float32.
requirement("E4", "Numerical normals, normalised", 10);

fn lab_normal(x, y) {
    let e = 0.01;
    let gx = (height(x + e, y) - height(x - e, y)) / (2.0 * e);
    let gy = (height(x, y + e) - height(x, y - e)) / (2.0 * e);
    let len = sqrt(gx * gx + gy * gy + 1.0);
    [gx / len, gy / len, -1.0 / len]
}

fn angle(a, b) {
    let la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    let lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    acos(clamp((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb), -1.0, 1.0)) * 180.0 / PI
}

fn check_function(f, k) {
    set("function", f);
    set("z_scale", k);
    let hits = 0;
    for py in [190, 260, 330, 400, 470] {
        for px in [270, 342, 414, 486, 558, 630] {
            let p = probe(px, py);
            if p.hit && abs(p.z) < 1.9 {
                hits += 1;
                let n = lab_normal(p.x, p.y);
                let h = 4.0 / 64;
                let x0 = floor((p.x + 2.0) / h) * h - 2.0;
                let y0 = floor((p.y + 2.0) / h) * h - 2.0;
                let bound = 0.0;
                for c in [[x0, y0], [x0 + h, y0], [x0, y0 + h], [x0 + h, y0 + h]] {
                    bound = max(bound, angle(n, lab_normal(c[0], c[1])));
                }
                let off = angle(n, [p.nx, p.ny, p.nz]);
                assert(off <= bound + 0.05,
                    `E4: function ${f}: at (${p.x}, ${p.y}) the normal is (${p.nx}, ${p.ny}, ${p.nz}), ${off}° from the numerical normal (${n[0]}, ${n[1]}, ${n[2]}): central differences of facteurZ·Fct with ε = 0.01, and −1 in z?`);
            }
        }
    }
    assert(hits >= 10, `E4: function ${f}: only ${hits} probes hit the surface`);
}

set("camera_phi", 40);
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || check_function(1, 1.0));
at(0, || check_function(3, -1.0));
at(0, || check_function(6, 1.0));
