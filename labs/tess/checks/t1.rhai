// T1: adaptive levels from each edge's length on screen, checked by the triangles drawn.
// The script computes the levels as the lab asks them: each patch edge's length on screen is
// the displaced curve between its corners followed in 8 straight pieces (project() gives a
// world point's pixel, height() the CPU's surface), its level that length over tess_pixels in
// 1..64, and each inner level the largest of the patch's four. The tessellator rounds each
// level up to a whole number (equal spacing), and a quad patch with outer levels o0..o3 and
// inner levels (A, B) is 2(A-2)(B-2) + Σo + 2(A-2) + 2(B-2) triangles (2 when all are 1).
// The GPU's floats may round a level that lies within 1e-3 of a whole number either way, so
// the script takes the lowest and the highest count over that slack, and the drawn count must
// lie between them.
requirement("T1", "Adaptive levels from each edge's length on screen", 40);


// The pixel of the displaced surface over world (x, y).
fn on_screen(x, y) {
    project(x, y, height(x, y))
}

// The length on screen of the displaced curve from world (ax, ay) to (bx, by), in 8 pieces.
fn screen_length(ax, ay, bx, by) {
    let len = 0.0;
    let prev = on_screen(ax, ay);
    for k in 1..9 {
        let t = k / 8.0;
        let next = on_screen(ax + (bx - ax) * t, ay + (by - ay) * t);
        len += sqrt((next.px - prev.px) ** 2 + (next.py - prev.py) ** 2);
        prev = next;
    }
    len
}

// A level as the tessellator rounds it, nudged by `slack` first.
fn whole(level, slack) {
    clamp(ceil(level + slack), 1.0, 64.0)
}

fn quad_triangles(o, inner) {
    if o.all(|l| l == 1.0) && inner == 1.0 {
        return 2.0;
    }
    let a = max(inner, 2.0) - 2.0;
    2.0 * a * a + o.reduce(|sum, l| sum + l, 0.0) + 4.0 * a
}

// [lowest, highest] triangles of the scene, over the rounding slack, and the levels of the
// patch with the longest edge (for the failure's line).
fn expected() {
    let n = get("patches");
    let pixels = get("tess_pixels");
    let side = 4.0 / n;
    let lo = 0.0;
    let hi = 0.0;
    let top = [];
    let longest = 0.0;
    for j in 0..n {
        for i in 0..n {
            let x0 = -2.0 + i * side;
            let y0 = -2.0 + j * side;
            let x1 = x0 + side;
            let y1 = y0 + side;
            // Outer 0 is the edge u = 0 (x = x0), 1 is v = 0, 2 is u = 1, 3 is v = 1.
            let len = [
                screen_length(x0, y0, x0, y1),
                screen_length(x0, y0, x1, y0),
                screen_length(x1, y0, x1, y1),
                screen_length(x0, y1, x1, y1),
            ];
            let levels = [];
            for l in len {
                levels.push(clamp(l / pixels, 1.0, 64.0));
            }
            for l in len {
                if l > longest {
                    longest = l;
                    top = levels;
                }
            }
            for slack in [-1e-3, 1e-3] {
                let o = [];
                for l in levels {
                    o.push(whole(l, slack));
                }
                let inner = max(max(o[0], o[1]), max(o[2], o[3]));
                let count = quad_triangles(o, inner);
                if slack < 0.0 { lo += count } else { hi += count }
            }
        }
    }
    [lo, hi, top]
}

fn r2(x) {
    (x * 100.0).round() / 100.0
}

fn check_counts(what) {
    let drawn = get("primitives");
    let e = expected();
    let hint = "is each edge's level its on-screen length (the displaced curve from a to b in EDGE_STEPS pieces, in pixels: clip.xy / w · ½ uLevelViewport) over uTessPixels, within 1..64?";
    assert(drawn >= e[0] && drawn <= e[1],
        `T1: ${what}: ${drawn} triangles drawn, the edges' lengths on screen give ${e[0]}..${e[1]} (the longest edge's patch has levels ${e[2].map(|l| r2(l))} before rounding): ${hint}`);
    drawn
}

set("decorations", false);
set("tess_mode", "adaptive");
set("function", "sombrero");
set("camera_phi", 50);

// Several views and targets, 4×4 patches: every patch's count follows its own edges.
at(0, || {
    set("patches", 4);
    for view in [[10.0, -90.0, 8.0], [6.0, -60.0, 16.0], [4.0, 30.0, 4.0]] {
        set("camera_dist", view[0]);
        set("camera_theta", view[1]);
        set("tess_pixels", view[2]);
        check_counts(`camera at distance ${view[0]}, θ ${view[1]}, tess_pixels ${view[2]}`);
    }
});

// One patch whose edges bend over the sombrero's brim, seen close: a chord from corner to
// corner would be shorter than the curve the pieces follow.
at(0, || {
    set("patches", 1);
    set("z_scale", 1.5);
    set("camera_dist", 5);
    set("tess_pixels", 6);
    check_counts("one patch at distance 5, tess_pixels 6, facteurZ 1.5");
});

// Nearer, more triangles; shorter target edges, more triangles.
at(0, || {
    set("patches", 4);
    set("tess_pixels", 8);
    set("camera_dist", 12);
    let far = check_counts("camera at distance 12, tess_pixels 8");
    set("camera_dist", 6);
    let near = check_counts("camera at distance 6, tess_pixels 8");
    assert(near > far,
        `T1: moving the camera from distance 12 to 6 drew ${far} then ${near} triangles: nearer edges are longer on screen, so their levels must rise`);
    set("tess_pixels", 4);
    let fine = get("primitives");
    assert(fine > near,
        `T1: tess_pixels 8 then 4 drew ${near} then ${fine} triangles: a shorter target length must give higher levels`);
});
