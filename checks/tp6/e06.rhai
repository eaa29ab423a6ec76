// E6: the direction to the viewer: the camera's real position with a local viewer (key w),
// else the constant (0, 0, 1). The highlights move when w is pressed.
requirement("E6", "Local viewer or the direction (0, 0, 1)", 5);

size(450, 300);
tolerance(#{min_score: 0.97, pixel_threshold: 0.1, max_bad_fraction: 0.01});
set("tess_inner", 64);
set("tess_outer", 64);
set("function", 3);
at(0, || {
    let moved = 0.0;
    for px in [135, 225, 315] {
        for py in [105, 150, 195] {
            let infinite = probe(px, py);
            press("w");
            let local = probe(px, py);
            press("w");
            moved = max(moved, abs(local.r - infinite.r) + abs(local.g - infinite.g) + abs(local.b - infinite.b));
        }
    }
    assert(moved > 0.02,
        `E6: pressing w changes no pixel by more than ${moved}: with uLocalViewer the direction to the viewer is normalize(-posEye), else (0, 0, 1)`);
});
screenshot("infinite-viewer");
press("w");
screenshot("local-viewer");
