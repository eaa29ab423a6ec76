//! Keys v and F12 through `relief test`'s runner, on a workspace of their own: v re-reads a
//! shader changed on disk (the next frame shows it; F1, whose effect the runner hands over
//! too, does not), and F12 writes the frame it is pressed on. Scene scripts cannot write files, so the change is
//! made here, when the runner hands over the key's effect.

use image::RgbaImage;
use relief::scene::Effect;
use relief::testrun::{Case, Options, Runner};
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};

const LIT: &str = "fragColor = vec4(blinnPhong(posEye, mat3(uView) * n, diffuse), 1.0);";
const RED: &str = "fragColor = vec4(1.0, 0.0, 0.0, 1.0);";

fn workspace(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relief-keys-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    Workspace::init(&dir).unwrap();
    dir
}

/// Plays "screenshot before, press `key`, screenshot after, press F12" on the workspace in
/// `dir`; when `key`'s effect comes, surface.frag on disk turns the surface red.
fn play(dir: &Path, key: &str) -> (RgbaImage, RgbaImage, Case) {
    let script = dir.join("t.rhai");
    std::fs::write(
        &script,
        format!(
            "screenshot(\"before\");\npress(\"{key}\");\nscreenshot(\"after\");\npress(\"F12\");\n"
        ),
    )
    .unwrap();
    let mut runner = Runner::new(Options {
        bless: true,
        out_dir: dir.join("out"),
        ..Options::new(dir)
    })
    .unwrap();
    let frag = dir.join("shaders/surface.frag");
    let mut effects = Vec::new();
    let case = runner.run_observed(&script, &mut |effect| {
        if effects.is_empty() {
            let text = std::fs::read_to_string(&frag).unwrap();
            assert!(text.contains(LIT), "surface.frag no longer has {LIT:?}");
            std::fs::write(&frag, text.replace(LIT, RED)).unwrap();
        }
        effects.push(effect);
    });
    assert_eq!(effects.len(), 2, "{effects:?}");
    assert_eq!(effects[1], Effect::Screenshot);
    assert!(case.failures.is_empty(), "{:?}", case.failures);
    assert_eq!(case.screenshots, 2);
    let frame = |name: &str| {
        image::open(dir.join(format!("golden/t/{name}.png")))
            .unwrap()
            .into_rgba8()
    };
    (frame("before"), frame("after"), case)
}

fn red_pixels(img: &RgbaImage) -> usize {
    img.pixels()
        .filter(|p| p[0] == 255 && p[1] == 0 && p[2] == 0)
        .count()
}

#[test]
fn v_rereads_a_changed_shader_and_f12_writes_the_frame() {
    let dir = workspace("v");
    let (before, after, case) = play(&dir, "v");
    // Before, only the x axis is pure red.
    let (was, red) = (red_pixels(&before), red_pixels(&after));
    assert!(
        red > was + 20_000,
        "after v the edited shader draws the surface red: {was} red pixels before, {red} after"
    );
    assert_eq!(case.saved, vec![dir.join("out/t/relief-001.png")]);
    let saved = image::open(&case.saved[0]).unwrap().into_rgba8();
    assert!(
        saved == after,
        "F12 saved the frame on screen when it was pressed"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_v_a_changed_shader_stays_off_screen() {
    let dir = workspace("f1");
    let (before, after, _) = play(&dir, "F1");
    assert!(
        before == after,
        "F1 does not reload: the frame stays ({} red pixels after)",
        red_pixels(&after)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
