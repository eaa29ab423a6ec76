// Deviation tessellation (docs/tessellation.md): each patch edge gets the fewest
// segments whose chords stay within tess_deviation pixels of the displaced curve on screen,
// and each inner level follows the two edges and the middle line that run its way.
// Key a: fixed → adaptive → deviation. tests/it/deviation.rs checks the counts against the
// CPU's levels.
fn wave(x, y) { 0.4 * sin(3.0 * x) }
fn egg_box(x, y) { 0.4 * sin(3.0 * x) + 0.4 * sin(3.0 * y) }
surface("wave", wave);
surface("egg_box", egg_box);
set("patches", 8);
press("a");
press("a");
at(0, || {
    assert(get("tess_mode") == "deviation", "a twice: deviation");
    // A flat square's edges are straight at any distance: level 1, two triangles per patch
    // (perspective spaces the samples unevenly, but only along the edge: no deviation).
    set("function", "flat");
    for d in [3, 5, 10, 30] {
        set("camera_dist", d);
        let n = get("primitives");
        assert(n == 2 * 64, `flat at ${d}: ${n} triangles, expected 2 per patch`);
    }
    set("camera_dist", 5);
});
at(0, || {
    // The wave bends along x only, so its edges along y are straight (level 1) and its
    // patches are cut one way: about 4 triangles per segment along x. The egg box bends
    // both ways, with the same profile along y: its patches are cut both ways, 2 triangles
    // per cell, so the wave needs well under half of its triangles.
    set("function", "wave");
    let wave = get("primitives");
    set("function", "egg_box");
    let egg = get("primitives");
    assert(wave > 2 * 64, `the wave is not flat: ${wave} triangles`);
    assert(2 * wave < egg, `wave ${wave}, egg box ${egg} triangles`);
});
at(0, || {
    // One patch: its edges run along the sombrero's brim, nearly straight, but the patch's
    // middle lines cross the peak, which needs the top level 64: the inner grid alone has
    // 2 (64 - 2)² triangles.
    set("function", "sombrero");
    set("patches", 1);
    let one = get("primitives");
    assert(one >= 2 * 62 * 62, `one patch: ${one} triangles, the peak inside was missed`);
    set("patches", 8);
});
at(0, || {
    set("function", "sombrero");
    let last = 1e12;
    let counts = [];
    for d in [4, 6, 10, 16, 30] {
        set("camera_dist", d);
        let n = get("primitives");
        counts.push(n);
        assert(n < last, `camera at ${d}: ${n} triangles, not fewer than nearer (${counts})`);
        last = n;
    }
    set("camera_dist", 10);
    set("tess_deviation", 1.0);
    let coarse = get("primitives");
    set("tess_deviation", 0.25);
    let fine = get("primitives");
    // A quarter of the deviation: each level ceil(sqrt(x)) becomes at most ceil(2 sqrt(x)),
    // at most twice, so the cells (2 triangles each) at most 4 ×, and the outer strips at
    // most 2 ×; and more, since the sombrero's edges are not all at level 1.
    assert(fine > coarse && fine <= 4 * coarse, `tess_deviation 1: ${coarse}, 0.25: ${fine} triangles`);
    // Stereo shares one set of levels: each eye draws what mono draws.
    set("stereo", "anaglyph");
    let both = get("primitives");
    assert(both == 2 * fine, `anaglyph ${both} triangles, mono ${fine}`);
    set("stereo", "mono");
});
set("function", "wave");
set("camera_dist", 5);
set("camera_phi", 50);
set("wireframe", true);
screenshot("deviation-wave-wireframe");
wait(0.1);
set("wireframe", false);
set("function", "sombrero");
set("camera_dist", 4.5);
set("camera_phi", 65);
set("view", "heat");
screenshot("deviation-heat-near");
wait(0.1);
set("camera_dist", 16);
screenshot("deviation-heat-far");
