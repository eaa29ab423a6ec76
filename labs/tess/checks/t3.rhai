// T3: deviation levels bound the chord's distance from the curve on screen.
//
// Counted: the script computes each line's level as the lab asks it (the curve's on-screen
// second differences over its 8 steps, as the shader takes them: in clip space, projected at
// the middle sample, which from project()'s pixel P and clip w is (w0 (P0 - P1) + w2 (P2 - P1))
// / w1), n = ceil(sqrt(d / (8 s² tol))) in 1..64, the inner levels from the edges and middle
// lines as the given code takes them, and the triangles those levels make. One patch on the
// sombrero: its middle lines cross the peak and outweigh its edges, which lie along the brim,
// so the inner levels, and the count, depend on this part's levels alone.
//
// Measured: the error at a drawn point is the on-screen distance between it and the CPU's
// surface point at the same (x, y). On a surface z = f(x, y), the drawn triangle's blend of
// its corners leaves f by at most ½ Σ λi |ci - p|² · |H| ≤ |H| (hu² + hv²) / 8 (λi the weights
// of p, hu, hv the cell's sides, |H| the largest curvature of f over it, in any direction).
// For a surface of revolution, the curvature in any direction is at most the largest along a
// line through the axis, which a middle line of the patch is; the levels keep |H| h² / 8
// within tol along each direction, so the drawn error inside the patch is at most 2 tol, to
// first order in the projection. The curvature the 8 samples see at the peak is less than
// the true one (a second difference over a step of ½ sees 0.8 of the sombrero's), and the
// perspective changes across a cell: the bound allowed is 2 tol / 0.8 × 1.25.
requirement("T3", "Deviation levels bound the chord's distance from the curve", 30);

fn r3(x) {
    round(x * 1000.0) / 1000.0
}

// The pixel of the displaced surface over world (x, y), with its clip w.
fn on_screen(x, y) {
    project(x, y, height(x, y))
}

// The level of the line from world (ax, ay) to (bx, by) before rounding, as the lab's
// deviationLevel asks it.
fn level(ax, ay, bx, by, tol) {
    let p = [];
    for k in 0..9 {
        let t = k / 8.0;
        p.push(on_screen(ax + (bx - ax) * t, ay + (by - ay) * t));
    }
    let d = 0.0;
    for k in 1..8 {
        let a = p[k - 1];
        let m = p[k];
        let b = p[k + 1];
        let dx = (a.w * (a.px - m.px) + b.w * (b.px - m.px)) / m.w;
        let dy = (a.w * (a.py - m.py) + b.w * (b.py - m.py)) / m.w;
        d = max(d, sqrt(dx * dx + dy * dy));
    }
    sqrt(d / (8.0 * tol / 64.0))
}

fn whole(level, slack) {
    clamp(ceil(level * (1.0 + slack)), 1.0, 64.0)
}

// The triangles of one quad patch with outer levels o and inner levels a (along u), b.
fn quad_triangles(o, a, b) {
    if o[0] == 1.0 && o[1] == 1.0 && o[2] == 1.0 && o[3] == 1.0 && a == 1.0 && b == 1.0 {
        return 2.0;
    }
    let a = max(a, 2.0) - 2.0;
    let b = max(b, 2.0) - 2.0;
    2.0 * a * b + o[0] + o[1] + o[2] + o[3] + 2.0 * a + 2.0 * b
}

// [lowest, highest] triangles of the one patch, and its levels [outer 0..3, middle u, v].
fn expected() {
    let tol = get("tess_deviation");
    let raw = [
        level(-2.0, -2.0, -2.0, 2.0, tol),
        level(-2.0, -2.0, 2.0, -2.0, tol),
        level(2.0, -2.0, 2.0, 2.0, tol),
        level(-2.0, 2.0, 2.0, 2.0, tol),
        level(-2.0, 0.0, 2.0, 0.0, tol),
        level(0.0, -2.0, 0.0, 2.0, tol),
    ];
    let counts = [];
    for slack in [-1e-3, 1e-3] {
        let l = [];
        for x in raw {
            l.push(whole(x, slack));
        }
        let o = [l[0], l[1], l[2], l[3]];
        counts.push(quad_triangles(o, max(max(l[1], l[3]), l[4]), max(max(l[0], l[2]), l[5])));
    }
    [counts[0], counts[1], raw]
}

