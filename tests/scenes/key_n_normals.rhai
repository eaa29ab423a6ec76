// Key n: the normals as colour (debug).
press("n");
screenshot("normals");
at(0, || {
    assert(get("show_normals"), "n shows the normals");
    set("camera_phi", 40);
    let p = probe(450, 300);
    assert(p.hit, "probe hits");
    // The colour encodes the normal: n*0.5 + 0.5.
    assert(abs(p.r - (p.nx * 0.5 + 0.5)) < 0.02 && abs(p.g - (p.ny * 0.5 + 0.5)) < 0.02,
        `colour (${p.r}, ${p.g}) is not the normal (${p.nx}, ${p.ny})`);
});
