// camera_path: Catmull-Rom through the keys, theta the short way round, with easing.
camera_path([
    #{t: 0, theta: 150, phi: 80, dist: 10},
    #{t: 1, theta: -150, phi: 60, dist: 9},
    #{t: 2, theta: -120, phi: 45, dist: 11},
], #{easing: "linear"});
at(0, || assert(get("camera_theta") == 150.0, "at the first key"));
at(0.5, || {
    let theta = get("camera_theta");
    assert(abs(theta) > 170.0, `the short way round passes 180, not 0: ${theta}`);
});
at(1, || {
    assert(abs(get("camera_theta") + 150.0) < 1e-4 && abs(get("camera_phi") - 60.0) < 1e-4, "through the middle key");
});
wait(1.5);
screenshot("mid-path");
wait(0.5);
screenshot("path-end");
at(0, || {
    assert(abs(get("camera_theta") + 120.0) < 1e-4 && abs(get("camera_dist") - 11.0) < 1e-4, "on the last key");
});
