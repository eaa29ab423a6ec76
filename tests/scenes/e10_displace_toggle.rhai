// E10 and key z: with displacement off the surface is flat, and the normals still vary.
set("camera_phi", 45);
set("z_scale", 4);
for n in 0..7 { press("e"); }
press("z");
screenshot("z-off-stones");
at(0, || {
    assert(!get("displace"), "z turns displacement off");
    let hits = 0;
    let nx = [];
    for px in [300, 400, 500, 600] {
        let p = probe(px, 330);
        if p.hit {
            hits += 1;
            assert(abs(p.z) < 1e-5, `z is ${p.z} with displacement off`);
            nx.push(p.nx);
        }
    }
    assert(hits == 4, "the probes hit the flat square");
    let spread = 0.0;
    for v in nx { spread = max(spread, abs(v - nx[0])); }
    assert(spread > 0.01, "the normals still follow the texture");
    press("z");
    assert(get("displace"), "z again turns it on");
    press("z");
});
wait(0.1);
set("function", 6);
set("displace_texture", 0);
set("color_texture", 0);
set("camera_phi", 80);
set("z_scale", 1);
screenshot("displace-off");
