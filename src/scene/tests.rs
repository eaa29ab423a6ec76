//! Unit tests of `Scene::apply` for every key of the key table and the mouse (README, Keys and
//! mouse); the named properties have theirs in props/tests.rs.

use super::*;

pub(super) fn press(scene: &mut Scene, keys: &str) -> Vec<Effect> {
    Key::parse_sequence(keys)
        .unwrap()
        .into_iter()
        .map(|k| scene.apply(Command::Key(k)))
        .collect()
}

pub(super) fn pressed(keys: &str) -> Scene {
    let mut s = Scene::default();
    press(&mut s, keys);
    s
}

#[test]
fn defaults_follow_the_course() {
    let s = Scene::default();
    assert_eq!((s.tess_inner, s.tess_outer), (40, 40));
    assert_eq!(s.function, 1);
    assert_eq!(s.z_scale, 1.0);
    assert_eq!(
        s.camera,
        camera::Camera {
            theta: -90.0,
            phi: 80.0,
            dist: 10.0
        }
    );
    assert!(s.axes && s.displace && s.light_positional && s.paused);
    assert!(!s.wireframe && !s.show_normals && !s.local_viewer);
    assert_eq!(s.stereo, Stereo::Mono);
    assert_eq!(s.viewport, (900, 600));
}

#[test]
fn quit_reload_and_added_keys_are_effects() {
    let mut s = Scene::default();
    assert_eq!(
        press(&mut s, "q ESCAPE v F1 F2 F3 F9 F11 F12 ] [ \\"),
        vec![
            Effect::Quit,
            Effect::Quit,
            Effect::Reload,
            Effect::ToggleHud,
            Effect::ToggleChecklist,
            Effect::ToggleSteps,
            Effect::Record,
            Effect::FullScreen,
            Effect::Screenshot,
            Effect::NextStep,
            Effect::PreviousStep,
            Effect::FirstStep,
        ]
    );
    assert_eq!(s, Scene::default(), "effects leave the state alone");
}

#[test]
fn toggles_flip_and_flip_back() {
    type Field = fn(&Scene) -> bool;
    let cases: [(&str, Field); 8] = [
        ("h", |s| s.view == View::Heat),
        ("x", |s| s.axes),
        ("p", |s| s.light_positional),
        ("w", |s| s.local_viewer),
        ("g", |s| s.wireframe),
        ("n", |s| s.show_normals),
        ("z", |s| s.displace),
        ("SPACE", |s| s.paused),
    ];
    for (key, field) in cases {
        let before = field(&Scene::default());
        assert_eq!(field(&pressed(key)), !before, "{key} once");
        assert_eq!(
            field(&pressed(&format!("{key} {key}"))),
            before,
            "{key} twice"
        );
    }
}

#[test]
fn a_cycles_fixed_adaptive_deviation() {
    assert_eq!(Scene::default().tess_mode, TessMode::Fixed);
    assert_eq!(pressed("a").tess_mode, TessMode::Adaptive);
    assert_eq!(pressed("a a").tess_mode, TessMode::Deviation);
    assert_eq!(pressed("a a a").tess_mode, TessMode::Fixed);
    // The uniform surface.tesc reads is the mode's index in NAMES.
    for (i, m) in TessMode::ALL.iter().enumerate() {
        assert_eq!(*m as usize, i);
    }
}

#[test]
fn m_doubles_the_patches_and_wraps_after_64() {
    assert_eq!(Scene::default().patches, 1, "the lab's single patch");
    assert_eq!(pressed("m").patches, 2);
    assert_eq!(pressed("m m m m m m").patches, 64);
    assert_eq!(pressed("m m m m m m m").patches, 1);
    // h, a and m touch nothing else.
    let mut s = pressed("h a m");
    s.view = View::Shaded;
    s.tess_mode = TessMode::Fixed;
    s.patches = 1;
    assert_eq!(s, Scene::default());
}

