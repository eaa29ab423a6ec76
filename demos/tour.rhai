// A lecture demo: `relief record demos/tour.rhai -o tour/` (or -o tour.mp4 with ffmpeg),
// or `relief demos/tour.rhai` to play it in the window (SPACE pauses it).
size(640, 360);

caption("TP6: a square, tessellated and displaced", 2);
camera_path([
    #{t: 0, theta: -90, phi: 80, dist: 10},
    #{t: 2, theta: -45, phi: 60, dist: 9},
    #{t: 4, theta: 30, phi: 45, dist: 10},
    #{t: 6, theta: 90, phi: 70, dist: 11},
], #{easing: "ease_in_out"});

wait(2);
press("g");
caption("the tessellated patches (g)", 1.5);
wait(1.5);
press("g");
press("f");
caption("the next function (f), facteurZ tweened to 2", 1.5);
tween("z_scale", 2.0, 1.5, "ease_in_out");
wait(1.5);
press("e");
caption("a texture for height and colour (e)", 1);
screenshot("textured");
wait(1);
