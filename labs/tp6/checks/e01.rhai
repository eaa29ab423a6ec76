// E1: the square is subdivided by the tessellation stages, at the levels of the keys.
// Counted on what was drawn: at equal levels L one patch is 2·L² triangles; with inner 16
// and outer 4 the outer ring differs from 2·16².
requirement("E1", "The square is subdivided by tessellation", 10);

at(0, || {
    for level in [1, 2, 7, 40, 64] {
        set("tess_inner", level);
        set("tess_outer", level);
        let n = get("primitives");
        assert(n == 2 * level * level,
            `E1: at inner = outer = ${level} the surface is ${n} triangles, expected 2·${level}² = ${2 * level * level}: are the levels read from uTessInner and uTessOuter?`);
    }
    set("tess_inner", 16);
    set("tess_outer", 4);
    let n = get("primitives");
    assert(n != 2 * 16 * 16 && n > 2 * 14 * 14,
        `E1: at inner 16, outer 4 the surface is ${n} triangles: are the outer levels set from uTessOuter (and the inner ones from uTessInner)?`);
});