#[test]
fn tessellation_keys_step_and_stay_in_bounds() {
    let s = pressed("i i k o");
    assert_eq!((s.tess_inner, s.tess_outer), (41, 41));
    let s = pressed("l l");
    assert_eq!((s.tess_inner, s.tess_outer), (40, 38));
    let mut s = Scene::default();
    press(&mut s, &"i ".repeat(40));
    press(&mut s, &"o ".repeat(40));
    assert_eq!((s.tess_inner, s.tess_outer), (64, 64));
    press(&mut s, &"k ".repeat(100));
    press(&mut s, &"l ".repeat(100));
    assert_eq!((s.tess_inner, s.tess_outer), (1, 1));
}

#[test]
fn both_levels_follow_outer() {
    let s = pressed("i i i u");
    assert_eq!((s.tess_inner, s.tess_outer), (41, 41));
    let s = pressed("o o j");
    assert_eq!((s.tess_inner, s.tess_outer), (41, 41));
    let mut s = Scene::default();
    press(&mut s, &"u ".repeat(50));
    assert_eq!((s.tess_inner, s.tess_outer), (64, 64));
    press(&mut s, &"j ".repeat(80));
    assert_eq!((s.tess_inner, s.tess_outer), (1, 1));
}

#[test]
fn plus_minus_and_wheel_step_z_scale() {
    assert_eq!(pressed("PLUS PLUS +").z_scale, 1.3);
    assert_eq!(pressed("MINUS - -").z_scale, 0.7);
    let mut s = Scene::default();
    s.apply(Command::Wheel(2.0));
    assert_eq!(s.z_scale, 1.2);
    s.apply(Command::Wheel(-5.0));
    assert_eq!(s.z_scale, 0.7);
    press(&mut s, &"PLUS ".repeat(500));
    assert_eq!(s.z_scale, Z_SCALE_LIMIT);
}

#[test]
fn home_selects_the_other_light_and_arrows_move_it() {
    let s = pressed("UP UP LEFT PAGEUP");
    assert!((s.lights[0] - Vec3::new(-0.9, -1.1, 1.6)).length() < 1e-5);
    assert_eq!(s.lights[1], LIGHT_DEFAULTS[1]);
    let s = pressed("HOME DOWN RIGHT PAGEDOWN PAGEDOWN");
    assert_eq!(s.light, 1);
    assert!((s.lights[1] - Vec3::new(0.8, -0.9, 1.3)).length() < 1e-5);
    assert_eq!(s.lights[0], LIGHT_DEFAULTS[0]);
    assert_eq!(pressed("HOME HOME").light, 0);
}

#[test]
fn f_cycles_the_functions_and_turns_textures_off() {
    let mut s = Scene::default();
    s.apply(Command::TextureCount(9));
    press(&mut s, "t");
    assert_eq!((s.function, s.displace_texture), (0, 1));
    press(&mut s, "f");
    assert_eq!((s.function, s.displace_texture), (1, 0));
    let s = pressed("f f f f f");
    assert_eq!(s.function, 6);
    assert_eq!(
        pressed("f f f f f f").function,
        0,
        "wraps to the flat surface"
    );
}

#[test]
fn texture_keys_without_textures_do_nothing_harmful() {
    let s = pressed("t c e");
    assert_eq!((s.displace_texture, s.color_texture, s.function), (0, 0, 1));
}

#[test]
fn texture_keys_cycle_through_the_loaded_textures() {
    let mut s = Scene::default();
    s.apply(Command::TextureCount(2));
    press(&mut s, "c c");
    assert_eq!(s.color_texture, 2);
    press(&mut s, "c");
    assert_eq!(s.color_texture, 0);
    press(&mut s, "e");
    assert_eq!((s.displace_texture, s.color_texture, s.function), (1, 1, 0));
}

#[test]
fn zero_resets_surface_textures_and_lights() {
    let mut s = Scene::default();
    s.apply(Command::TextureCount(9));
    press(&mut s, "f f e HOME UP UP p");
    press(&mut s, "0");
    assert_eq!((s.function, s.displace_texture, s.color_texture), (0, 0, 0));
    assert_eq!(s.lights, LIGHT_DEFAULTS);
    assert!(s.light_positional);
    assert_eq!(s.light, 0);
}

