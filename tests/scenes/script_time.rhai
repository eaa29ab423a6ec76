// `time` in a surface is the scene clock: it runs while the animation does.
// The probes read the exact surface (p.sx, p.sy, p.sz): the clock reaching the GPU's
// translated function is what is checked.
surface("wave", |x, y| 0.5 * sin(2.0 * x + time));
set("function", "wave");
set("camera_phi", 40);
set("camera_theta", -90);
at(0, || {
    let p = probe(450, 300);
    assert(abs(p.sz - 0.5 * sin(2.0 * p.sx)) < 1e-4, "at time 0");
});
set("paused", false);
wait(1.5);
at(0, || {
    set("camera_theta", -90);
    set("camera_phi", 40);
    set("z_scale", 1);
    let t = get("time");
    assert(abs(t - 1.5) < 1e-9, `the clock ran 1.5 s: ${t}`);
    let worst = 0.0;
    for px in [300, 450, 600] {
        let p = probe(px, 300);
        worst = max(worst, abs(p.sz - height(p.sx, p.sy)));
        assert(abs(p.sz - 0.5 * sin(2.0 * p.sx + t)) < 1e-3, "the GPU reads the same time");
    }
    assert(worst < 1e-4, `GPU vs CPU at t=1.5: ${worst}`);
});
