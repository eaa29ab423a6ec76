// E5: Blinn-Phong with both lights, positional or directional (key p). On the flat square a
// positional light lights the near and the far side unevenly, a directional one evenly; and
// the lit pictures, finely tessellated so any correct per-pixel or per-vertex lighting agrees
// with them, match the reference's.
requirement("E5", "Blinn-Phong lighting, positional and directional", 15);

size(450, 300);
tolerance(#{min_score: 0.97, pixel_threshold: 0.1, max_bad_fraction: 0.01});
set("tess_inner", 64);
set("tess_outer", 64);
at(0, || {
    set("function", 0);
    set("camera_phi", 30);
    let near = probe(225, 120);
    let far = probe(225, 225);
    press("p");
    let dnear = probe(225, 120);
    let dfar = probe(225, 225);
    press("p");
    assert(near.hit && far.hit, "E5: the probes are on the square");
    let spread = abs(near.r - far.r);
    assert(spread > 0.01,
        `E5: a positional light lights the square evenly (red ${near.r} near, ${far.r} far): is the light direction taken from the light to the point (w = 1)?`);
    assert(abs(dnear.r - dfar.r) < spread,
        `E5: a directional light is not more even than a positional one (${dnear.r} vs ${dfar.r}, positional ${near.r} vs ${far.r}): with w = 0 the direction is the light's own?`);
});
set("function", 3);
screenshot("positional");
press("p");
screenshot("directional");
