// E4 on what was drawn: the probes read the evaluation stage's normal, interpolated over the
// drawn triangle (--aov normal), against the numerical normal of the lab on the CPU,
//     N(x, y) = normalize((F(x+ε,y) − F(x−ε,y)) / 2ε, (F(x,y+ε) − F(x,y−ε)) / 2ε, −1), ε = 0.01.
//
// The bound. The evaluation stage computes N at the triangle's vertices, corners of the grid
// cell (side h = 4/L) that holds the pixel's (x, y); the rasteriser blends them with weights
// λi ≥ 0 and the output is renormalised, so the drawn normal lies in the cone spanned by the
// corners' N(ci). The vectors within an angle α < 90° of N(x, y) form a convex cone, so the
// drawn normal is within max_i angle(N(x, y), N(ci)) of N(x, y), plus float32 slack (0.05°).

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

// The angle the drawn normal may be off at (x, y): the spread of the cell corners' normals.
fn cone_bound(x, y, n, level) {
    let h = 4.0 / level;
    let x0 = floor((x + 2.0) / h) * h - 2.0;
    let y0 = floor((y + 2.0) / h) * h - 2.0;
    let worst = 0.0;
    for c in [[x0, y0], [x0 + h, y0], [x0, y0 + h], [x0 + h, y0 + h]] {
        worst = max(worst, angle(n, lab_normal(c[0], c[1])));
    }
    worst + 0.05
}

// The worst ratio of the drawn normal's angle to its bound, over a grid of probes.
fn worst_ratio(level) {
    let worst = 0.0;
    let hits = 0;
    for py in [190, 260, 330, 400, 470] {
        for px in [270, 342, 414, 486, 558, 630] {
            let p = probe(px, py);
            if p.hit && abs(p.z) < 1.9 {
                hits += 1;
                let n = lab_normal(p.x, p.y);
                let off = angle(n, [p.nx, p.ny, p.nz]);
                worst = max(worst, off / cone_bound(p.x, p.y, n, level));
            }
        }
    }
    if hits < 10 { throw `only ${hits} probes hit the surface`; }
    worst
}

fn check_function(f) {
    set("function", f);
    let r = worst_ratio(64);
    assert(r <= 1.0, `function ${f}: a drawn normal is off by ${r} times its bound at level 64`);
}

set("camera_phi", 40);
set("tess_inner", 64);
set("tess_outer", 64);
// One closure per function: each stays within a call's operation limit.
at(0, || check_function(1));
at(0, || check_function(2));
at(0, || check_function(3));
at(0, || check_function(4));
at(0, || check_function(5));
at(0, || check_function(6));
// The bound has teeth: at level 2 the corners are 2 apart, and the level-64 bound no longer
// holds for the sombrero's drawn normals.
at(0, || {
    set("function", "sombrero");
    set("tess_inner", 2);
    set("tess_outer", 2);
    let coarse = worst_ratio(64);
    assert(coarse > 3.0, `level 2 should break the level-64 bound, yet reaches only ${coarse} of it`);
    assert(worst_ratio(2) <= 1.0, "level 2 keeps to its own bound");
});
