//! Unit tests of the named properties: parsing, types, ranges, and the table's rows.

use super::{parse_assignment, PropError, Value, NAMES};
use crate::scene::tests::{press, pressed};
use crate::scene::{Command, Scene, Stereo};

#[test]
fn set_parses_typed_values() {
    let mut s = Scene::default();
    s.set_str("tess_inner", "12").unwrap();
    s.set_str("z_scale", "-2.5").unwrap();
    s.set_str("wireframe", "on").unwrap();
    s.set_str("stereo", "anaglyph").unwrap();
    s.set_str("camera_phi", "45").unwrap();
    assert_eq!(s.tess_inner, 12);
    assert_eq!(s.z_scale, -2.5);
    assert!(s.wireframe);
    assert_eq!(s.stereo, Stereo::Anaglyph);
    assert_eq!(s.get("camera_phi"), Ok(Value::Float(45.0)));
}

#[test]
fn set_rejects_bad_names_types_and_ranges() {
    let mut s = Scene::default();
    let err = s.set_str("tess", "3").unwrap_err();
    assert!(matches!(err, PropError::Unknown(ref n) if n == "tess"));
    assert!(
        err.to_string().contains("tess_inner"),
        "lists the names: {err}"
    );
    assert_eq!(
        s.set_str("tess_inner", "99").unwrap_err().to_string(),
        "tess_inner: 99 is out of range [1, 64]"
    );
    assert_eq!(
        s.set_str("wireframe", "maybe").unwrap_err().to_string(),
        "wireframe: expected true or false, got \"maybe\""
    );
    assert!(s.set_str("z_scale", "NaN").is_err());
    assert!(s.set_str("stereo", "triple").is_err());
    assert!(s.set_str("function", "7").is_err());
    assert!(s
        .set_str("function", "nope")
        .unwrap_err()
        .to_string()
        .contains("sombrero"));
    assert_eq!(s, Scene::default(), "a rejected set changes nothing");
    assert!(parse_assignment("z_scale").is_err());
    assert!(parse_assignment("=3").is_err());
    assert_eq!(parse_assignment(" z_scale = 3 "), Ok(("z_scale", "3")));
}

#[test]
fn every_property_round_trips_through_print_state() {
    let mut s = Scene::default();
    s.apply(Command::TextureCount(3));
    press(&mut s, "f f s g x");
    let mut t = Scene::default();
    t.apply(Command::TextureCount(3));
    for line in s.state_lines() {
        let (name, value) = parse_assignment(&line).unwrap();
        if NAMES.contains(&name) {
            t.set_str(name, value)
                .unwrap_or_else(|e| panic!("{line}: {e}"));
        }
    }
    assert_eq!(s.state_lines(), t.state_lines());
}

#[test]
fn each_property_reads_back_what_was_set_and_changes_only_itself() {
    // One non-default value per property: a row of the table whose reader or writer
    // touched another field shows up here.
    let values = [
        ("tess_inner", "7"),
        ("tess_outer", "9"),
        ("patches", "5"),
        ("tess_mode", "adaptive"),
        ("tess_pixels", "3.5"),
        ("tess_deviation", "0.5"),
        ("view", "heat"),
        ("compare", "difference"),
        ("z_scale", "2.5"),
        ("function", "3"),
        ("displace_texture", "2"),
        ("color_texture", "1"),
        ("displace", "false"),
        ("show_normals", "true"),
        ("wireframe", "true"),
        ("axes", "false"),
        ("decorations", "false"),
        ("stereo", "double"),
        ("light", "1"),
        ("light_positional", "false"),
        ("local_viewer", "true"),
        ("camera_theta", "33"),
        ("camera_phi", "77"),
        ("camera_dist", "9"),
        ("paused", "false"),
        ("time", "4"),
    ];
    assert_eq!(
        values.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
        NAMES,
        "one value per property, in table order"
    );
    let mut fresh = Scene::default();
    fresh.apply(Command::TextureCount(3));
    for (name, text) in values {
        let mut s = fresh.clone();
        s.set_str(name, text)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.get(name).unwrap().to_string(), text, "{name}");
        let changed: Vec<String> = s
            .state_lines()
            .into_iter()
            .zip(fresh.state_lines())
            .filter(|(a, b)| a != b)
            .map(|(a, _)| a)
            .collect();
        // A displacement texture turns the function off.
        let expected = match name {
            "displace_texture" => vec!["function=0".to_string(), format!("{name}={text}")],
            _ => vec![format!("{name}={text}")],
        };
        assert_eq!(changed, expected, "{name}");
    }
}

#[test]
fn time_set_runs_the_animation_only_when_unpaused() {
    let mut s = Scene::default();
    s.set_str("time", "2").unwrap();
    assert_eq!(s.time, 2.0);
    assert_eq!(s.camera, Scene::default().camera);
    let mut s = pressed("SPACE");
    s.set_str("time", "1").unwrap();
    assert!((s.camera.theta - (-90.0 + 24.0)).abs() < 1e-4);
}

#[test]
fn surfaces_are_selected_by_index_or_name() {
    let mut s = Scene::default();
    s.set_str("function", "sombrero").unwrap();
    assert_eq!(s.function, 6);
    s.set("function", Value::Str("saddle".into())).unwrap();
    assert_eq!(s.function, 1);
    s.apply(Command::Surfaces(vec![
        "flat".into(),
        "a".into(),
        "b".into(),
    ]));
    assert_eq!(s.function, 1, "still in range");
    press(&mut s, "f f");
    assert_eq!(s.function, 0, "the cycle follows the scripts");
    s.set_str("function", "6").unwrap_err();
}
