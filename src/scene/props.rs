//! Named scene properties (SPEC §4): `--set name=value`, `--print-state`, and later the script
//! `set`/`get`. Each property has a type and a range; a bad value is an error that names both.

use super::{camera, Scene, Stereo, TESS_MAX, TESS_MIN, Z_SCALE_LIMIT};
use std::fmt;

/// The property names, in the order `--print-state` prints them.
pub const NAMES: &[&str] = &[
    "tess_inner",
    "tess_outer",
    "z_scale",
    "function",
    "displace_texture",
    "color_texture",
    "displace",
    "show_normals",
    "wireframe",
    "axes",
    "stereo",
    "light",
    "light_positional",
    "local_viewer",
    "camera_theta",
    "camera_phi",
    "camera_dist",
    "paused",
    "time",
];

/// A property value, as typed by a script or parsed from the command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{}", (*x as f32)),
            Value::Str(s) => f.write_str(s),
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PropError {
    #[error("unknown property {0:?}; the properties are: {list}", list = NAMES.join(", "))]
    Unknown(String),
    #[error("{name}: expected {expected}, got {got:?}")]
    Type {
        name: String,
        expected: String,
        got: String,
    },
    #[error("{name}: {got} is out of range [{min}, {max}]")]
    Range {
        name: String,
        got: String,
        min: String,
        max: String,
    },
    #[error("expected name=value, got {0:?}")]
    Syntax(String),
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Int(i64, i64),
    /// An index up to this, or a surface name.
    Function(i64),
    Float(f64, f64),
    Bool,
    Stereo,
}

/// Splits `name=value` (as given to `--set`).
pub fn parse_assignment(text: &str) -> Result<(&str, &str), PropError> {
    match text.split_once('=') {
        Some((name, value)) if !name.trim().is_empty() => Ok((name.trim(), value.trim())),
        _ => Err(PropError::Syntax(text.to_string())),
    }
}

fn parse_bool(s: &str) -> Option<bool> {
    match s.to_ascii_lowercase().as_str() {
        "true" | "on" | "yes" | "1" => Some(true),
        "false" | "off" | "no" | "0" => Some(false),
        _ => None,
    }
}

impl Scene {
    fn kind(&self, name: &str) -> Option<Kind> {
        Some(match name {
            "tess_inner" | "tess_outer" => Kind::Int(TESS_MIN as i64, TESS_MAX as i64),
            "z_scale" => Kind::Float(-Z_SCALE_LIMIT as f64, Z_SCALE_LIMIT as f64),
            "function" => Kind::Function(self.function_names.len().max(1) as i64 - 1),
            "displace_texture" | "color_texture" => Kind::Int(0, self.texture_count as i64),
            "light" => Kind::Int(0, 1),
            "displace" | "show_normals" | "wireframe" | "axes" | "light_positional"
            | "local_viewer" | "paused" => Kind::Bool,
            "stereo" => Kind::Stereo,
            "camera_theta" => Kind::Float(-1e6, 1e6),
            "camera_phi" => Kind::Float(camera::PHI_MIN as f64, camera::PHI_MAX as f64),
            "camera_dist" => Kind::Float(0.1, 1000.0),
            "time" => Kind::Float(0.0, 1e9),
            _ => {
                let p = self.params.iter().find(|p| p.name == name)?;
                Kind::Float(p.min, p.max)
            }
        })
    }

