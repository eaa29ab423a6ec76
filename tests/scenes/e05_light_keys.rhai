// E5 keys: HOME selects the other light; UP/DOWN, LEFT/RIGHT and PAGEUP/PAGEDOWN move it.
set("function", 0);
set("camera_phi", 35);
screenshot("start");
at(0, || {
    assert(get("light") == 0, "light 0 is selected at start");
    press("HOME");
    assert(get("light") == 1, "HOME selects light 1");
    press("HOME");
    assert(get("light") == 0, "HOME again selects light 0");
    // The lit spot moves with the light: probe the flat square before and after.
    let before = probe(300, 330);
    for n in 0..8 { press("DOWN"); press("RIGHT"); }
    let after = probe(300, 330);
    assert(before.hit && after.hit, "probes hit the square");
    assert(abs(before.r - after.r) > 0.01, `moving light 0 changes the shading (${before.r} -> ${after.r})`);
    for n in 0..8 { press("UP"); press("LEFT"); }
    let back = probe(300, 330);
    assert(abs(back.r - before.r) < 1e-6, "UP and LEFT undo DOWN and RIGHT exactly");
});
wait(0.1);
press("HOME");
press("PAGEUP"); press("PAGEUP"); press("PAGEUP");
press("RIGHT"); press("RIGHT");
screenshot("light-1-moved");
wait(0.1);
press("PAGEDOWN"); press("PAGEDOWN"); press("PAGEDOWN");
press("LEFT"); press("LEFT");
screenshot("light-1-back", #{min_score: 0.999});
