//! Named scene properties: `--set name=value`, `--print-state`, and the script `set`/`get`
//! (docs/cli.md). Each property has a type and a range; a bad value is an error that
//! names both. `table::PROPS` is the one table: every property's name, kind, range, reader and
//! writer in one row, and everything else here derives from it.

mod table;

use super::Scene;
use std::fmt;
pub use table::NAMES;
use table::{Access, PROPS};

/// What a name stands for in this scene: a row of `table::PROPS`, or a script param by index.
enum Resolved {
    Prop(Access),
    Param(usize),
}

/// A value given for a property, checked against the property's type and range.
struct Given<'a> {
    name: &'a str,
    value: &'a Value,
}

impl Given<'_> {
    fn type_error(&self, expected: &str) -> PropError {
        PropError::Type {
            name: self.name.to_string(),
            expected: expected.to_string(),
            got: self.value.to_string(),
        }
    }

    fn range_error(&self, min: &dyn fmt::Display, max: &dyn fmt::Display) -> PropError {
        PropError::Range {
            name: self.name.to_string(),
            got: self.value.to_string(),
            min: min.to_string(),
            max: max.to_string(),
        }
    }

    /// A finite number in `min..=max`; an integer counts.
    fn float(&self, (min, max): (f64, f64)) -> Result<f64, PropError> {
        let v = match *self.value {
            Value::Int(i) => i as f64,
            Value::Float(x) if x.is_finite() => x,
            _ => return Err(self.type_error("a number")),
        };
        if v < min || v > max {
            return Err(self.range_error(&min, &max));
        }
        Ok(v)
    }

    /// An integer in `min..=max`; a whole number counts.
    fn int(&self, (min, max): (i64, i64)) -> Result<i64, PropError> {
        let v = match *self.value {
            Value::Int(i) => i,
            Value::Float(x) if x.fract() == 0.0 => x as i64,
            _ => return Err(self.type_error("an integer")),
        };
        if v < min || v > max {
            return Err(self.range_error(&min, &max));
        }
        Ok(v)
    }

    /// A surface: its index in the f cycle, or its name.
    fn function(&self, names: &[String]) -> Result<i64, PropError> {
        let max = names.len().max(1) as i64 - 1;
        let index = match self.value {
            Value::Str(s) => names
                .iter()
                .position(|n| n == s)
                .ok_or_else(|| PropError::Type {
                    name: self.name.to_string(),
                    expected: format!("a surface index or name ({})", names.join(", ")),
                    got: s.clone(),
                })? as i64,
            Value::Int(i) => *i,
            Value::Float(x) if x.fract() == 0.0 => *x as i64,
            _ => return Err(self.type_error("a surface index or name")),
        };
        if index < 0 || index > max {
            return Err(self.range_error(&0, &max));
        }
        Ok(index)
    }

    /// One of `names`, in any case: its index.
    fn choice(&self, names: &[&str], expected: &str) -> Result<usize, PropError> {
        let found = match self.value {
            Value::Str(s) => names.iter().position(|n| n.eq_ignore_ascii_case(s)),
            _ => None,
        };
        found.ok_or_else(|| self.type_error(expected))
    }
}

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
    fn resolve(&self, name: &str) -> Result<Resolved, PropError> {
        if let Some(p) = PROPS.iter().find(|p| p.name == name) {
            return Ok(Resolved::Prop(p.access));
        }
        self.params
            .iter()
            .position(|p| p.name == name)
            .map(Resolved::Param)
            .ok_or_else(|| PropError::Unknown(name.to_string()))
    }

    /// Sets a property from its command-line spelling (`--set name=value`).
    pub fn set_str(&mut self, name: &str, text: &str) -> Result<(), PropError> {
        let type_error = |expected: &str| PropError::Type {
            name: name.to_string(),
            expected: expected.to_string(),
            got: text.to_string(),
        };
        let value = match self.resolve(name)? {
            Resolved::Prop(Access::Int { .. }) => {
                Value::Int(text.parse().map_err(|_| type_error("an integer"))?)
            }
            Resolved::Prop(Access::Function { .. }) => text
                .parse()
                .map(Value::Int)
                .unwrap_or_else(|_| Value::Str(text.to_string())),
            Resolved::Prop(Access::Float { .. }) | Resolved::Param(_) => Value::Float(
                text.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| type_error("a number"))?,
            ),
            Resolved::Prop(Access::Bool { .. }) => {
                Value::Bool(parse_bool(text).ok_or_else(|| type_error("true or false"))?)
            }
            Resolved::Prop(Access::Choice { .. }) => Value::Str(text.to_string()),
        };
        self.set(name, value)
    }

    /// Sets a property from a typed value; integers are accepted where numbers are expected.
    pub fn set(&mut self, name: &str, value: Value) -> Result<(), PropError> {
        let resolved = self.resolve(name)?;
        let given = Given {
            name,
            value: &value,
        };
        match resolved {
            Resolved::Prop(Access::Function { set, .. }) => {
                let index = given.function(&self.function_names)?;
                set(self, index);
            }
            Resolved::Prop(Access::Int { range, set, .. }) => {
                let v = given.int(range(self))?;
                set(self, v);
            }
            Resolved::Prop(Access::Float { range, set, .. }) => {
                let v = given.float(range)?;
                set(self, v);
            }
            Resolved::Param(i) => {
                let v = given.float((self.params[i].min, self.params[i].max))?;
                self.params[i].value = v;
            }
            Resolved::Prop(Access::Bool { set, .. }) => {
                let Value::Bool(b) = value else {
                    return Err(given.type_error("true or false"));
                };
                set(self, b);
            }
            Resolved::Prop(Access::Choice {
                names,
                expected,
                set,
                ..
            }) => {
                let index = given.choice(names, expected)?;
                set(self, index);
            }
        }
        Ok(())
    }

    /// Reads a property by name.
    pub fn get(&self, name: &str) -> Result<Value, PropError> {
        Ok(match self.resolve(name)? {
            Resolved::Prop(Access::Int { get, .. } | Access::Function { get, .. }) => {
                Value::Int(get(self))
            }
            Resolved::Prop(Access::Float { get, .. }) => Value::Float(get(self)),
            Resolved::Prop(Access::Bool { get, .. }) => Value::Bool(get(self)),
            Resolved::Prop(Access::Choice { names, get, .. }) => {
                Value::Str(names[get(self)].to_string())
            }
            Resolved::Param(i) => Value::Float(self.params[i].value),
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

#[cfg(test)]
mod tests;
