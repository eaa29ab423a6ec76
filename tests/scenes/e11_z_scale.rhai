// E11 and PLUS/MINUS: facteurZ scales the displacement.
at(0, || {
    for n in 0..10 { press("PLUS"); }
    assert(get("z_scale") == 2.0, `ten PLUS give exactly 2, got ${get("z_scale")}`);
    for n in 0..30 { press("MINUS"); }
    assert(get("z_scale") == -1.0, `thirty MINUS from 2 give -1, got ${get("z_scale")}`);
    set("camera_phi", 40);
    let worst = 0.0;
    for px in [300, 450, 600] {
        let p = probe(px, 300);
        assert(p.hit, "probe hits");
        worst = max(worst, abs(p.z - height(p.x, p.y)));
    }
    assert(worst < 1e-3, `negative facteurZ: |z - k*Fct| = ${worst}`);
});
wait(0.1);
press("PLUS"); press("PLUS"); press("PLUS"); press("PLUS"); press("PLUS");
screenshot("z-scale-1.5");
