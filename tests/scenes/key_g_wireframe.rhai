// Key g: wireframe <-> filled. In wireframe the background shows between the lines.
press("g");
screenshot("wireframe");
at(0, || {
    assert(get("wireframe"), "g turns wireframe on");
    let gaps = 0;
    for px in 380..520 {
        let p = probe(px, 420);
        if !p.hit { gaps += 1; }
    }
    press("g");
    let filled = 0;
    for px in 380..520 {
        let p = probe(px, 420);
        if !p.hit { filled += 1; }
    }
    assert(gaps > 20, `wireframe leaves gaps between the lines (${gaps} of 140)`);
    assert(filled == 0, `filled covers the whole row (${filled} gaps)`);
});
