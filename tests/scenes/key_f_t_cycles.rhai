// Keys f and t share the displacement: f turns the texture off, t turns the function off.
at(0, || {
    assert(get("function") == 1, "the first function shows at start");
    press("t");
    assert(get("displace_texture") == 1 && get("function") == 0, "t: texture 1, function off");
    press("f");
    assert(get("displace_texture") == 0 && get("function") == 1, "f: next function, texture off");
    press("f"); press("f");
    assert(get("function") == 3, "f steps through the functions");
    press("c");
    assert(get("color_texture") == 1 && get("function") == 3, "c keeps the displacement");
    set("color_texture", 0);
    set("function", 1);
});
wait(0.1);
press("f"); press("f");
screenshot("function-3");
