// v (reload), F1 (help overlay) and F12 (screenshot) ask the program, not the scene.
at(0, || {
    set("function", 4);
    let before = probe(450, 330);
    press("v");
    press("F1");
    press("F12");
    press("F1");
    let after = probe(450, 330);
    assert(get("function") == 4, "the scene state stays");
    assert(before.r == after.r && before.z == after.z, "the frame stays");
});
wait(0.1);
screenshot("function-4");
