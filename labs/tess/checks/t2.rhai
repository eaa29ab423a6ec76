// T2: shared edges agree, so the surface has no crack at the seams between patches.
// Two patches that share an edge draw it as two chains of chords of the same curve: at the
// same level the chains are the same and the seam is closed; at different levels they part
// wherever the curve bends, and the background shows through between them. The script walks
// every seam between the 4×4 patches, away from the square's rim, and at each step probes a
// line of pixels across it, centred on the pixel of the CPU's surface there (project() and
// height()). A crack is a pixel of background between two pixels of surface on that line that
// lie on either side of the seam, near each other on the surface (within 0.25 world units,
// where a line of a few pixels spans about 0.05): the drawn chords may sit a few pixels off
// the CPU's curve at these coarse levels, and the line reaches past the square's silhouette
// or a bump's, but there the background lies outside the surface, not between two of its
// neighbouring points.
requirement("T2", "Shared edges agree (no cracks)", 30);

fn r2(x) {
    round(x * 100.0) / 100.0
}

// Whether a drawn point lies away from the square's rim, where the rim's own chords make
// notches in the silhouette that are no crack.
fn inside(p) {
    abs(p.x) < 1.8 && abs(p.y) < 1.8
}

// The first crack on the seam from world (ax, ay) to (bx, by), probing across it in the
// direction of world (dx, dy) (one axis), or "": and how many probes ran.
fn seam(ax, ay, bx, by, dx, dy, what) {
    let probes = 0;
    let steps = 80;
    let half = 8;
    for k in 0..(steps + 1) {
        let x = ax + (bx - ax) * k / steps;
        let y = ay + (by - ay) * k / steps;
        let p = project(x, y, height(x, y));
        let q = project(x + dx, y + dy, height(x + dx, y + dy));
        let l = sqrt((q.px - p.px) ** 2 + (q.py - p.py) ** 2);
        let ux = (q.px - p.px) / l;
        let uy = (q.py - p.py) / l;
        // The last hit before the gap, on this side of the seam, and the gap's first pixel.
        let before = ();
        let gap = ();
        for s in -half..(half + 1) {
            let px = p.px + s * ux;
            let py = p.py + s * uy;
            let hit = probe(px, py);
            probes += 1;
            if !hit.hit {
                if gap == () && before != () {
                    gap = [px, py];
                }
                continue;
            }
            if gap != () {
                let side = (hit.x - x) * dx + (hit.y - y) * dy;
                let was = (before.x - x) * dx + (before.y - y) * dy;
                let apart = sqrt((hit.x - before.x) ** 2 + (hit.y - before.y) ** 2);
                if side * was < 0.0 && apart < 0.25 && inside(before) && inside(hit) {
                    return [probes, `T2: ${what}: at pixel (${floor(gap[0])}, ${floor(gap[1])}), on the seam at world (${r2(x)}, ${r2(y)}), the background shows between the surface at (${r2(before.x)}, ${r2(before.y)}) and at (${r2(hit.x)}, ${r2(hit.y)}): a crack, where two patches level their shared edge differently. Does invocation i level the edge of gl_TessLevelOuter[i] (0: u = 0, 1: v = 0, 2: u = 1, 3: v = 1), from the same two corners in the same order as the neighbour that shares it?`];
                }
                gap = ();
            }
            before = hit;
        }
    }
    [probes, ""]
}

// The scene as a failure's line names it.
fn label() {
    let knob = if get("tess_mode") == "adaptive" {
        `tess_pixels ${get("tess_pixels")}`
    } else {
        `tess_deviation ${get("tess_deviation")}`
    };
    `${get("tess_mode")} levels, ${knob}, camera θ ${get("camera_theta")} at distance ${get("camera_dist")}`
}

// The seam k of the n×n patches (k in 1..n-1): the line x = const (along y) or y = const.
fn no_crack_at(k, along_y) {
    let what = label();
    let c = -2.0 + k * 4.0 / get("patches");
    let r = if along_y {
        seam(c, -1.7, c, 1.7, 0.05, 0.0, what)
    } else {
        seam(-1.7, c, 1.7, c, 0.0, 0.05, what)
    };
    if r[1] != "" {
        assert(false, r[1]);
    } else {
        assert(r[0] > 1000, `T2: ${what}: only ${r[0]} probes ran`);
    }
}

set("decorations", false);
set("function", "sombrero");
set("patches", 4);
set("camera_phi", 35);

// Coarse adaptive levels (long target edges) leave long chords, so levels that disagree part
// visibly; the camera looks at two other sides of the square in the second view. Each seam is
// checked in a closure of its own (a closure's work is bounded).
set("tess_mode", "adaptive");
set("tess_pixels", 32);
at(0, || no_crack_at(1, true));
at(0, || no_crack_at(2, true));
at(0, || no_crack_at(3, true));
at(0, || no_crack_at(1, false));
at(0, || no_crack_at(2, false));
at(0, || no_crack_at(3, false));
wait(0.1);
set("tess_pixels", 24);
set("camera_theta", 30);
set("camera_dist", 7);
at(0, || no_crack_at(1, true));
at(0, || no_crack_at(2, true));
at(0, || no_crack_at(3, true));
at(0, || no_crack_at(1, false));
at(0, || no_crack_at(2, false));
at(0, || no_crack_at(3, false));
