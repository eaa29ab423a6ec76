// The recording benchmark's timeline (benches/record.rs): an orbit with a tween and a caption.
camera_path([
    #{t: 0, theta: -90, phi: 80, dist: 10},
    #{t: 1.5, theta: 0, phi: 55, dist: 11},
    #{t: 3, theta: 90, phi: 70, dist: 10},
]);
tween("z_scale", 1.6, 3);
caption("relief record: 1280x720 at 30 fps", 3);
wait(3);
