//! Where a run's files are: the test scripts a path names, a script's goldens, and the
//! per-workspace file names of a grading run.

use std::path::{Path, PathBuf};

/// The test scripts that `paths` name: files as given, folders' `*.rhai` sorted by name.
/// A test script or folder that `relief test` cannot take.
#[derive(Debug, thiserror::Error)]
pub enum CollectError {
    #[error("{}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: no test scripts (*.rhai) in this folder", .0.display())]
    Empty(PathBuf),
    #[error("{}: no such test script or folder", .0.display())]
    Missing(PathBuf),
}

pub fn collect(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CollectError> {
    let mut scripts = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|source| CollectError::Read {
                    path: p.clone(),
                    source,
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "rhai") && f.is_file())
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(CollectError::Empty(p.clone()));
            }
            scripts.extend(found);
        } else if p.is_file() {
            scripts.push(p.clone());
        } else {
            return Err(CollectError::Missing(p.clone()));
        }
    }
    Ok(scripts)
}

/// `junit.xml` + `alice` -> `junit-alice.xml`: one file per workspace.
pub fn suffixed(path: &Path, name: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or("junit".into(), |s| s.to_string_lossy());
    let ext = path
        .extension()
        .map_or(String::new(), |e| format!(".{}", e.to_string_lossy()));
    path.with_file_name(format!("{stem}-{name}{ext}"))
}

/// Where a script's goldens live: `golden/<stem>/` in its own folder.
pub fn golden_dir(script: &Path) -> PathBuf {
    let stem = script
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    script
        .parent()
        .unwrap_or(Path::new("."))
        .join("golden")
        .join(stem)
}
