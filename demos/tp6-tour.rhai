// TP6 in six steps, for a lecture: `relief demos/tp6-tour.rhai` opens the window held at the
// first step; `]` plays on to the next one, `[` goes back, F3 lists the steps, F11 is full
// screen. `relief shot demos/tp6-tour.rhai --step 3 -o lit.png` gives one step's frame,
// `relief record demos/tp6-tour.rhai -o tour.mp4` a video with a chapter per step.
// docs/scripting.md, "Presenting", walks through it.
//
// Each step holds on a frame that shows what its title says; the motion that leads to the
// next step plays when the presenter presses `]`. So a step comes at the end of its motion,
// and its caption starts with that motion and lasts a moment past the step: the held frame
// carries it, and the next caption takes over once the presenter goes on.
size(1280, 720);

// A held step, then the short pause that keeps the next step's changes out of its frame.
fn hold(title) {
    step(title, #{hold: true});
    wait(0.1);
}

// ---- 1. The flat square, cut into triangles by the tessellation shaders.
set("function", "flat");
set("wireframe", true);
set("tess_inner", 4);
set("tess_outer", 4);
set("camera_theta", -70);
set("camera_phi", 42);
set("camera_dist", 10.5);
caption("1 · The square, subdivided: tessellation levels inner 4, outer 4 (i k, o l)", 2.1);
hold("The square, subdivided");
tween("tess_inner", 16, 1.5, "ease_in_out");
tween("tess_outer", 16, 1.5, "ease_in_out");
wait(2);

// ---- 2. z = facteurZ · Fct(x, y), facteurZ growing from 0.
caption("2 · Displaced by Fct: z = facteurZ · Fct(x, y), here the sombrero (f)", 3.1);
set("z_scale", 0);
set("function", "sombrero");
tween("z_scale", 1, 2.5, "ease_in_out");
camera_path([
    #{t: 0, theta: -70, phi: 42, dist: 10.5},
    #{t: 3, theta: -40, phi: 58, dist: 10.5},
], #{easing: "ease_in_out"});
wait(3);
hold("Displaced by Fct");

// ---- 3. Filled and lit: Blinn-Phong with two positional lights, the normals numerical.
caption("3 · Lit: Blinn-Phong, two lights (the spheres, moved by the arrows), numerical normals", 3.1);
press("g");
tween("tess_inner", 40, 1, "ease_in_out");
tween("tess_outer", 40, 1, "ease_in_out");
camera_path([
    #{t: 0, theta: -40, phi: 58, dist: 10.5},
    #{t: 3, theta: -80, phi: 55, dist: 10.5},
], #{easing: "ease_in_out"});
// The first light goes over the hat and comes back in front of it, by the arrow keys as in
// the lab, so the highlights slide across the surface.
for i in 0..30 {
    press(if i < 10 { "RIGHT" } else { "LEFT" });
    wait(0.1);
}
hold("Lit: Blinn-Phong");

// ---- 4. The height read from a texture instead of a function: t cycles to the stones.
caption("4 · Displaced by a texture (t): z = facteurZ · (r + g + b) / 30 of the texel", 3.1);
tween("z_scale", 4, 2, "ease_in_out");
camera_path([
    #{t: 0, theta: -80, phi: 55, dist: 10.5},
    #{t: 3, theta: -110, phi: 50, dist: 10},
], #{easing: "ease_in_out"});
for i in 0..7 {
    press("t");
    wait(0.4);
}
wait(0.2);
hold("Displaced by a texture");

// ---- 5. The colour read from a texture too: the terrain gives its heights and colours.
caption("5 · Coloured by a texture (c): one image for the heights (t) and the colours (c)", 3.1);
press("t");
press("t");
tween("z_scale", 6, 2, "ease_in_out");
camera_path([
    #{t: 0, theta: -110, phi: 50, dist: 10},
    #{t: 3, theta: -60, phi: 55, dist: 10},
], #{easing: "ease_in_out"});
for i in 0..9 {
    press("c");
    wait(0.3);
}
wait(0.3);
hold("Coloured by a texture");

// ---- 6. Stereo: anaglyph, then the two eyes side by side.
caption("6 · Stereo (s): anaglyph, for red-cyan glasses", 2.6);
press("s");
camera_path([
    #{t: 0, theta: -60, phi: 55, dist: 10},
    #{t: 2.5, theta: -75, phi: 58, dist: 10.5},
], #{easing: "ease_in_out"});
wait(2.5);
hold("Stereo");
caption("s again: side by side, one image per eye", 4);
press("s");
camera_path([
    #{t: 0, theta: -75, phi: 58, dist: 10.5},
    #{t: 4, theta: -30, phi: 55, dist: 10.5},
], #{easing: "ease_in_out"});
wait(4);
