// Adaptive tessellation (docs/tessellation.md): each patch edge's level is its
// length on screen divided by tess_pixels, so the triangle count falls as the camera moves
// away, and rises as tess_pixels shrinks. Key a: fixed → adaptive → deviation → fixed.
set("function", "sombrero");
set("patches", 8);
press("a");
at(0, || {
    assert(get("tess_mode") == "adaptive", "a turns adaptive on");
    let last = 1e12;
    let counts = [];
    for d in [4, 6, 10, 16, 30] {
        set("camera_dist", d);
        let n = get("primitives");
        counts.push(n);
        assert(n < last, `camera at ${d}: ${n} triangles, not fewer than nearer (${counts})`);
        last = n;
    }
    // Far away every edge reaches the smallest level, 1: two triangles per patch.
    set("camera_dist", 1000);
    let far = get("primitives");
    assert(far == 2 * 64, `camera at 1000: ${far} triangles, expected 2 per patch`);
});
at(0, || {
    set("camera_dist", 10);
    set("tess_pixels", 16);
    let coarse = get("primitives");
    set("tess_pixels", 4);
    let fine = get("primitives");
    // A quarter of the edge length: each level ceil(len / 4) is at most 4 × ceil(len / 16),
    // so at most 16 × the triangles (a little more where the outer rings join the inner
    // grid), and more than 4 × unless every edge were already at level 1.
    assert(fine > 4 * coarse && fine < 20 * coarse, `tess_pixels 16: ${coarse}, 4: ${fine} triangles`);
    set("tess_pixels", 8);
});
at(0, || {
    // Stereo shares one set of levels: each eye draws what mono draws.
    let mono = get("primitives");
    set("stereo", "anaglyph");
    let both = get("primitives");
    assert(both == 2 * mono, `anaglyph ${both} triangles, mono ${mono}`);
    set("stereo", "mono");
});
screenshot("adaptive-sombrero");
wait(0.1);
set("wireframe", true);
screenshot("adaptive-wireframe");
wait(0.1);
set("wireframe", false);
set("camera_dist", 4);
set("camera_phi", 70);
set("view", "heat");
screenshot("adaptive-heat-near");
wait(0.1);
press("a");
press("a");
at(0, || assert(get("tess_mode") == "fixed", "a twice more: deviation, then fixed"));
screenshot("fixed-heat-near");
