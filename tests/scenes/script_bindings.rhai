// bind(key, f): a script key runs the script; a timeline press() goes through it too.
bind("b", || {
    press("g");
    set("z_scale", get("z_scale") * 2);
});
press("b");
screenshot("bound-b");
at(0, || {
    assert(get("wireframe") && get("z_scale") == 2.0, "press(\"b\") ran the binding");
});