// The worst error over a window of pixels around the peak (where the curvature is largest)
// and a coarse grid over the patch's inside (its edge strips follow the brim's edge levels):
// [error in pixels, pixel x, y, the drawn point, the CPU's z there].
fn worst_error() {
    let peak = on_screen(0.0, 0.0);
    let cx = floor(peak.px);
    let cy = floor(peak.py);
    let pixels = [];
    for dy in range(-30, 31, 2) {
        for dx in range(-30, 31, 2) {
            pixels.push([cx + dx, cy + dy]);
        }
    }
    for py in range(150, 560, 14) {
        for px in range(150, 760, 14) {
            pixels.push([px, py]);
        }
    }
    let worst = [0.0];
    for q in pixels {
        let p = probe(q[0] + 0.5, q[1] + 0.5);
        if p.hit && abs(p.x) < 1.4 && abs(p.y) < 1.4 {
            let z = height(p.x, p.y);
            let a = project(p.x, p.y, p.z);
            let b = project(p.x, p.y, z);
            let err = sqrt((a.px - b.px) ** 2 + (a.py - b.py) ** 2);
            if err > worst[0] {
                worst = [err, q[0], q[1], p, z];
            }
        }
    }
    worst
}

fn hint() {
    "is each line's level the fewest segments n, in 1..64, whose chords stay within uTessDeviation pixels: d the largest on-screen second difference of the EDGE_STEPS + 1 samples (in clip space, (dd.xy - ndc·dd.w) / w · ½ uLevelViewport at the middle sample), n = ceil(sqrt(d / (8 s² uTessDeviation)))?"
}

fn scene_name() {
    `tess_deviation ${get("tess_deviation")}, camera at distance ${get("camera_dist")}`
}

// The drawn triangles against the CPU's levels; the count.
fn check_count() {
    let e = expected();
    let drawn = get("primitives");
    assert(drawn >= e[0] && drawn <= e[1],
        `T3: ${scene_name()}: ${drawn} triangles drawn, the lines' deviation levels give ${e[0]}..${e[1]} (edges u = 0, v = 0, u = 1, v = 1 and middle lines v = ½, u = ½ before rounding: ${e[2].map(|x| r3(x))}): ${hint()}`);
    drawn
}

// The drawn surface within the bound of the header.
fn check_error() {
    let tol = get("tess_deviation");
    let bound = 2.0 * tol / 0.8 * 1.25;
    let w = worst_error();
    let p = w[3];
    assert(w[0] <= bound,
        `T3: ${scene_name()}: at pixel (${w[1]}, ${w[2]}) the surface is drawn at (${r3(p.x)}, ${r3(p.y)}, ${r3(p.z)}), the CPU's surface there is at z = ${r3(w[4])}: ${r3(w[0])} pixels apart on screen, more than ${r3(bound)} (about 2 × tess_deviation inside a triangle whose lines keep within it): ${hint()}`);
}

set("decorations", false);
set("tess_mode", "deviation");
set("function", "sombrero");
set("patches", 1);
set("z_scale", 0.5);
set("camera_phi", 50);

at(0, || {
    set("tess_deviation", 1.0);
    let coarse = check_count();
    set("tess_deviation", 0.25);
    let fine = check_count();
    assert(fine > coarse,
        `T3: tess_deviation 1 then 0.25 drew ${coarse} then ${fine} triangles: a smaller tolerance must need more segments`);
});
at(0, || {
    set("tess_deviation", 0.25);
    check_error();
});
at(0, || {
    set("tess_deviation", 1.0);
    check_error();
});
// Nearer: the same tolerance in pixels needs higher levels.
at(0, || {
    set("camera_dist", 6);
    set("tess_deviation", 0.5);
    check_count();
    check_error();
});
