// E7 and key e: nine textures ship; e shows each for both height and colour.
set("camera_phi", 45);
set("z_scale", 4);
for i in 1..10 {
    press("e");
    screenshot(`texture-${i}`);
}
at(0, || {
    assert(get("displace_texture") == 9 && get("color_texture") == 9 && get("function") == 0,
        "nine e presses show texture 9 for height and colour, function off");
    press("e");
    assert(get("displace_texture") == 0 && get("color_texture") == 0, "e after the ninth wraps to none");
});
