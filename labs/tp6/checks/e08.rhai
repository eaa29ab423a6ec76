// E8: displacement by a texture (key t): z = facteurZ·(r + g + b)/30 of the texel at
// ((x + 2)/4, (y + 2)/4), read at level 0. On what was drawn: at level L the vertices sit on
// a grid of cells of side 4/L, each cell cut into two triangles along one diagonal or the
// other, and a drawn point is its triangle's vertices blended with the weights of its (x, y)
// (the evaluation stage's outputs are interpolated, on any rasteriser, wherever it puts the
// vertices on screen). So its z is the blend of height() (the texture sampled on the CPU as
// GL_LINEAR samples level 0) at its triangle's corners, for one of the two cuts of its cell:
// relief draws it within float rounding (a few 1e-6), and so does a GPU that puts every
// vertex 0.9 pixel away. The bound, facteurZ·(3/30)·(2/256), is what another GPU's bilinear
// weights, kept to 1/256 of a texel in each direction, can move a corner by when the texel
// beside it differs by all 255 levels in r, g and b. Read at level 1 (the 2×2 texels
// averaged), the corners move by up to 15 times the bound on texture 4 (diamonds: sharp
// edges) and by about twice it on texture 9; a sum divided by 3, or the texture read at the
// point itself, move them by far more.
requirement("E8", "Displacement by a texture (key t)", 10);

// A number as a failure line shows it: 3 decimals (4 for the small differences).
fn r3(x) {
    (x * 1000.0).round() / 1000.0
}

fn r4(x) {
    (x * 10000.0).round() / 10000.0
}

// The weights of p in the triangle a, b, c (2D), or [] when p is outside it.
fn weights(p, a, b, c) {
    let d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    let l0 = ((b[1] - c[1]) * (p[0] - c[0]) + (c[0] - b[0]) * (p[1] - c[1])) / d;
    let l1 = ((c[1] - a[1]) * (p[0] - c[0]) + (a[0] - c[0]) * (p[1] - c[1])) / d;
    let l2 = 1.0 - l0 - l1;
    if l0 < -1e-4 || l1 < -1e-4 || l2 < -1e-4 { [] } else { [l0, l1, l2] }
}

// Of the blends of height() at the corners of the triangles of either cut of (x, y)'s
// level-64 cell that hold (x, y), the one nearest z.
fn nearest_blend(x, y, z) {
    let h = 4.0 / 64;
    let x0 = floor((x + 2.0) / h) * h - 2.0;
    let y0 = floor((y + 2.0) / h) * h - 2.0;
    let c00 = [x0, y0, height(x0, y0)];
    let c10 = [x0 + h, y0, height(x0 + h, y0)];
    let c01 = [x0, y0 + h, height(x0, y0 + h)];
    let c11 = [x0 + h, y0 + h, height(x0 + h, y0 + h)];
    let best = 1e9;
    for t in [[c00, c10, c11], [c00, c11, c01], [c00, c10, c01], [c10, c11, c01]] {
        let l = weights([x, y], t[0], t[1], t[2]);
        if l.len() == 3 {
            let b = l[0] * t[0][2] + l[1] * t[1][2] + l[2] * t[2][2];
            if abs(z - b) < abs(z - best) {
                best = b;
            }
        }
    }
    best
}

// The probed pixel whose drawn z is furthest beyond the bound from its blend, as a failure
// line, or "" when every one is within it.
fn check_texture(t) {
    set("displace_texture", t);
    let bound = abs(get("z_scale")) * (3.0 / 30.0) * (2.0 / 256.0);
    let hits = 0;
    let reach = 0.0;
    let over = 0.0;
    let line = "";
    for py in range(200, 441, 40) {
        for px in range(250, 651, 40) {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                reach = max(reach, abs(height(p.x, p.y)));
                let want = nearest_blend(p.x, p.y, p.z);
                if abs(p.z - want) - bound > over {
                    over = abs(p.z - want) - bound;
                    line = `E8: texture ${t}: at pixel (${px}, ${py}), world (${r3(p.x)}, ${r3(p.y)}), the surface is at z = ${r4(p.z)}, facteurZ·(r+g+b)/30 blended over its triangle's corners gives ${r4(want)}: the texel at ((x+2)/4, (y+2)/4), read with textureLod at level 0, divided by 30?`;
                }
            }
        }
    }
    if hits < 60 { return `E8: texture ${t}: only ${hits} probes hit the surface`; }
    if reach <= 0.1 { return `E8: texture ${t}: the texture hardly displaces anything here (${r3(reach)})`; }
    line
}

set("camera_phi", 45);
set("z_scale", 4);
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || {
    press("t");
    assert(get("displace_texture") == 1 && get("function") == 0, "E8: t selects texture 1 and turns the function off");
});
at(0, || {
    let line = check_texture(1);
    assert(line == "", line);
});
at(0, || {
    let line = check_texture(4);
    assert(line == "", line);
});
at(0, || {
    let line = check_texture(5);
    assert(line == "", line);
});
at(0, || {
    let line = check_texture(9);
    assert(line == "", line);
});
