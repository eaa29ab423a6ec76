// E11: facteurZ scales the displacement: PLUS and MINUS step it by 0.1, and the height
// scales with it.
requirement("E11", "facteurZ varies the displacement", 5);

set("function", 3);
at(0, || {
    let base = height(1.0, 0.5);
    for n in 0..10 { press("PLUS"); }
    assert(get("z_scale") == 2.0, `E11: ten PLUS give 2, got ${get("z_scale")}`);
    assert(abs(height(1.0, 0.5) - 2.0 * base) < 1e-9, "E11: facteurZ 2 doubles the height");
    for n in 0..30 { press("MINUS"); }
    assert(get("z_scale") == -1.0, `E11: thirty MINUS from 2 give -1, got ${get("z_scale")}`);
    assert(abs(height(1.0, 0.5) + base) < 1e-9, "E11: facteurZ -1 flips the height");
});
