// E7: the texture covers the square once: textureCoord(x, y) = ((x + 2)/4, (y + 2)/4), (0, 0)
// at the corner (-2, -2) and (1, 1) at (2, 2). Read as it was drawn (probe's u, v: the
// coordinates textureCoord gives each drawn point), against the drawn point's own (x, y):
// both come from the same interpolated (x, y), so a right mapping agrees to float rounding
// (1e-7), and 1e-4 leaves room for any way of writing it.
requirement("E7", "Texture coordinates: each texture once over the square", 10);

// A number as a failure line shows it: 3 decimals.
fn r3(x) {
    (x * 1000.0).round() / 1000.0
}

size(200, 200);
set("function", 0);
set("camera_phi", 20);
set("camera_dist", 14);
at(0, || {
    let hits = 0;
    let low = [1.0, 1.0];
    let high = [0.0, 0.0];
    for py in [10, 45, 80, 115, 150, 190] {
        for px in [10, 45, 80, 115, 150, 190] {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                let u = (p.x + 2.0) / 4.0;
                let v = (p.y + 2.0) / 4.0;
                low = [min(low[0], u), min(low[1], v)];
                high = [max(high[0], u), max(high[1], v)];
                assert(abs(p.u - u) < 1e-4 && abs(p.v - v) < 1e-4,
                    `E7: at pixel (${px}, ${py}), the point (${r3(p.x)}, ${r3(p.y)}) is given texture coordinates (${r3(p.u)}, ${r3(p.v)}), expected ((x + 2)/4, (y + 2)/4) = (${r3(u)}, ${r3(v)}): (0, 0) at the corner (-2, -2), (1, 1) at (2, 2)?`);
            }
        }
    }
    assert(hits >= 12, `E7: only ${hits} of 36 probes hit the square`);
    // The probes span most of the square, so a mapping right only near one point fails.
    assert(high[0] - low[0] > 0.6 && high[1] - low[1] > 0.6,
        `E7: the probes cover only u in [${r3(low[0])}, ${r3(high[0])}], v in [${r3(low[1])}, ${r3(high[1])}]`);
});
