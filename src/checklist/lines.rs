//! A failure line as F2 shows it (docs/students.md, "The checklist (F2)"): named in the
//! workspace, with nothing of the checklist worker's temporary folder.

use std::path::Path;

/// A failure line as the panel shows it: the workspace's files named relative to it
/// (`checks/golden/e05/directional.png`), and none of the worker's temporary folder, where
/// a failed comparison leaves its pictures for `relief test --report` to show. A clause
/// (`; `-separated) that names that folder is left out, but for a trailing `[renderer]`;
/// a line that is nothing else keeps the names below the folder.
pub fn panel_line(line: &str, root: &Path, out_dir: &Path) -> String {
    let out = prefix(out_dir);
    let mut kept: Vec<&str> = Vec::new();
    let mut tail = None;
    for clause in line.split("; ") {
        if out.as_ref().is_some_and(|o| clause.contains(o.as_str())) {
            // `see A and B [OpenGL … on llvmpipe]`: what drew the frame stays.
            tail = clause
                .rfind(" [")
                .filter(|_| clause.ends_with(']'))
                .map(|at| &clause[at..]);
        } else {
            kept.push(clause);
            tail = None;
        }
    }
    let mut text = if kept.is_empty() {
        line.to_string()
    } else {
        kept.join("; ") + tail.unwrap_or_default()
    };
    for dir in [out, prefix(root)].into_iter().flatten() {
        text = strip_at_starts(&text, &dir);
    }
    text
}

/// `dir` as a displayed path's start, with its separator (`/tmp/st/`); None for a folder
/// that is no prefix worth cutting (an empty path, the root).
fn prefix(dir: &Path) -> Option<String> {
    let shown = dir.join("").display().to_string();
    (!shown.is_empty() && shown != std::path::MAIN_SEPARATOR_STR).then_some(shown)
}

/// `text` without `prefix` wherever a word starts with it.
fn strip_at_starts(text: &str, prefix: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    let mut at_start = true;
    while let Some(c) = rest.chars().next() {
        if at_start && rest.starts_with(prefix) {
            rest = &rest[prefix.len()..];
            at_start = false;
            continue;
        }
        at_start = c.is_whitespace() || matches!(c, '(' | '"' | '\'' | '`');
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checklist::tests::{golden_line, RENDERER};

    #[test]
    fn the_panel_names_goldens_in_the_workspace_and_no_temporary_path() {
        let (root, out) = ("/home/ana/tp6", "/tmp/relief-checklist-42");
        let shown = |line: &str| panel_line(line, Path::new(root), Path::new(out));
        assert_eq!(
            shown(&golden_line(root, out)),
            format!("e05/directional: differs from checks/golden/e05/directional.png: score 0.93408, 18963 of 135000 pixels differ (14.047%) {RENDERER}")
        );
        let unread = format!("{root}/checks/golden/e02/flat.png: cannot read golden (No such file); the actual image is {out}/e02/flat.actual.png; write it with --bless");
        assert_eq!(
            shown(&unread),
            "checks/golden/e02/flat.png: cannot read golden (No such file); write it with --bless"
        );
        // Nothing but the folder: the picture's name below it stays.
        assert_eq!(
            shown(&format!("F12: cannot write {out}/e01/relief-001.png")),
            "F12: cannot write e01/relief-001.png"
        );
        let script = format!("{root}/checks/e05.rhai:24:5: error: E5: the light's w is 0?");
        assert_eq!(
            shown(&script),
            "checks/e05.rhai:24:5: error: E5: the light's w is 0?"
        );
        // The root's name inside a word is no path of the workspace.
        let inside = "x/home/ana/tp6/y and (/home/ana/tp6/z)";
        assert_eq!(shown(inside), "x/home/ana/tp6/y and (z)");
        // A workspace given as `.`.
        let dot = panel_line("see ./checks/golden/a.png", Path::new("."), Path::new(out));
        assert_eq!(dot, "see checks/golden/a.png");
    }
}
