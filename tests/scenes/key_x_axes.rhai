// Key x: the axes on and off.
press("x");
screenshot("no-axes");
at(0, || {
    assert(!get("axes"), "x hides the axes");
    press("x");
    assert(get("axes"), "x again shows them");
});
