// E6: the direction to the viewer: the camera's real position with a local viewer (key w),
// else the constant (0, 0, 1). On what was drawn: the drawn colour against Blinn-Phong
// computed on the CPU (shade()) with that viewer, from the drawn point and normal, under
// the bound of checks/e05.rhai (2.5 levels plus the specular's slope times 2e-4 of N·H). A
// viewer of the wrong kind moves the highlights by more.
requirement("E6", "Local viewer or the direction (0, 0, 1)", 5);

size(450, 300);
set("tess_inner", 64);
set("tess_outer", 64);
set("decorations", false);
set("function", 3);

// How a failure line shows a colour (0-255) and a point (3 decimals).
fn levels(r, g, b) {
    `(${(r * 255.0).round().to_int()}, ${(g * 255.0).round().to_int()}, ${(b * 255.0).round().to_int()})`
}

fn point(p) {
    `(${(p.x * 1000.0).round() / 1000.0}, ${(p.y * 1000.0).round() / 1000.0}, ${(p.z * 1000.0).round() / 1000.0})`
}

fn worst(state, hint) {
    let hits = 0;
    let over = 0.0;
    let line = "";
    for py in range(8, 300, 14) {
        for px in range(8, 450, 14) {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                let s = shade(p);
                let bound = 2.5 / 255.0 + s.slope * 2e-4;
                let off = max(abs(p.r - s.r), max(abs(p.g - s.g), abs(p.b - s.b)));
                if off - bound > over {
                    over = off - bound;
                    line = `E6: ${state}: at pixel (${px}, ${py}), world ${point(p)}, the colour is ${levels(p.r, p.g, p.b)} of 255, Blinn-Phong with this viewer gives ${levels(s.r, s.g, s.b)}: ${hint}`;
                }
            }
        }
    }
    if hits < 200 { return `E6: ${state}: only ${hits} probes hit the surface`; }
    line
}

at(0, || {
    set("local_viewer", true);
    let line = worst("a local viewer (key w)",
        "with uLocalViewer, V is the direction to the eye, toEye = normalize(-posEye), not (0, 0, 1)?");
    assert(line == "", line);
});
at(0, || {
    set("local_viewer", false);
    let line = worst("an infinite viewer",
        "without uLocalViewer, V is the constant (0, 0, 1), not the direction to the eye?");
    assert(line == "", line);
});
