// Left drag orbits the camera: theta -= dx/3, phi -= dy/3 (degrees), phi clamped.
drag("left", 90, 60);
screenshot("orbited");
at(0, || {
    assert(get("camera_theta") == -120.0 && get("camera_phi") == 60.0,
        `drag (90, 60) gives theta -120 and phi 60, got ${get("camera_theta")} and ${get("camera_phi")}`);
    drag("left", 0, 1000);
    assert(get("camera_phi") > 0.0 && get("camera_phi") < 0.02, "phi stops above 0");
    drag("left", 0, -2000);
    assert(get("camera_phi") < 180.0 && get("camera_phi") > 179.98, "phi stops below 180");
});
