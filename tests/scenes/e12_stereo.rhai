// E12 and key s: mono -> anaglyph -> double -> mono.
press("s");
screenshot("anaglyph");
at(0, || {
    assert(get("stereo") == "anaglyph", "one s gives anaglyph");
    let p = probe(450, 330);
    assert(p.hit, "the surface is drawn in anaglyph");
});
wait(0.1);
press("s");
screenshot("double");
at(0, || assert(get("stereo") == "double", "two give double"));
wait(0.1);
press("s");
screenshot("mono-again");
at(0, || assert(get("stereo") == "mono", "three give mono again"));