#[test]
fn s_cycles_stereo_modes() {
    assert_eq!(pressed("s").stereo, Stereo::Anaglyph);
    assert_eq!(pressed("s s").stereo, Stereo::Double);
    assert_eq!(pressed("s s s").stereo, Stereo::Mono);
}

#[test]
fn orbit_follows_the_drag_and_clamps_phi() {
    let mut s = Scene::default();
    s.apply(Command::Orbit { dx: 9.0, dy: -6.0 });
    assert_eq!((s.camera.theta, s.camera.phi), (-93.0, 82.0));
    s.apply(Command::Orbit {
        dx: 0.0,
        dy: 1000.0,
    });
    assert_eq!(s.camera.phi, camera::PHI_MIN);
}

#[test]
fn mouse_picks_the_nearest_light_and_moves_it() {
    let mut s = Scene::default();
    let vp = s.projection(camera::Eye::Mono) * s.view();
    let (x1, y1, _) = camera::project(vp, 900.0, 600.0, s.lights[1]).unwrap();
    s.apply(Command::PickLight { x: x1 + 3.0, y: y1 });
    assert_eq!(s.light, 1);
    // Right button: the light goes under the cursor at its old depth.
    let depth_before = (s.lights[1] - s.camera.eye()).dot(-s.camera.eye().normalize());
    s.apply(Command::LightToCursor {
        x: x1 + 50.0,
        y: y1 - 20.0,
    });
    let (nx, ny, _) = camera::project(vp, 900.0, 600.0, s.lights[1]).unwrap();
    assert!((nx - (x1 + 50.0)).abs() < 0.05 && (ny - (y1 - 20.0)).abs() < 0.05);
    let depth_after = (s.lights[1] - s.camera.eye()).dot(-s.camera.eye().normalize());
    assert!((depth_before - depth_after).abs() < 1e-3);
    assert_eq!(s.lights[0], LIGHT_DEFAULTS[0]);
    // Middle drag: depth changes, the screen position does not.
    let before = s.lights[1];
    s.apply(Command::LightDepth { dy: -100.0 });
    let moved = s.lights[1] - before;
    assert!((moved.length() - 1.0).abs() < 1e-4);
    assert!(moved.normalize().dot(-s.camera.eye().normalize()) > 0.9999);
}

#[test]
fn animation_runs_on_scene_time_only_when_unpaused() {
    let mut s = Scene::default();
    s.apply(Command::Advance(1.0));
    assert_eq!(s, Scene::default(), "paused at start");
    press(&mut s, "SPACE");
    s.apply(Command::Advance(0.5));
    assert!((s.time - 0.5).abs() < 1e-9);
    assert!((s.camera.theta - (-90.0 + 12.0)).abs() < 1e-4);
    // facteurZ 1.0 bounces at 1 and heads down: 1 − 0.3.
    assert!((s.z_scale - 0.7).abs() < 1e-5, "{}", s.z_scale);
}

#[test]
fn animation_does_not_depend_on_the_frame_rate() {
    let mut a = pressed("SPACE");
    let mut b = a.clone();
    a.apply(Command::Advance(7.3));
    for _ in 0..730 {
        b.apply(Command::Advance(0.01));
    }
    assert!((a.z_scale - b.z_scale).abs() < 1e-3);
    assert!((a.camera.phi - b.camera.phi).abs() < 1e-2);
    assert!((a.camera.theta - b.camera.theta).abs() < 1e-2);
    assert!(a.z_scale.abs() <= 1.0);
    let (lo, hi) = ANIM_PHI_RANGE;
    assert!(a.camera.phi >= lo && a.camera.phi <= hi);
}

