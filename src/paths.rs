//! How diagnostics show paths. Every `file:line:col: error: message` line relief prints
//! (shaders, includes, scripts, `relief check`) must stay clickable in editors, VS Code's
//! `$gcc` problem matcher included (docs/cli.md), whose pattern is
//! `^(.*?):(\d+):(\d*):?\s+(?:fatal\s+)?(warning|error):\s+(.*)$`. On Windows:
//! - backslashes and a drive letter's colon are fine: the lazy file group grows past `C:`
//!   to the first `:line:`, and no other colon can be in a Windows path;
//! - the verbatim prefix `\\?\` that `canonicalize()` gives is not: VS Code cannot open such
//!   a path, so it is stripped (`\\?\UNC\server\share` becomes `\\server\share`);
//! - a leading `./` or `.\` is dropped, so a path reads as typed: `shaders\x.frag`.

use std::path::Path;

/// `path` as diagnostics print it.
pub fn shown(path: &Path) -> String {
    shown_str(&path.display().to_string())
}

/// [`shown`] on an already displayed path.
pub fn shown_str(path: &str) -> String {
    let path = if let Some(rest) = path.strip_prefix(r"\\?\UNC\") {
        format!(r"\\{rest}")
    } else {
        path.strip_prefix(r"\\?\").unwrap_or(path).to_string()
    };
    match path.strip_prefix("./").or_else(|| path.strip_prefix(".\\")) {
        Some(rest) if !rest.is_empty() => rest.to_string(),
        _ => path,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::ScriptError;
    use crate::shader_pp::{Diagnostic, PpError};

    #[test]
    fn verbatim_prefixes_and_dot_slashes_go() {
        let cases = [
            (r"\\?\C:\lab\shaders\x.frag", r"C:\lab\shaders\x.frag"),
            (
                r"\\?\UNC\server\share\lab\x.frag",
                r"\\server\share\lab\x.frag",
            ),
            (r".\shaders\surface.frag", r"shaders\surface.frag"),
            ("./shaders/surface.frag", "shaders/surface.frag"),
            (r"C:\lab\shaders\x.frag", r"C:\lab\shaders\x.frag"),
            (r"\\server\share\x.frag", r"\\server\share\x.frag"),
            (r"..\x.frag", r"..\x.frag"),
            ("shaders/x.frag", "shaders/x.frag"),
            (".", "."),
        ];
        for (raw, want) in cases {
            assert_eq!(shown_str(raw), want, "{raw}");
        }
    }

    /// VS Code's `$gcc` problem matcher: (file, line, column, severity, message).
    fn gcc(line: &str) -> Option<(String, u32, Option<u32>, String, String)> {
        let re = regex::Regex::new(r"^(.*?):(\d+):(\d*):?\s+(?:fatal\s+)?(warning|error):\s+(.*)$")
            .unwrap();
        let c = re.captures(line)?;
        Some((
            c[1].to_string(),
            c[2].parse().unwrap(),
            c[3].parse().ok(),
            c[4].to_string(),
            c[5].to_string(),
        ))
    }

    #[test]
    fn windows_diagnostics_match_vs_codes_gcc_problem_matcher() {
        let message = "syntax error, unexpected NEW_IDENTIFIER, expecting end of file";
        for (raw, file) in [
            (r"shaders\surface.frag", r"shaders\surface.frag"),
            (r"C:\lab\shaders\x.frag", r"C:\lab\shaders\x.frag"),
            (r"\\?\C:\lab\shaders\x.frag", r"C:\lab\shaders\x.frag"),
            (r"\\?\UNC\pc\share\lab\x.frag", r"\\pc\share\lab\x.frag"),
            (r".\shaders\surface.frag", r"shaders\surface.frag"),
            ("lab/shaders/surface.frag", "lab/shaders/surface.frag"),
        ] {
            let shader = Diagnostic {
                file: shown_str(raw),
                line: Some(37),
                col: Some(1),
                severity: "error".into(),
                message: message.into(),
            };
            let (f, l, c, s, m) = gcc(&shader.to_string()).expect("matches $gcc");
            assert_eq!((f.as_str(), l, c, s.as_str()), (file, 37, Some(1), "error"));
            assert_eq!(m, message);
            // A driver that reports no column (NVIDIA, AMD).
            let no_col = Diagnostic {
                col: None,
                ..shader
            };
            let (f, l, c, _, _) = gcc(&no_col.to_string()).expect("matches $gcc");
            assert_eq!((f.as_str(), l, c), (file, 37, None));
            let script = ScriptError {
                file: shown_str(raw),
                line: 3,
                col: 24,
                message: "Unexpected '*'".into(),
            };
            let (f, l, c, s, m) = gcc(&script.to_string()).expect("matches $gcc");
            assert_eq!((f.as_str(), l, c, s.as_str()), (file, 3, Some(24), "error"));
            assert_eq!(m, "Unexpected '*'");
            let include = PpError::Include {
                at: format!("{}:33:1", shown_str(raw)),
                name: "nope.glsl".into(),
                reason: "The system cannot find the file specified. (os error 2)".into(),
            };
            let (f, l, c, s, _) = gcc(&include.to_string()).expect("matches $gcc");
            assert_eq!((f.as_str(), l, c, s.as_str()), (file, 33, Some(1), "error"));
        }
    }
}
