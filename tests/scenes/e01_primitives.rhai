// E1, counted by the GPU: equal inner and outer levels L give 2·L² triangles per eye (the
// quad domain is an L×L grid of cells, two triangles each), whatever the function or the
// clip planes cut, read with get("primitives") (a GL_PRIMITIVES_GENERATED query).
fn check_levels(eyes) {
    for level in [1, 2, 7, 40, 64] {
        set("tess_inner", level);
        set("tess_outer", level);
        let n = get("primitives");
        assert(n == eyes * 2 * level * level, `level ${level}, ${eyes} eye(s): ${n} triangles, expected ${eyes * 2 * level * level}`);
    }
}
set("z_scale", 5);
at(0, || check_levels(1));
at(0, || {
    set("stereo", "anaglyph");
    check_levels(2);
});
at(0, || {
    // Unequal levels: the outer ring differs from the inner grid.
    set("tess_inner", 16);
    set("tess_outer", 4);
    let n = get("primitives");
    assert(n != 2 * 16 * 16 && n > 2 * 14 * 14, `inner 16, outer 4: ${n} triangles`);
});
