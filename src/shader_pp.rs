//! The shader preprocessor: `#include "file.glsl"`, defines, and a map from every assembled
//! line back to the file and line it came from, so driver logs name the user's file.
//!
//! It is pure text processing; the GL layer compiles what it produces, and
//! [`Assembled::diagnostics`] turns a driver log (Mesa, NVIDIA or AMD format) into
//! `file:line:col: error: message` lines.

use std::fmt;

/// Where one assembled line came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Origin {
    pub file: String,
    pub line: u32,
}

/// A shader's assembled source and its line map (`origins[i]` is line i+1).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Assembled {
    pub source: String,
    pub origins: Vec<Origin>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PpError {
    #[error("{file}: {reason}")]
    Read { file: String, reason: String },
    /// `at` is `file:line:col` of the `#include`; "error:" keeps the $gcc shape (src/paths.rs).
    #[error("{at}: error: cannot include {name:?}: {reason}")]
    Include {
        at: String,
        name: String,
        reason: String,
    },
    #[error("{at}: error: malformed #include (expected #include \"file.glsl\")")]
    Syntax { at: String },
}

/// Reads one shader file by its name relative to shaders/; returns (text, display path).
pub trait Loader {
    fn load(&self, name: &str) -> Result<(String, String), PpError>;
}

const MAX_DEPTH: usize = 16;
/// No real shader comes near this. Without a bound, a file included a few times by a file
/// included a few times, and so on (a chain of "diamonds"), assembles exponentially many
/// lines: twelve levels of three includes each took seconds, sixteen would take hours.
pub const MAX_LINES: usize = 100_000;

/// Assembles `entry` with its includes; `defines` go right after the `#version` line.
pub fn assemble(
    loader: &dyn Loader,
    entry: &str,
    defines: &[(String, String)],
) -> Result<Assembled, PpError> {
    let mut out = Assembled::default();
    let mut stack = Vec::new();
    let (text, display) = loader.load(entry)?;
    let mut pending_defines = Some(defines);
    include_into(
        loader,
        &text,
        &display,
        &mut out,
        &mut stack,
        &mut pending_defines,
    )?;
    Ok(out)
}

fn push(out: &mut Assembled, line: &str, file: &str, number: u32) {
    out.source.push_str(line);
    out.source.push('\n');
    out.origins.push(Origin {
        file: file.to_string(),
        line: number,
    });
}

fn include_into(
    loader: &dyn Loader,
    text: &str,
    display: &str,
    out: &mut Assembled,
    stack: &mut Vec<String>,
    defines: &mut Option<&[(String, String)]>,
) -> Result<(), PpError> {
    stack.push(display.to_string());
    for (index, line) in text.lines().enumerate() {
        let number = index as u32 + 1;
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix("#include") {
            let col = line[..line.len() - trimmed.len()].chars().count() + 1;
            let at = format!("{display}:{number}:{col}");
            let name = parse_include(rest).ok_or_else(|| PpError::Syntax { at: at.clone() })?;
            if stack.len() >= MAX_DEPTH {
                return Err(PpError::Include {
                    at,
                    name: name.to_string(),
                    reason: format!("includes nest deeper than {MAX_DEPTH}"),
                });
            }
            if out.origins.len() >= MAX_LINES {
                return Err(PpError::Include {
                    at,
                    name: name.to_string(),
                    reason: format!(
                        "the assembled shader passes {MAX_LINES} lines (a file included over and over?)"
                    ),
                });
            }
            let (child, child_display) = loader.load(name).map_err(|e| PpError::Include {
                at: at.clone(),
                name: name.to_string(),
                reason: match e {
                    PpError::Read { reason, .. } => reason,
                    other => other.to_string(),
                },
            })?;
            if stack.contains(&child_display) {
                return Err(PpError::Include {
                    at,
                    name: name.to_string(),
                    reason: "it includes itself (an include cycle)".to_string(),
                });
            }
            // Keep a marker line so that the include's own line maps somewhere sensible.
            push(out, &format!("// {line}"), display, number);
            include_into(loader, &child, &child_display, out, stack, defines)?;
            continue;
        }
        push(out, line, display, number);
        if trimmed.starts_with("#version") {
            if let Some(defs) = defines.take() {
                for (k, (name, value)) in defs.iter().enumerate() {
                    push(
                        out,
                        &format!("#define {name} {value}"),
                        "<defines>",
                        k as u32 + 1,
                    );
                }
            }
        }
    }
    stack.pop();
    Ok(())
}

