//! `relief check`: compiles every shader program of the workspaces headless and prints each
//! diagnostic as `file:line:col: error: message` (docs/cli.md).

use super::{failed, usage, Failure};
use crate::workspace::Workspace;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Checks `paths` (workspace folders, shaders/ folders or shader files; none: `root`).
pub fn check(
    root: &Path,
    paths: &[PathBuf],
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), Failure> {
    let targets: Vec<(PathBuf, Option<PathBuf>)> = if paths.is_empty() {
        vec![(root.to_path_buf(), None)]
    } else {
        paths
            .iter()
            .map(|p| crate::shader_check::resolve(p))
            .collect::<Result<_, _>>()
            .map_err(usage)?
    };
    let mut workspaces: Vec<(Workspace, Option<PathBuf>)> = targets
        .into_iter()
        .map(|(r, f)| Workspace::open(&r).map(|w| (w, f)))
        .collect::<Result<_, _>>()?;
    let headless = crate::gpu::headless::Headless::new().map_err(usage)?;
    let mut report = crate::shader_check::Report::default();
    for (ws, file) in &mut workspaces {
        crate::shader_check::check_workspace(&headless.gpu, ws, file.as_deref(), &mut report);
    }
    for line in &report.lines {
        let _ = writeln!(out, "{line}");
    }
    let summary = format!(
        "relief check: {} program(s), {} error(s)",
        report.programs, report.errors
    );
    if report.errors > 0 {
        return Err(failed(summary));
    }
    let _ = writeln!(err, "{summary}");
    Ok(())
}
