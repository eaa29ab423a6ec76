// E8: displacement by a texture (key t): z = facteurZ·(r + g + b)/30 of the texel at
// ((x + 2)/4, (y + 2)/4). On what was drawn, as in E3: a drawn z lies between the lowest and
// highest heights at its level-64 cell's corners (height() samples the texture on the CPU).
requirement("E8", "Displacement by a texture (key t)", 10);

// A number as a failure line shows it: 3 decimals.
fn r3(x) {
    (x * 1000.0).round() / 1000.0
}

fn cell_range(x, y) {
    let h = 4.0 / 64;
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

fn check_texture(t) {
    set("displace_texture", t);
    let hits = 0;
    let reach = 0.0;
    for py in [200, 280, 360, 440] {
        for px in [250, 350, 450, 550, 650] {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                let want = height(p.x, p.y);
                reach = max(reach, abs(want));
                let r = cell_range(p.x, p.y);
                assert(p.z >= r[0] - 2e-3 && p.z <= r[1] + 2e-3,
                    `E8: texture ${t}: at pixel (${px}, ${py}), world (${r3(p.x)}, ${r3(p.y)}), the surface is at z = ${r3(p.z)}, facteurZ·(r+g+b)/30 gives ${r3(want)}: the texel at ((x+2)/4, (y+2)/4), divided by 30?`);
            }
        }
    }
    assert(hits >= 12, `E8: texture ${t}: only ${hits} probes hit the surface`);
    assert(reach > 0.1, `E8: texture ${t}: the texture hardly displaces anything here (${r3(reach)})`);
}

set("camera_phi", 45);
set("z_scale", 4);
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || {
    press("t");
    assert(get("displace_texture") == 1 && get("function") == 0, "E8: t selects texture 1 and turns the function off");
});
at(0, || check_texture(1));
at(0, || check_texture(5));
at(0, || check_texture(9));
