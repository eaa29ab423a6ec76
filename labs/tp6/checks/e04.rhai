// E4: the numerical normal N = normalize(((F(x+ε,y) − F(x−ε,y))/2ε, (F(x,y+ε) − F(x,y−ε))/2ε, −1)),
// ε = 0.01, on what was drawn. At level L the vertices sit on a grid of cells of side 4/L,
// each cell cut into two triangles along one diagonal or the other; a drawn point at (x, y)
// has its triangle's vertex normals blended with the same weights as its position, so the
// drawn normal is normalize(Σ λi N(ci)) for one of the two cuts of its cell (or, with the
// normal normalised only in the fragment stage, normalize(Σ λi G(ci)) of the unnormalised
// G). The check computes each on the CPU and takes the nearest: within 0.01° (float32 is
// ~0.001°), which also tells ε = 0.1 from ε = 0.01.
requirement("E4", "Numerical normals, normalised", 10);

// A number as a failure line shows it: 3 decimals.
fn r3(x) {
    (x * 1000.0).round() / 1000.0
}

// The lab's normal before normalisation: (∂F/∂x, ∂F/∂y, −1) by central differences.
fn lab_gradient(x, y) {
    let e = 0.01;
    let gx = (height(x + e, y) - height(x - e, y)) / (2.0 * e);
    let gy = (height(x, y + e) - height(x, y - e)) / (2.0 * e);
    [gx, gy, -1.0]
}

fn lab_normal(x, y) {
    unit(lab_gradient(x, y))
}

fn angle(a, b) {
    let la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    let lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    acos(clamp((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb), -1.0, 1.0)) * 180.0 / PI
}

fn unit(v) {
    let l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    [v[0] / l, v[1] / l, v[2] / l]
}

// The weights of p in the triangle a, b, c (2D), or [] when p is outside it.
fn weights(p, a, b, c) {
    let d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    let l0 = ((b[1] - c[1]) * (p[0] - c[0]) + (c[0] - b[0]) * (p[1] - c[1])) / d;
    let l1 = ((c[1] - a[1]) * (p[0] - c[0]) + (a[0] - c[0]) * (p[1] - c[1])) / d;
    let l2 = 1.0 - l0 - l1;
    if l0 < -1e-4 || l1 < -1e-4 || l2 < -1e-4 { [] } else { [l0, l1, l2] }
}

// The smallest angle between the drawn normal n and the blend of the lab normals over the
// triangles of either cut of (x, y)'s level-L cell that hold it: the vertices' normals
// blended normalised (normalised in the evaluation stage) or not (normalised only in the
// fragment stage), both correct.
fn nearest_blend(x, y, n, level) {
    let h = 4.0 / level;
    let x0 = floor((x + 2.0) / h) * h - 2.0;
    let y0 = floor((y + 2.0) / h) * h - 2.0;
    let c00 = [x0, y0];
    let c10 = [x0 + h, y0];
    let c01 = [x0, y0 + h];
    let c11 = [x0 + h, y0 + h];
    let best = 180.0;
    for t in [[c00, c10, c11], [c00, c11, c01], [c00, c10, c01], [c10, c11, c01]] {
        let l = weights([x, y], t[0], t[1], t[2]);
        if l.len() == 3 {
            let v = [0.0, 0.0, 0.0];
            let w = [0.0, 0.0, 0.0];
            for i in 0..3 {
                let g = lab_gradient(t[i][0], t[i][1]);
                let m = unit(g);
                for j in 0..3 {
                    v[j] += l[i] * m[j];
                    w[j] += l[i] * g[j];
                }
            }
            best = min(best, min(angle(unit(v), n), angle(unit(w), n)));
        }
    }
    best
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
                let off = nearest_blend(p.x, p.y, [p.nx, p.ny, p.nz], 64);
                assert(off <= 0.01,
                    `E4: function ${f}: at pixel (${px}, ${py}), world (${r3(p.x)}, ${r3(p.y)}), the normal is (${r3(p.nx)}, ${r3(p.ny)}, ${r3(p.nz)}), ${r3(off)}° from the numerical normal blended over its triangle (about (${r3(n[0])}, ${r3(n[1])}, ${r3(n[2])})): central differences of facteurZ·Fct with ε = 0.01, −1 in z, normalised?`);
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