    /// Sets a property from its command-line spelling (`--set name=value`).
    pub fn set_str(&mut self, name: &str, text: &str) -> Result<(), PropError> {
        let kind = self
            .kind(name)
            .ok_or_else(|| PropError::Unknown(name.to_string()))?;
        let type_error = |expected: &str| PropError::Type {
            name: name.to_string(),
            expected: expected.to_string(),
            got: text.to_string(),
        };
        let value = match kind {
            Kind::Int(..) => Value::Int(text.parse().map_err(|_| type_error("an integer"))?),
            Kind::Function(_) => text
                .parse()
                .map(Value::Int)
                .unwrap_or_else(|_| Value::Str(text.to_string())),
            Kind::Float(..) => Value::Float(
                text.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| type_error("a number"))?,
            ),
            Kind::Bool => Value::Bool(parse_bool(text).ok_or_else(|| type_error("true or false"))?),
            Kind::Stereo => Value::Str(text.to_string()),
        };
        self.set(name, value)
    }

    /// Sets a property from a typed value; integers are accepted where numbers are expected.
    pub fn set(&mut self, name: &str, value: Value) -> Result<(), PropError> {
        let kind = self
            .kind(name)
            .ok_or_else(|| PropError::Unknown(name.to_string()))?;
        let type_error = |expected: &str| PropError::Type {
            name: name.to_string(),
            expected: expected.to_string(),
            got: value.to_string(),
        };
        let range_error = |min: &dyn fmt::Display, max: &dyn fmt::Display| PropError::Range {
            name: name.to_string(),
            got: value.to_string(),
            min: min.to_string(),
            max: max.to_string(),
        };
        match kind {
            Kind::Function(max) => {
                let index = match &value {
                    Value::Str(s) => {
                        self.function_names
                            .iter()
                            .position(|n| n == s)
                            .ok_or_else(|| PropError::Type {
                                name: name.to_string(),
                                expected: format!(
                                    "a surface index or name ({})",
                                    self.function_names.join(", ")
                                ),
                                got: s.clone(),
                            })? as i64
                    }
                    Value::Int(i) => *i,
                    Value::Float(x) if x.fract() == 0.0 => *x as i64,
                    _ => return Err(type_error("a surface index or name")),
                };
                if index < 0 || index > max {
                    return Err(range_error(&0, &max));
                }
                self.assign_int(name, index);
            }
            Kind::Int(min, max) => {
                let v = match value {
                    Value::Int(i) => i,
                    Value::Float(x) if x.fract() == 0.0 => x as i64,
                    _ => return Err(type_error("an integer")),
                };
                if v < min || v > max {
                    return Err(range_error(&min, &max));
                }
                self.assign_int(name, v);
            }
            Kind::Float(min, max) => {
                let v = match value {
                    Value::Int(i) => i as f64,
                    Value::Float(x) if x.is_finite() => x,
                    _ => return Err(type_error("a number")),
                };
                if v < min || v > max {
                    return Err(range_error(&min, &max));
                }
                self.assign_float(name, v);
            }
            Kind::Bool => {
                let Value::Bool(b) = value else {
                    return Err(type_error("true or false"));
                };
                self.assign_bool(name, b);
            }
            Kind::Stereo => {
                let found = match &value {
                    Value::Str(s) => Stereo::NAMES.iter().position(|n| n.eq_ignore_ascii_case(s)),
                    _ => None,
                };
                let Some(index) = found else {
                    return Err(type_error("mono, anaglyph or double (or left, right)"));
                };
                self.stereo = Stereo::ALL[index];
            }
        }
        Ok(())
    }

    fn assign_int(&mut self, name: &str, v: i64) {
        let u = v as u32;
        match name {
            "tess_inner" => self.tess_inner = u,
            "tess_outer" => self.tess_outer = u,
            "function" => {
                self.function = u as usize;
                self.displace_texture = 0;
            }
            "displace_texture" => {
                self.displace_texture = u as usize;
                if u != 0 {
                    self.function = 0;
                }
            }
            "color_texture" => self.color_texture = u as usize,
            "light" => self.light = u as usize,
            _ => unreachable!("{name} is not an integer property"),
        }
    }

    fn assign_float(&mut self, name: &str, v: f64) {
        match name {
            "z_scale" => self.z_scale = v as f32,
            "camera_theta" => self.camera.theta = v as f32,
            "camera_phi" => self.camera.phi = v as f32,
            "camera_dist" => self.camera.dist = v as f32,
            "time" => {
                // While the animation runs, moving the clock forward runs it; paused, the
                // clock is simply set (scripts read it).
                if !self.paused && v > self.time {
                    self.apply(super::Command::Advance(v - self.time));
                }
                self.time = v;
            }
            _ => {
                if let Some(p) = self.params.iter_mut().find(|p| p.name == name) {
                    p.value = v;
                }
            }
        }
    }

    fn assign_bool(&mut self, name: &str, b: bool) {
        match name {
            "displace" => self.displace = b,
            "show_normals" => self.show_normals = b,
            "wireframe" => self.wireframe = b,
            "axes" => self.axes = b,
            "light_positional" => self.light_positional = b,
            "local_viewer" => self.local_viewer = b,
            "paused" => self.paused = b,
            _ => unreachable!("{name} is not a boolean property"),
        }
    }

    /// Reads a property by name.
    pub fn get(&self, name: &str) -> Result<Value, PropError> {
        Ok(match name {
            "tess_inner" => Value::Int(self.tess_inner as i64),
            "tess_outer" => Value::Int(self.tess_outer as i64),
            "z_scale" => Value::Float(self.z_scale as f64),
            "function" => Value::Int(self.function as i64),
            "displace_texture" => Value::Int(self.displace_texture as i64),
            "color_texture" => Value::Int(self.color_texture as i64),
            "displace" => Value::Bool(self.displace),
            "show_normals" => Value::Bool(self.show_normals),
            "wireframe" => Value::Bool(self.wireframe),
            "axes" => Value::Bool(self.axes),
            "stereo" => Value::Str(self.stereo.name().to_string()),
            "light" => Value::Int(self.light as i64),
            "light_positional" => Value::Bool(self.light_positional),
            "local_viewer" => Value::Bool(self.local_viewer),
            "camera_theta" => Value::Float(self.camera.theta as f64),
            "camera_phi" => Value::Float(self.camera.phi as f64),
            "camera_dist" => Value::Float(self.camera.dist as f64),
            "paused" => Value::Bool(self.paused),
            "time" => Value::Float(self.time),
            _ => match self.params.iter().find(|p| p.name == name) {
                Some(p) => Value::Float(p.value),
                None => return Err(PropError::Unknown(name.to_string())),
            },
        })
    }

    /// `name=value` lines for every property, plus the light positions, for `--print-state`.
    pub fn state_lines(&self) -> Vec<String> {
        let mut lines: Vec<String> = NAMES
            .iter()
            .filter_map(|n| self.get(n).ok().map(|v| format!("{n}={v}")))
            .collect();
        for p in &self.params {
            lines.push(format!("{}={}", p.name, p.value as f32));
        }
        for (i, p) in self.lights.iter().enumerate() {
            lines.push(format!("light{i}_position={},{},{}", p.x, p.y, p.z));
        }
        lines
    }
}
