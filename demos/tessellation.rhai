// A lecture on tessellation, for a class: `relief demos/tessellation.rhai` plays it in the
// window (F1 shows the triangle count and the heat legend; SPACE pauses), `relief record
// demos/tessellation.rhai -o tess/` renders it to frames. README, Tessellation you can see.
size(960, 540);
set("function", "sombrero");
set("camera_theta", -60);
set("camera_phi", 55);
set("camera_dist", 9);

caption("one patch, levels 2: 2·L² = 8 triangles", 2);
set("tess_inner", 2);
set("tess_outer", 2);
set("wireframe", true);
wait(2);
caption("levels 8: 128 triangles", 1.5);
set("tess_inner", 8);
set("tess_outer", 8);
wait(1.5);
caption("levels 40, the lab's default: 3 200 triangles", 1.5);
set("tess_inner", 40);
set("tess_outer", 40);
wait(1.5);
caption("inner 4, outer 16: the outer ring follows the outer level", 2);
set("tess_inner", 4);
set("tess_outer", 16);
wait(2);
set("wireframe", false);
set("tess_inner", 40);
set("tess_outer", 40);
caption("heat view (h): each triangle coloured by its area on screen", 2.5);
press("h");
wait(2.5);
caption("closer: the same triangles cover more pixels, darker", 2);
tween("camera_dist", 4.5, 2, "ease_in_out");
wait(2);
caption("further: smaller on screen, brighter — wasted work far away", 2);
tween("camera_dist", 16, 2, "ease_in_out");
wait(2);
caption("4×4 patches at level 10: the same grid, 16 instances of one patch (m)", 2.5);
set("camera_dist", 9);
set("patches", 4);
set("tess_inner", 10);
set("tess_outer", 10);
set("wireframe", true);
set("view", "shaded");
wait(2.5);
caption("adaptive (a): each edge's level is its length on screen / 8 px", 2.5);
set("patches", 8);
press("a");
wait(2.5);
set("wireframe", false);
set("view", "heat");
caption("adaptive heat: about the same area everywhere", 2);
wait(2);
caption("the camera flies away: the levels fall, the heat stays even", 3);
tween("camera_dist", 14, 3, "ease_in_out");
wait(3);
screenshot("adaptive-far");
caption("and back close: finer where it shows, no crack at any seam", 3);
tween("camera_dist", 4.5, 3, "ease_in_out");
camera_path([
    #{t: 0, theta: -60, phi: 55, dist: 4.5},
    #{t: 3, theta: 30, phi: 70, dist: 4.5},
], #{easing: "ease_in_out"});
wait(3);
screenshot("adaptive-near");
