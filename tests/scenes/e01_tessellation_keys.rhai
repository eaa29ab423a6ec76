// E1 and the keys i/k, o/l, u/j: the tessellation levels, with their bounds.
set("tess_inner", 4);
set("tess_outer", 4);
press("g");
screenshot("levels-4");
at(0, || {
    press("i"); press("i");
    assert(get("tess_inner") == 6 && get("tess_outer") == 4, "i raises the inner level only");
    press("k");
    assert(get("tess_inner") == 5, "k lowers the inner level");
    press("o"); press("o"); press("o");
    assert(get("tess_outer") == 7 && get("tess_inner") == 5, "o raises the outer level only");
    press("l");
    assert(get("tess_outer") == 6, "l lowers the outer level");
    press("u");
    assert(get("tess_outer") == 7 && get("tess_inner") == 7, "u raises outer, inner follows it");
    press("j");
    assert(get("tess_outer") == 6 && get("tess_inner") == 6, "j lowers both");
    for n in 0..80 { press("k"); press("l"); }
    assert(get("tess_inner") == 1 && get("tess_outer") == 1, "levels stop at 1");
    for n in 0..80 { press("u"); }
    assert(get("tess_inner") == 64 && get("tess_outer") == 64, "levels stop at 64");
});
wait(0.1);
set("tess_inner", 2);
set("tess_outer", 8);
screenshot("inner-2-outer-8");
// Odd levels too: equal spacing cuts an edge into exactly n segments. A fractional spacing
// rounds 3 and 5 up to 4 and 6, which the even levels above cannot show.
set("tess_inner", 3);
set("tess_outer", 5);
screenshot("inner-3-outer-5");