#[test]
fn double_stereo_picks_and_moves_lights_in_the_half_under_the_cursor() {
    use super::camera::{self, Eye};
    let mut s = Scene::default();
    s.apply(Command::Key(Key::Char('s')));
    s.apply(Command::Key(Key::Char('s')));
    assert_eq!(s.stereo, Stereo::Double);
    let (w, h) = (s.viewport.0 as f32, s.viewport.1 as f32);
    let half = (s.viewport.0 / 2) as f32;
    // Where light 1 shows in the right half: the right eye's pixel, squeezed.
    let vp = s.projection(Eye::Right) * s.view();
    let (ex, ey, _) = camera::project(vp, w, h, s.lights[1]).unwrap();
    let (wx, wy) = (half + ex * (w - half) / w, ey);
    s.apply(Command::PickLight { x: wx, y: wy });
    assert_eq!(s.light, 1, "the light under the cursor in the right half");
    // And light 0 in the left half.
    let vp = s.projection(Eye::Left) * s.view();
    let (lx, ly, _) = camera::project(vp, w, h, s.lights[0]).unwrap();
    s.apply(Command::PickLight {
        x: lx * half / w,
        y: ly,
    });
    assert_eq!(s.light, 0);
    // Moving it under a cursor in the left half puts it there in the left eye's picture.
    let (cx, cy) = (200.0, 150.0);
    s.apply(Command::LightToCursor { x: cx, y: cy });
    let (px, py, _) = camera::project(vp, w, h, s.lights[0]).unwrap();
    assert!(
        (px * half / w - cx).abs() < 0.5 && (py - cy).abs() < 0.5,
        "({px}, {py})"
    );
    // In mono the same pixel means the mono frustum.
    let mut m = Scene::default();
    let (e, _, x) = m.eye_at(700.0);
    assert_eq!((e, x), (Eye::Mono, 700.0));
    m.apply(Command::Key(Key::Char('s')));
    assert_eq!(
        m.eye_at(700.0).0,
        Eye::Mono,
        "anaglyph picks with the mono frustum"
    );
}

#[test]
fn a_hidpi_scene_frames_picks_and_moves_lights_as_the_scale_1_one_in_logical_pixels() {
    use super::camera::Eye;
    // The same window at scale 1 (900x600 device pixels) and 2 (1800x1200): the same picture,
    // and a mouse at the same logical pixel does the same thing, in every stereo mode.
    for stereo in Stereo::ALL {
        let mut one = Scene {
            stereo,
            ..Scene::default()
        };
        let mut two = one.clone();
        two.apply(Command::Resize {
            width: 1800,
            height: 1200,
        });
        two.apply(Command::Scale(2.0));
        for eye in [Eye::Mono, Eye::Left, Eye::Right] {
            let (a, b) = (one.projection(eye), two.projection(eye));
            assert!(a.abs_diff_eq(b, 1e-6), "{stereo:?} {eye:?}: {a} vs {b}");
        }
        for (x, y) in [(200.0, 150.0), (640.0, 420.0), (449.5, 300.0)] {
            assert_eq!(one.eye_at(x).0, two.eye_at(x).0, "{stereo:?} at {x}");
            let (xa, xb) = (one.eye_at(x).2, two.eye_at(x).2);
            assert!((xa - xb).abs() < 1e-3, "{stereo:?} at {x}: {xa} vs {xb}");
            for s in [&mut one, &mut two] {
                s.apply(Command::PickLight { x, y });
                s.apply(Command::LightToCursor { x, y });
                s.apply(Command::LightDepth { dy: 12.0 });
                s.apply(Command::Orbit { dx: 30.0, dy: -9.0 });
            }
            assert_eq!(one.light, two.light, "{stereo:?} at ({x}, {y})");
            let d = (one.lights[one.light] - two.lights[two.light]).length();
            assert!(
                d < 1e-3,
                "{stereo:?} at ({x}, {y}): the lights are {d} apart"
            );
            assert_eq!(one.camera, two.camera);
        }
    }
    let mut s = Scene::default();
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        s.apply(Command::Scale(bad));
        assert_eq!(s.scale, 1.0, "scale {bad} is ignored");
    }
}
