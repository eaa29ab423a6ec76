// E1 and the course defaults: the tessellated square, the camera and lights at start.
screenshot("default");
at(0, || {
    assert(get("tess_inner") == get("tess_outer"), "inner and outer levels start equal");
    assert(get("z_scale") == 1.0, "facteurZ starts at 1");
    assert(get("camera_theta") == -90.0 && get("camera_phi") == 80.0 && get("camera_dist") == 10.0,
        "camera starts at theta -90, phi 80, distance 10");
    assert(get("light_positional") && !get("local_viewer") && get("axes"), "positional lights, no local viewer, axes on");
    assert(get("stereo") == "mono" && get("paused"), "mono, animation paused");
    let centre = probe(450, 330);
    assert(centre.hit, "the surface covers the middle of the frame");
    let corner = probe(5, 5);
    assert(!corner.hit, "the corner is background");
    assert(abs(corner.r - 0.2) < 0.01 && abs(corner.g - 0.2) < 0.01 && abs(corner.b - 0.2) < 0.01,
        "the clear colour is (0.2, 0.2, 0.2)");
});
