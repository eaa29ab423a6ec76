// tween(name, to, seconds, easing): properties move smoothly; integers round.
set("tess_inner", 8);
tween("z_scale", 2.0, 2.0);
tween("tess_inner", 20, 2.0);
tween("camera_dist", 14, 2.0, "ease_in_out");
at(1.0, || {
    assert(abs(get("z_scale") - 1.5) < 1e-6, `linear: halfway is 1.5, got ${get("z_scale")}`);
    assert(get("tess_inner") == 14, `integers round: ${get("tess_inner")}`);
    assert(abs(get("camera_dist") - 12.0) < 1e-4, `ease_in_out is symmetric: ${get("camera_dist")}`);
});
at(0.5, || {
    assert(get("camera_dist") < 11.0, `ease_in_out starts slowly: ${get("camera_dist")}`);
});
wait(2.0);
screenshot("tweened");
at(0, || assert(get("z_scale") == 2.0 && get("tess_inner") == 20, "tweens end on their targets"));
