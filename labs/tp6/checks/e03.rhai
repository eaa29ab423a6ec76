// E3: z = facteurZ·Fct(x, y), with (x, y) in [-2, 2]² after the model matrix. Checked on what
// was drawn: at level L the vertices sit on a grid of cells of side 4/L, and a drawn point is
// a blend of its triangle's vertices, so its z lies between the lowest and the highest
// facteurZ·Fct at the corners of its cell (height() gives facteurZ·Fct on the CPU).
requirement("E3", "Displacement by the functions Fct (key f)", 15);

// A number as a failure line shows it: 3 decimals.
fn r3(x) {
    (x * 1000.0).round() / 1000.0
}

// The range of height() over the corners of the level-L cell holding (x, y).
fn cell_range(x, y, level) {
    let h = 4.0 / level;
    let x0 = floor((x + 2.0) / h) * h - 2.0;
    let y0 = floor((y + 2.0) / h) * h - 2.0;
    let lo = 1e9;
    let hi = -1e9;
    for c in [[x0, y0], [x0 + h, y0], [x0, y0 + h], [x0 + h, y0 + h]] {
        let z = height(c[0], c[1]);
        lo = min(lo, z);
        hi = max(hi, z);
    }
    [lo, hi]
}

fn check_function(f, k) {
    set("function", f);
    set("z_scale", k);
    let hits = 0;
    let reach = 0.0;
    for py in [190, 260, 330, 400, 470] {
        for px in [270, 342, 414, 486, 558, 630] {
            let p = probe(px, py);
            if p.hit && abs(p.z) < 1.99 {
                hits += 1;
                reach = max(reach, max(abs(p.x), abs(p.y)));
                let r = cell_range(p.x, p.y, 64);
                let want = height(p.x, p.y);
                assert(p.z >= r[0] - 1e-3 && p.z <= r[1] + 1e-3,
                    `E3: function ${f}, facteurZ ${k}: at pixel (${px}, ${py}), world (${r3(p.x)}, ${r3(p.y)}), the surface is at z = ${r3(p.z)}, facteurZ·Fct gives ${r3(want)}: is z = uZScale·Fct(uFunction, p) taken after the model matrix?`);
            }
        }
    }
    assert(hits >= 10, `E3: function ${f}: only ${hits} of 30 probes near the middle of the frame hit the surface, which spans [-2, 2]²: is the model matrix applied to the corner before Fct?`);
    assert(reach > 1.2, `E3: function ${f}: the drawn square reaches only |x|, |y| = ${r3(reach)}, not [-2, 2]²: is the model matrix applied before Fct?`);
}

set("camera_phi", 40);
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || check_function(1, 1.0));
at(0, || check_function(2, -1.5));
at(0, || check_function(3, 1.0));
at(0, || check_function(4, 0.5));
at(0, || check_function(5, 1.0));
at(0, || check_function(6, -1.0));
