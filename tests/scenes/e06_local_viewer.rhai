// E6 and key w: local viewer uses the true eye position for the specular highlight.
screenshot("infinite-viewer");
press("w");
screenshot("local-viewer");
at(0, || {
    assert(get("local_viewer"), "w turns the local viewer on");
    press("w");
    assert(!get("local_viewer"), "w again turns it off");
});
