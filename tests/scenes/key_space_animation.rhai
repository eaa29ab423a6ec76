// SPACE: the animation (facteurZ bounces in [-1, 1], the camera orbits), driven by time.
press("SPACE");
at(0, || assert(!get("paused"), "SPACE starts the animation"));
at(1.0, || {
    assert(get("time") > 0.99 && get("time") < 1.01, `scene time runs: ${get("time")}`);
    assert(get("camera_theta") != -90.0, "the camera orbits");
    let z = get("z_scale");
    assert(z >= -1.0 && z <= 1.0, `facteurZ stays in [-1, 1]: ${z}`);
});
wait(1.0);
screenshot("one-second-in");
press("SPACE");
wait(1.0);
at(0, || {
    assert(get("paused"), "SPACE pauses it");
    assert(abs(get("time") - 1.0) < 1e-6, `a paused scene's clock stops: ${get("time")}`);
});
