// E8 and key t: texture displacement, k*(r+g+b)/30 at mip level 0, function off.
// The probes read the exact surface (p.sx, p.sy, p.sz): the GPU's bilinear sample against
// the CPU's; a bilinear texture has kinks at texel edges, so chord bounds (e03) don't apply.
set("camera_phi", 45);
set("z_scale", 4);
for n in 0..5 { press("t"); }
screenshot("t-rock");
at(0, || {
    assert(get("displace_texture") == 5 && get("function") == 0, "t selects a texture and turns the function off");
    let worst = 0.0;
    let hits = 0;
    for py in [200, 280, 360, 440] {
        for px in [250, 350, 450, 550, 650] {
            let p = probe(px, py);
            if p.hit {
                hits += 1;
                worst = max(worst, abs(p.sz - height(p.sx, p.sy)));
            }
        }
    }
    assert(hits >= 12, `only ${hits} probes hit`);
    assert(worst < 1e-3, `texture heights differ from the CPU bilinear sample by ${worst}`);
    for n in 0..5 { press("t"); }
    assert(get("displace_texture") == 0, "t wraps to 0, no texture");
});
