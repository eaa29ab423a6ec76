//! A window that holds one state draws with a surface program that has the state built in
//! as constants (`Baking`, docs/performance.md): which function, whether and how the square
//! is displaced, the tessellation mode, the fragment stage's flags. That variant must draw
//! the very pixels of the general program, which shot, record and test draw with: the same
//! frame with or without a window. Each state here is drawn both ways and compared exactly.

use crate::common;

use common::*;
use relief::gpu::{Framebuffer, PixelFormat, Target};
use relief::render::Baking;
use relief::scene::functions;

/// States that cover every built-in constant, each alone and a few together; no two have
/// the same built-in state, so each links a variant of its own.
fn states() -> Vec<Vec<String>> {
    let mut states: Vec<Vec<String>> = Vec::new();
    for f in 0..functions::COUNT {
        states.push(vec![
            format!("function={f}"),
            "tess_inner=64".into(),
            "tess_outer=64".into(),
            "camera_phi=40".into(),
        ]);
    }
    let more: &[&[&str]] = &[
        &["displace=false", "local_viewer=true", "function=2"],
        &["displace_texture=2"],
        &["displace_texture=2", "displace=false", "color_texture=3"],
        &["color_texture=3"],
        &["color_texture=3", "displace_texture=5", "local_viewer=true"],
        &["show_normals=true"],
        &["show_normals=true", "function=4"],
        &["local_viewer=true", "function=5"],
        &["tess_mode=adaptive", "patches=4", "function=6"],
        &["tess_mode=deviation", "patches=4", "function=2"],
        &["tess_mode=deviation", "patches=4", "displace_texture=2"],
        &["stereo=anaglyph", "function=3", "local_viewer=true"],
    ];
    states.extend(
        more.iter()
            .map(|s| s.iter().map(|v| v.to_string()).collect()),
    );
    states
}

#[test]
fn a_baked_program_draws_the_general_programs_pixels_in_every_state() {
    let mut o = offscreen();
    for sets in states() {
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let s = scene(360, 240, "", &sets);
        o.renderer.set_baking(Baking::Window);
        let general = color(&o, &s);
        o.renderer.set_baking(Baking::Always);
        let before = o.builder.baked_variants();
        let fb = Framebuffer::new(o.gpu(), 360, 240, PixelFormat::Rgba8).unwrap();
        let target = Target::Offscreen(&fb);
        o.builder
            .prepare(&o.headless.gpu, &mut o.renderer, &s, &target);
        // The frame draws with a variant of its own, not the general program again.
        assert_eq!(
            o.builder.baked_variants(),
            before + 1,
            "{sets:?}: no variant was linked for this state"
        );
        assert!(
            o.renderer.baked_for(&s, &target).is_some(),
            "{sets:?}: the frame does not draw with the variant linked for it"
        );
        let baked = color(&o, &s);
        let differing = general
            .pixels()
            .zip(baked.pixels())
            .filter(|(a, b)| a != b)
            .count();
        if differing > 0 {
            let dir = fresh("baked", &sets.join(" "));
            std::fs::create_dir_all(&dir).unwrap();
            general.save(dir.join("general.png")).unwrap();
            baked.save(dir.join("baked.png")).unwrap();
            panic!(
                "{sets:?}: the baked program differs from the general one in {differing} pixels (see {})",
                dir.display()
            );
        }
        // And the frame is a picture of the surface, not a cleared target.
        assert!(
            general.pixels().any(|p| !is_background(p)),
            "{sets:?}: nothing drawn"
        );
    }
}
