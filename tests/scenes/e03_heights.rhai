// E3 on what was drawn: the probes read the tessellated, clipped geometry (--aov position),
// so each height is the drawn triangle's z at the pixel, held to the chord error of the
// tessellation level.
//
// The bound. At equal levels L the evaluation stage puts vertices on a grid of cells of side
// h = 4/L (the square is 4 wide) and every triangle is half a cell. The drawn point is
// x = Σ λi xi over its triangle's vertices and z = Σ λi f(xi). Taylor at x:
//     f(xi) = f(x) + ∇f(x)·(xi − x) + ½ (xi − x)ᵀ H(ξi) (xi − x),
// with ξi in the cell, and Σ λi (xi − x) = 0, so
//     |z − f(x)| ≤ ½ M Σ λi |xi − x|²,    M = max over the cell of ‖H‖₂.
// Σ λi |xi − x|² is concave in x and 0 at the vertices; on a right triangle with legs h it
// peaks at the midpoint of the hypotenuse (the circumcentre), at h²/2. Hence
//     |z − f(x)| ≤ M h² / 4.
// ‖H‖₂ ≤ max(|fxx| + |fxy|, |fxy| + |fyy|) (Gershgorin). M is sampled from height() by central
// second differences on a 3×3 grid spanning the cell widened by half a cell on each side,
// then raised by 25% for what sampling can miss; float32 adds 2e-5.

fn hessian_norm(x, y, d) {
    let c = height(x, y);
    let fxx = (height(x + d, y) - 2.0 * c + height(x - d, y)) / (d * d);
    let fyy = (height(x, y + d) - 2.0 * c + height(x, y - d)) / (d * d);
    let fxy = (height(x + d, y + d) - height(x + d, y - d) - height(x - d, y + d)
        + height(x - d, y - d)) / (4.0 * d * d);
    max(abs(fxx) + abs(fxy), abs(fxy) + abs(fyy))
}

fn chord_bound(x, y, level) {
    let h = 4.0 / level;
    let x0 = floor((x + 2.0) / h) * h - 2.0;
    let y0 = floor((y + 2.0) / h) * h - 2.0;
    let m = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            m = max(m, hessian_norm(x0 - 0.5 * h + i * h, y0 - 0.5 * h + j * h, h / 8.0));
        }
    }
    1.25 * m * h * h / 4.0 + 2e-5
}

// The worst ratio |z − f(x, y)| / bound over a grid of probes, at `level` for the bound.
fn worst_ratio(level) {
    let worst = 0.0;
    let hits = 0;
    for py in [190, 260, 330, 400, 470] {
        for px in [270, 342, 414, 486, 558, 630] {
            let p = probe(px, py);
            // Near the clip planes the triangles are cut, and the cut is E2's to check.
            if p.hit && abs(p.z) < 1.99 {
                hits += 1;
                worst = max(worst, abs(p.z - height(p.x, p.y)) / chord_bound(p.x, p.y, level));
            }
        }
    }
    if hits < 10 { throw `only ${hits} probes hit the surface`; }
    worst
}

// One closure per function: each stays within a call's operation limit.
fn check_function(f) {
    for k in [1.0, -1.5, 0.5] {
        set("function", f);
        set("z_scale", k);
        let r = worst_ratio(64);
        assert(r <= 1.0, `function ${f}, z_scale ${k}: |z - k*Fct| reaches ${r} times the chord bound at level 64`);
    }
}

set("camera_phi", 40);
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || check_function(1));
at(0, || check_function(2));
at(0, || check_function(3));
at(0, || check_function(4));
at(0, || check_function(5));
at(0, || check_function(6));
// At level 2 the sombrero is visibly far from the surface: the drawn heights break the
// level-64 bound by far, and keep to their own, coarse one.
at(0, || {
    set("function", "sombrero");
    set("tess_inner", 2);
    set("tess_outer", 2);
    let coarse = worst_ratio(64);
    assert(coarse > 10.0, `level 2 should break the level-64 bound, yet reaches only ${coarse} of it`);
    let own = worst_ratio(2);
    assert(own <= 1.0, `level 2 breaks its own chord bound: ${own}`);
});
