//! `relief check [PATH...]`: compile every shader program of a workspace headless and report
//! all diagnostics in `file:line:col: severity: message` form, for people and editors.

use crate::gpu::Gpu;
use crate::render::{Kind, Sources};
use crate::shader_pp::Loader;
use crate::workspace::Workspace;
use std::path::{Path, PathBuf};

/// The outcome of checking one or more workspaces.
#[derive(Debug, Default)]
pub struct Report {
    /// Diagnostics, one per line, in compiler style.
    pub lines: Vec<String>,
    pub errors: usize,
    pub programs: usize,
}

/// A `relief check` PATH that does not exist.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: no such file or folder", .0.display())]
pub struct NoSuchPath(pub PathBuf);

/// The workspace a PATH names: a workspace folder, its shaders/ folder, or a file in it.
/// Returns the root and, for a file, the file itself.
pub fn resolve(path: &Path) -> Result<(PathBuf, Option<PathBuf>), NoSuchPath> {
    if !path.exists() {
        return Err(NoSuchPath(path.to_path_buf()));
    }
    if path.is_file() {
        let dir = path.parent().unwrap_or(Path::new("."));
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        // A file in shaders/ or scripts/ belongs to the workspace above that folder.
        let root = if dir
            .file_name()
            .is_some_and(|n| n == "shaders" || n == "scripts")
        {
            dir.parent().unwrap_or(Path::new(".")).to_path_buf()
        } else {
            dir.to_path_buf()
        };
        let root = if root.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            root
        };
        return Ok((root, Some(path.to_path_buf())));
    }
    // A workspace's shaders/ or scripts/ folder stands for the workspace.
    let is_part =
        |name: &str| path.file_name().is_some_and(|n| n == name) && !path.join(name).is_dir();
    if is_part("shaders") || is_part("scripts") {
        let parent = path.parent().unwrap_or(Path::new("."));
        let parent = if parent.as_os_str().is_empty() {
            Path::new(".")
        } else {
            parent
        };
        return Ok((parent.to_path_buf(), None));
    }
    Ok((path.to_path_buf(), None))
}

/// Checks every program of `workspace`; `file`, if given, must be one of their sources.
pub fn check_workspace(
    gpu: &Gpu,
    workspace: &mut Workspace,
    file: Option<&Path>,
    report: &mut Report,
) {
    let mut used = Vec::new();
    // A script outside the workspace's scripts/ is checked as a verb's SCRIPT argument would
    // load it: after the workspace's own scripts, into the same programs.
    if let Some(file) = file.filter(|f| is_script(f)) {
        let own = workspace.script_dir().is_some_and(|dir| {
            let canonical = |p: &Path| p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
            file.parent().map(canonical) == Some(canonical(&dir))
        });
        if !own {
            workspace.set_script(Some(file.to_path_buf()));
        }
    }
    // Scripts first: their surfaces are part of the surface programs. Every script's errors,
    // the FILE's first; the programs are compiled with the surfaces of those that loaded.
    let mut errors = workspace.load_scripts_each();
    if let Some(file) = file.filter(|f| is_script(f)) {
        let shown = crate::paths::shown(file);
        errors.sort_by_key(|e| !(e.file == shown || Path::new(&e.file) == file));
    }
    for e in errors {
        report.errors += 1;
        report.lines.push(e.to_string());
    }
    let workspace: &Workspace = workspace;
    let mut seen = std::collections::HashSet::new();
    for kind in Kind::ALL {
        report.programs += 1;
        let result = Sources::assemble(workspace as &dyn Loader, kind).and_then(|sources| {
            used.extend(sources.files());
            sources.link(gpu).map(|_| ())
        });
        if let Err(e) = result {
            // The variants share files: report each message once.
            for line in e.to_string().lines().filter(|l| seen.insert(l.to_string())) {
                if line.contains(": error: ") || !line.contains(": warning: ") {
                    report.errors += 1;
                }
                report.lines.push(line.to_string());
            }
        }
    }
    if let Some(file) = file.filter(|f| !is_script(f)) {
        let canonical = |p: &Path| p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
        let wanted = canonical(file);
        if !used.iter().any(|u| canonical(Path::new(u)) == wanted) {
            report.lines.push(format!(
                "{}: warning: no program uses this file (relief compiles surface.* and deco.* and what they include)",
                file.display()
            ));
        }
    }
    let (_, bad) = workspace.load_textures();
    for e in bad {
        report.lines.push(format!(
            "{}: warning: {} (the texture is skipped)",
            e.file, e.reason
        ));
    }
}

fn is_script(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("rhai"))
}
