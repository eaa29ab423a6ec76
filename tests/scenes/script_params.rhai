// param() is a uniform and a property: set() and tween() move it, the CPU agrees.
// The probes read the exact surface (p.sx, p.sy, p.sz): the param reaching the GPU's
// translated function is what is checked; the tessellated geometry is e03_heights' job.
param("amp", 0.5, 0, 2);
surface("bump", |x, y| amp * exp(-(x * x + y * y)));
set("function", "bump");
set("camera_phi", 40);
screenshot("amp-0.5");
at(0, || {
    let p = probe(450, 300);
    assert(p.hit && abs(p.sz - height(p.sx, p.sy)) < 1e-4, "height at amp 0.5");
    assert(abs(p.sz - 0.5 * exp(-(p.sx * p.sx + p.sy * p.sy))) < 1e-4, "z is amp * bump");
});
wait(0.1);
tween("amp", 1.5, 1.0);
at(0.5, || {
    assert(abs(get("amp") - 1.0) < 1e-6, `halfway through the tween amp is 1.0, got ${get("amp")}`);
    let p = probe(450, 300);
    assert(abs(p.sz - 1.0 * exp(-(p.sx * p.sx + p.sy * p.sy))) < 1e-4, "the GPU reads the tweened param");
});
wait(1.0);
screenshot("amp-1.5");
at(0, || {
    assert(get("amp") == 1.5, "the tween ends on its target");
});
