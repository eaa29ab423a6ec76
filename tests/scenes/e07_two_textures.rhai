// E7-E9 together: one texture displaces while another colours the surface. The upload of a
// texture in the middle of a frame must not unbind the unit the other one is on (a bug the
// window's end-to-end test caught once, and no scene did).
set("camera_phi", 45);
set("z_scale", 4);
set("displace_texture", 3);
set("color_texture", 9);
screenshot("dome-under-relief-colour");
wait(0.1);
press("c");
at(0, || assert(get("color_texture") == 0 && get("displace_texture") == 3, "c moves only the colour texture"));
screenshot("dome-plain-colour");
wait(0.1);
set("color_texture", 6);
screenshot("dome-under-bricks");
