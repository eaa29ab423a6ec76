//! Live reload of what is not a shader: a saved texture goes live and a broken one keeps the
//! last (a link out of textures/ is refused as at start-up), and a saved script rebuilds the
//! surface or, broken, keeps it. The harness is the shaders' (`super`).

use super::*;

/// A harness drawing the real lighting shader, with colour texture 1 on a flat, evenly lit
/// square: the probed pixel shows the texture.
fn textured(name: &str) -> Harness {
    let mut h = Harness::new(name);
    std::fs::write(
        h.path("surface.frag"),
        include_str!("../../../shaders/surface.frag"),
    )
    .unwrap();
    h.wait_until("the lit shader", |h| h.pixel() != [10, 20, 30]);
    h.scene.set_str("color_texture", "1").unwrap();
    h.scene.set_str("function", "0").unwrap();
    h.scene.set_str("camera_phi", "10").unwrap();
    h
}

#[test]
fn a_saved_texture_goes_live_and_a_broken_one_keeps_the_last() {
    let mut h = textured("texture");
    let before = h.pixel();
    let file = h.dir.join("textures/01-dome-small.png");
    image::RgbImage::from_pixel(16, 16, image::Rgb([255, 0, 0]))
        .save(&file)
        .unwrap();
    h.wait_until("the red texture", |h| {
        let p = h.pixel();
        p != before && p[0] > 2 * p[1].max(p[2])
    });
    let red = h.pixel();
    std::fs::write(&file, b"\x89PNG but not really").unwrap();
    h.wait_until("the texture error", |h| {
        !h.live.status.texture_errors.is_empty()
    });
    let errors = h.live.status.texture_errors.join("\n");
    assert!(
        errors.contains("01-dome-small.png") && errors.contains("previous version stays"),
        "{errors}"
    );
    assert_eq!(h.pixel(), red, "the previous texture stays");
    assert_eq!(h.o.renderer.texture_count(), 9);
}

/// A texture saved as a link out of textures/ is refused on reload as at start-up: its
/// previous version stays, and the file it leads to is never read.
#[cfg(unix)]
#[test]
fn a_texture_linked_from_outside_is_refused_on_reload() {
    let mut h = textured("texture-link");
    let before = h.pixel();
    let outside = h.dir.with_extension("outside.png");
    image::RgbImage::from_pixel(16, 16, image::Rgb([0, 0, 255]))
        .save(&outside)
        .unwrap();
    let file = h.dir.join("textures/01-dome-small.png");
    std::fs::remove_file(&file).unwrap();
    std::os::unix::fs::symlink(&outside, &file).unwrap();
    h.wait_until("the refused link", |h| {
        !h.live.status.texture_errors.is_empty()
    });
    let errors = h.live.status.texture_errors.join("\n");
    assert!(
        errors.contains(
            "01-dome-small.png: a link that leads outside textures/ (the previous version stays)"
        ),
        "{errors}"
    );
    assert_eq!(h.pixel(), before, "the blue image outside is never shown");
    let _ = std::fs::remove_file(&outside);
}

#[test]
fn a_saved_script_rebuilds_the_surface_and_a_broken_one_keeps_it() {
    let mut h = Harness::new("script");
    let script = h.dir.join("scripts/surfaces.rhai");
    let before = h.o.renderer.program_hash(Kind::Surface);
    std::fs::write(
        &script,
        "surface(\"bowl\", |x, y| 0.25 * (x * x + y * y));\n",
    )
    .unwrap();
    h.wait_until("the new surfaces", |h| {
        h.o.renderer.program_hash(Kind::Surface) != before
    });
    assert!(h.live.status.script_errors.is_empty());
    let on_disk = Sources::assemble(&h.ws, Kind::Surface).unwrap().hash;
    assert_eq!(h.o.renderer.program_hash(Kind::Surface), on_disk);
    let good = on_disk;
    std::fs::write(
        &script,
        "surface(\"bad\", |x, y| {\n    let s = x;\n    s.len()\n});\n",
    )
    .unwrap();
    h.wait_until("the script error", |h| {
        !h.live.status.script_errors.is_empty()
    });
    let error = h.live.status.script_errors.join("\n");
    let expected = format!(
        "{}:3:6: error: `s.len()` can't be translated to GLSL",
        relief::paths::shown(&script)
    );
    assert_eq!(error, expected);
    assert_eq!(
        h.o.renderer.program_hash(Kind::Surface),
        good,
        "the last good surfaces stay"
    );
    // A second broken script: the panel lists both, each at its own line.
    let other = h.dir.join("scripts/zz.rhai");
    std::fs::write(&other, "\nlet = 1;\n").unwrap();
    h.wait_until("both script errors", |h| {
        h.live.status.script_errors.len() == 2
    });
    let second = format!(
        "{}:2:5: error: Expecting name of a variable",
        relief::paths::shown(&other)
    );
    assert_eq!(h.live.status.script_errors, [expected, second]);
    assert_eq!(h.o.renderer.program_hash(Kind::Surface), good);
}
