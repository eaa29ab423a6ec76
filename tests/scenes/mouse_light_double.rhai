// Right button in double stereo: the light lands under the cursor in the half it is in.
set("function", 0);
set("camera_phi", 35);
press("s");
press("s");
click("right", 700, 150);
screenshot("light-in-right-half");
at(0, || {
    assert(get("stereo") == "double", "double stereo");
    let p = probe(700, 150);
    assert(!p.hit && p.r > 0.6 && p.g > 0.6 && p.b < p.r,
        `a yellow light sphere is under the cursor in the right half: (${p.r}, ${p.g}, ${p.b})`);
    click("right", 200, 150);
    let q = probe(200, 150);
    assert(!q.hit && q.r > 0.6 && q.g > 0.6 && q.b < q.r,
        `and under the cursor in the left half: (${q.r}, ${q.g}, ${q.b})`);
});
