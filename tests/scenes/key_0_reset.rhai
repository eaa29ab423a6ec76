// Key 0: back to the flat surface, no function, no textures, lights reset.
set("camera_phi", 45);
set("z_scale", 4);
for n in 0..6 { press("e"); }
press("HOME"); press("UP"); press("UP"); press("p");
press("0");
screenshot("zero-after-e");
at(0, || {
    assert(get("function") == 0 && get("displace_texture") == 0 && get("color_texture") == 0,
        "0 turns off the function and both textures");
    assert(get("light_positional"), "0 resets the lights to positional");
    let p = probe(450, 300);
    assert(p.hit && abs(p.z) < 1e-6, "the square is flat");
});
