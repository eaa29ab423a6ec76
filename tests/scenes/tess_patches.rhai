// Patches (docs/tessellation.md): the square cut into N×N patches at fixed levels
// L gives N²·2·L² triangles per eye (each patch is an L×L grid of cells, two triangles each),
// read with get("primitives"). Past one patch's limit of 64: 4×4 patches at 64 are finer
// than any single patch. Key m doubles the patches (1 → 2 → … → 64 → 1).
fn check(n, level, eyes) {
    set("patches", n);
    set("tess_inner", level);
    set("tess_outer", level);
    let got = get("primitives");
    let want = eyes * n * n * 2 * level * level;
    assert(got == want, `${n}×${n} patches at level ${level}, ${eyes} eye(s): ${got} triangles, expected ${want}`);
}
at(0, || {
    check(1, 40, 1);
    check(2, 10, 1);
    check(3, 5, 1);
    check(8, 1, 1);
    check(4, 64, 1);
    set("stereo", "double");
    check(3, 7, 2);
    set("stereo", "mono");
});
// The default surface cut into 4×4 patches of level 10: the same vertex grid as one patch of
// level 40, seams and all.
set("patches", 4);
set("tess_inner", 10);
set("tess_outer", 10);
screenshot("4x4-level-10");
wait(0.1);
set("wireframe", true);
screenshot("4x4-wireframe");
wait(0.1);
set("wireframe", false);
press("m");
at(0, || assert(get("patches") == 8, `m doubles the patches: ${get("patches")}`));
press("m");
press("m");
press("m");
press("m");
at(0, || assert(get("patches") == 1, `m from 8: 16, 32, 64, then back to 1: ${get("patches")}`));
