// E12: stereo, anaglyph or double (key s): each eye draws the surface, so twice the
// triangles of mono, and the surface is seen.
requirement("E12", "Stereo: anaglyph and double", 5);

at(0, || {
    set("tess_inner", 8);
    set("tess_outer", 8);
    let mono = get("primitives");
    press("s");
    assert(get("stereo") == "anaglyph", "E12: one s gives anaglyph");
    assert(get("primitives") == 2 * mono, `E12: anaglyph draws ${get("primitives")} triangles, twice mono's ${mono} expected`);
    assert(probe(450, 305).hit, "E12: the surface is drawn in anaglyph");
    press("s");
    assert(get("stereo") == "double", "E12: two give double");
    assert(get("primitives") == 2 * mono, `E12: double draws ${get("primitives")} triangles, twice mono's ${mono} expected`);
    press("s");
    assert(get("stereo") == "mono", "E12: three give mono again");
});
