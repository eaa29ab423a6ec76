// E5 and key p: two Blinn-Phong lights, positional (w = 1) or directional (w = 0).
screenshot("positional");
press("p");
screenshot("directional");
at(0, || assert(!get("light_positional"), "p makes the lights directional"));
wait(0.1);
press("p");
screenshot("positional-again", #{min_score: 0.999});
at(0.1, || {
    assert(get("light_positional"), "p again makes them positional");
    // A directional light lights the flat square evenly; a positional one does not.
    set("function", 0);
    set("camera_phi", 30);
    let near = probe(450, 250);
    let far = probe(450, 450);
    press("p");
    let dnear = probe(450, 250);
    let dfar = probe(450, 450);
    assert(near.hit && far.hit, "the probes are on the square");
    assert(abs(dnear.r - dfar.r) < abs(near.r - far.r),
        `directional light is more even: ${dnear.r} vs ${dfar.r}, positional ${near.r} vs ${far.r}`);
});
