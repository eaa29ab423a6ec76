// Right button: the nearest light goes under the cursor, keeping its depth; middle drag
// moves the selected light in depth only.
set("function", 0);
set("camera_phi", 35);
click("right", 700, 200);
screenshot("light-at-cursor");
at(0, || {
    let p = probe(700, 200);
    // The light spheres are drawn in (1, 1, 0.5), not part of the surface.
    assert(!p.hit, "the light sphere, not the surface, is under the cursor");
    assert(p.r > 0.6 && p.g > 0.6 && p.b < p.r, `a yellow light sphere is under the cursor: (${p.r}, ${p.g}, ${p.b})`);
    assert(get("light") == 1, "the right-hand light is the nearest to (700, 200)");
    let before = probe(450, 400);
    drag("middle", 0, -60);
    let after = probe(450, 400);
    assert(abs(before.r - after.r) > 0.005, "moving the light in depth changes the shading");
});