fn parse_include(rest: &str) -> Option<&str> {
    // A trailing `// comment` is allowed.
    let rest = match rest.find("//") {
        Some(i) if rest[..i].matches('"').count() == 2 => &rest[..i],
        _ => rest,
    };
    let rest = rest.trim();
    let inner = rest.strip_prefix('"')?.strip_suffix('"')?;
    (!inner.is_empty() && !inner.contains('"')).then_some(inner)
}

/// One compiler message, mapped back to the user's file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub file: String,
    pub line: Option<u32>,
    pub col: Option<u32>,
    pub severity: String,
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.col {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": {}: {}", self.severity, self.message)
    }
}

/// A location as the driver printed it: (line, column, severity, message).
type Raw<'a> = (u32, Option<u32>, &'a str, &'a str);

/// Mesa: `0:12(5): error: msg`.
fn parse_mesa(l: &str) -> Option<Raw<'_>> {
    let (_, rest) = l.split_once(':')?;
    let (line, rest) = rest.split_once('(')?;
    let (col, rest) = rest.split_once("):")?;
    let (sev, msg) = rest.trim_start().split_once(':')?;
    Some((line.parse().ok()?, col.parse().ok(), sev.trim(), msg.trim()))
}

/// NVIDIA: `0(12) : error C0000: msg`.
fn parse_nvidia(l: &str) -> Option<Raw<'_>> {
    let (_, rest) = l.split_once('(')?;
    let (line, rest) = rest.split_once(')')?;
    let rest = rest.trim_start().strip_prefix(':')?;
    let (sev, msg) = rest.trim_start().split_once(':')?;
    let sev = sev.split_whitespace().next()?;
    Some((line.parse().ok()?, None, sev, msg.trim()))
}

/// AMD and others: `ERROR: 0:12: msg`.
fn parse_amd(l: &str) -> Option<Raw<'_>> {
    let (sev, rest) = l.split_once(':')?;
    let sev = match sev.trim() {
        "ERROR" => "error",
        "WARNING" => "warning",
        _ => return None,
    };
    let (_, rest) = rest.split_once(':')?;
    let (line, msg) = rest.split_once(':')?;
    Some((line.trim().parse().ok()?, None, sev, msg.trim()))
}

/// How a driver counts columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Columns {
    /// Columns are characters from the line start, 1-based.
    #[default]
    Exact,
    /// Mesa 22 counts each run of blanks as one column; we convert back to real columns.
    CollapsedBlanks,
}

/// Converts a column counted with every run of blanks as one (Mesa) to a real 1-based column.
pub fn real_column(line: &str, collapsed: u32) -> u32 {
    let mut counted = 0u32;
    let mut in_blank = false;
    for (i, ch) in line.chars().enumerate() {
        let blank = ch == ' ' || ch == '\t';
        if !(blank && in_blank) {
            counted += 1;
        }
        in_blank = blank;
        if counted >= collapsed {
            return i as u32 + 1;
        }
    }
    collapsed.max(1)
}

impl Assembled {
    /// The file and line of assembled line `line` (1-based).
    pub fn origin(&self, line: u32) -> Option<&Origin> {
        self.origins.get((line as usize).checked_sub(1)?)
    }

    /// Turns a driver log into diagnostics against the user's files. `fallback` names the
    /// file for messages that carry no line.
    pub fn diagnostics(&self, log: &str, fallback: &str, columns: Columns) -> Vec<Diagnostic> {
        log.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .map(|l| {
                match parse_mesa(l)
                    .or_else(|| parse_nvidia(l))
                    .or_else(|| parse_amd(l))
                {
                    Some((line, col, sev, msg)) => {
                        let origin = self.origin(line);
                        let col = match (columns, col) {
                            (Columns::CollapsedBlanks, Some(c)) => self
                                .source
                                .lines()
                                .nth((line as usize).saturating_sub(1))
                                .map(|text| real_column(text, c))
                                .or(Some(c)),
                            _ => col,
                        };
                        Diagnostic {
                            file: origin.map_or(fallback.to_string(), |o| o.file.clone()),
                            line: origin.map(|o| o.line).or(Some(line)),
                            col,
                            severity: sev.to_lowercase(),
                            message: msg.to_string(),
                        }
                    }
                    None => Diagnostic {
                        file: fallback.to_string(),
                        line: None,
                        col: None,
                        severity: "error".to_string(),
                        message: l.to_string(),
                    },
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
