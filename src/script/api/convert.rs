//! Script values in and out of the built-ins: seconds, property values, easings, tolerances,
//! screenshot names, camera keys, and what `probe` returns.

use super::super::number;
use super::super::timeline::{Easing, Keyframe};
use super::{Probe, Res};
use crate::scene::props::Value;
use crate::tolerance::Tolerance;
use rhai::{Dynamic, Map};

pub(super) fn seconds(what: &str, v: &Dynamic) -> Res<f64> {
    let s = number(v)?;
    if !s.is_finite() || s < 0.0 {
        return Err(format!("{what}: expected seconds >= 0, got {s}").into());
    }
    Ok(s)
}

pub(super) fn to_value(value: &Dynamic) -> Value {
    if let Ok(b) = value.as_bool() {
        Value::Bool(b)
    } else if let Ok(i) = value.as_int() {
        Value::Int(i)
    } else if let Ok(f) = value.as_float() {
        Value::Float(f)
    } else {
        Value::Str(value.to_string())
    }
}

pub(super) fn from_value(v: Value) -> Dynamic {
    match v {
        Value::Bool(b) => Dynamic::from_bool(b),
        Value::Int(i) => Dynamic::from_int(i),
        Value::Float(f) => Dynamic::from_float(f),
        Value::Str(t) => Dynamic::from(t),
    }
}

pub(super) fn easing(name: &str) -> Res<Easing> {
    Easing::parse(name)
        .ok_or_else(|| format!("unknown easing {name:?}; the easings are {}", Easing::NAMES).into())
}

/// `#{min_score: .., pixel_threshold: .., max_bad_fraction: ..}` over `base`.
pub(super) fn tolerance(base: Tolerance, map: &Map) -> Res<Tolerance> {
    let mut t = base;
    for (k, v) in map {
        let x = number(v)?;
        match k.as_str() {
            "min_score" => t.min_score = x,
            "pixel_threshold" => t.pixel_threshold = x as f32,
            "max_bad_fraction" => t.max_bad_fraction = x,
            other => {
                return Err(format!(
                    "tolerance: unknown field {other:?}; the fields are min_score, pixel_threshold, max_bad_fraction"
                )
                .into())
            }
        }
    }
    Ok(t)
}

pub(super) fn screenshot_name(name: &str) -> Res<()> {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if ok {
        Ok(())
    } else {
        Err(format!(
            "screenshot({name:?}): a name of letters, digits, - _ . please (it names a PNG file)"
        )
        .into())
    }
}

pub(super) fn keyframe(i: usize, map: &Map) -> Res<Keyframe> {
    let field = |name: &str| -> Res<f64> {
        let v = map.get(name).ok_or_else(|| {
            format!("camera_path: key {i} has no {name:?} (each key is #{{t, theta, phi, dist}})")
        })?;
        let x = number(v)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!("camera_path: key {i}: {name} is {x}").into())
        }
    };
    Ok(Keyframe {
        t: field("t")?,
        theta: field("theta")?,
        phi: field("phi")?,
        dist: field("dist")?,
    })
}

/// `probe`'s map: `hit`, the drawn position `x y z`, its normal `nx ny nz`, the exact surface
/// `sx sy sz` and `snx sny snz`, and the colour `r g b`.
pub(super) fn probe_map(p: &Probe) -> Map {
    let mut m = Map::new();
    m.insert("hit".into(), Dynamic::from_bool(p.hit));
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        m.insert((*axis).into(), Dynamic::from_float(p.position[i] as f64));
        m.insert(
            format!("n{axis}").into(),
            Dynamic::from_float(p.normal[i] as f64),
        );
        m.insert(
            format!("s{axis}").into(),
            Dynamic::from_float(p.surface_position[i] as f64),
        );
        m.insert(
            format!("sn{axis}").into(),
            Dynamic::from_float(p.surface_normal[i] as f64),
        );
    }
    m.insert("u".into(), Dynamic::from_float(p.texcoord[0] as f64));
    m.insert("v".into(), Dynamic::from_float(p.texcoord[1] as f64));
    for (i, c) in ["r", "g", "b"].iter().enumerate() {
        m.insert((*c).into(), Dynamic::from_float(p.color[i] as f64));
    }
    m
}
