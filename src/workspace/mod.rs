//! The workspace: where relief finds shaders/, scripts/ and textures/ (docs/workspaces.md).
//!
//! A workspace is a directory. Each of its three folders is used when it exists; otherwise the
//! defaults embedded in the binary stand in, so an installed relief runs anywhere.
//! `relief init DIR` writes those defaults out for editing.

mod shaders;

pub use shaders::DefaultShaders;

use crate::script::{ScriptError, ScriptSet};
use crate::textures::{self, TextureError, TextureImage};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The default shader files, embedded at build time from the repo's own shaders/.
pub const SHADERS: &[(&str, &str)] = &[
    ("surface.vert", include_str!("../../shaders/surface.vert")),
    ("surface.tesc", include_str!("../../shaders/surface.tesc")),
    ("surface.tese", include_str!("../../shaders/surface.tese")),
    ("surface.frag", include_str!("../../shaders/surface.frag")),
    (
        "surface_common.glsl",
        include_str!("../../shaders/surface_common.glsl"),
    ),
    ("lighting.glsl", include_str!("../../shaders/lighting.glsl")),
    ("deco.vert", include_str!("../../shaders/deco.vert")),
    ("deco.frag", include_str!("../../shaders/deco.frag")),
    (
        "deco_wide.geom",
        include_str!("../../shaders/deco_wide.geom"),
    ),
    ("heat.geom", include_str!("../../shaders/heat.geom")),
    ("heat.frag", include_str!("../../shaders/heat.frag")),
];

/// Shader files that relief added after workspaces were first made: a workspace from an
/// older `relief init` lacks them, and the embedded default stands in (with one warning), so
/// upgrading relief never breaks a student's workspace. A missing file of the lab's own set is
/// an error (docs/errors.md).
pub const ADDED_SHADERS: &[&str] = &["deco_wide.geom", "heat.geom", "heat.frag"];

/// The default scripts, embedded like the shaders.
pub const SCRIPTS: &[(&str, &str)] =
    &[("surfaces.rhai", include_str!("../../scripts/surfaces.rhai"))];

/// The include that the scripts' surfaces become (see [`Workspace::load_scripts`]).
pub const GENERATED_SURFACES: &str = "surfaces.glsl";

#[derive(Debug, thiserror::Error)]
pub enum WorkspaceError {
    #[error("{0}: not a directory (give --root an existing folder)")]
    NotADirectory(String),
    /// A file or folder of `relief init` that could not be written.
    #[error("{path}: {source}")]
    Write {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

#[derive(Clone, Debug)]
pub struct Workspace {
    root: PathBuf,
    /// The SCRIPT argument, loaded after scripts/*.rhai.
    script: Option<PathBuf>,
    /// `surfaces.glsl` as generated from the scripts by the last successful load.
    generated: Option<String>,
    /// The scripts of the last successful load (their bindings run on key presses).
    scripts: Option<Arc<ScriptSet>>,
    /// Shader texts that stand in for the files of shaders/ of the same name: a lab's
    /// requirement graded with the reference's code in the other parts (`lab::graded`).
    overrides: Option<Arc<BTreeMap<String, String>>>,
}

/// Shows a path the way a user typed it, in diagnostics' shape (see [`crate::paths`]).
fn display(path: &Path) -> String {
    crate::paths::shown(path)
}

impl Workspace {
    pub fn open(root: impl Into<PathBuf>) -> Result<Workspace, WorkspaceError> {
        let root = root.into();
        if !root.is_dir() {
            return Err(WorkspaceError::NotADirectory(display(&root)));
        }
        Ok(Workspace {
            root,
            script: None,
            generated: None,
            scripts: None,
            overrides: None,
        })
    }

    /// Compiles `overrides` (file name → text) in place of those files of shaders/; errors
    /// still name the workspace's file. None: the files as they are.
    pub fn with_overrides(mut self, overrides: Option<Arc<BTreeMap<String, String>>>) -> Workspace {
        self.overrides = overrides;
        self
    }

    /// Adds the SCRIPT argument of a verb to the workspace's own scripts.
    pub fn with_script(mut self, script: Option<PathBuf>) -> Workspace {
        self.script = script;
        self
    }

    /// Sets or clears the SCRIPT argument (as [`Workspace::with_script`]).
    pub fn set_script(&mut self, script: Option<PathBuf>) {
        self.script = script;
    }

    /// The SCRIPT argument, if any.
    pub fn script(&self) -> Option<&Path> {
        self.script.as_deref()
    }

    /// The workspace's scripts/ folder, if it has one (else the embedded defaults are used).
    pub fn script_dir(&self) -> Option<PathBuf> {
        let dir = self.root.join("scripts");
        dir.is_dir().then_some(dir)
    }

    /// The scripts in load order: scripts/*.rhai sorted (or the embedded defaults), then
    /// the SCRIPT argument.
    pub fn script_sources(&self) -> Result<Vec<(String, String)>, ScriptError> {
        let read_error = |file: String, e: std::io::Error| ScriptError {
            file,
            line: 0,
            col: 0,
            message: e.to_string(),
        };
        let mut out = Vec::new();
        match self.script_dir() {
            Some(dir) => {
                let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                    .map_err(|e| read_error(display(&dir), e))?
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "rhai"))
                    .collect();
                files.sort();
                for f in files {
                    let text =
                        std::fs::read_to_string(&f).map_err(|e| read_error(display(&f), e))?;
                    out.push((display(&f), text));
                }
            }
            None => out.extend(
                SCRIPTS
                    .iter()
                    .map(|(n, t)| (format!("<embedded>/scripts/{n}"), t.to_string())),
            ),
        }
        if let Some(script) = &self.script {
            let text =
                std::fs::read_to_string(script).map_err(|e| read_error(display(script), e))?;
            out.push((display(script), text));
        }
        Ok(out)
    }

    /// Loads every script and, on success, makes its surfaces the shaders' `surfaces.glsl`.
    /// On failure the previous surfaces stay.
    pub fn load_scripts(&mut self) -> Result<Arc<ScriptSet>, ScriptError> {
        self.load_scripts_all().map_err(|errors| {
            errors
                .into_iter()
                .next()
                .expect("a failed load has an error")
        })
    }

    /// [`Workspace::load_scripts`] with every failing script's error, in order (the window's
    /// panel and `relief test` list them all). Nothing changes unless all of them load.
    pub fn load_scripts_all(&mut self) -> Result<Arc<ScriptSet>, Vec<ScriptError>> {
        let sources = self.script_sources().map_err(|e| vec![e])?;
        let (set, errors) = ScriptSet::load_each(&sources);
        if !errors.is_empty() {
            return Err(errors);
        }
        let set = Arc::new(set);
        self.generated = Some(set.glsl.clone());
        self.scripts = Some(set.clone());
        Ok(set)
    }

    /// Every script's errors, going on after one that fails; the surfaces of those that
    /// loaded become the programs' (so `relief check` still compiles every program).
    pub fn load_scripts_each(&mut self) -> Vec<ScriptError> {
        let sources = match self.script_sources() {
            Ok(sources) => sources,
            Err(e) => return vec![e],
        };
        let (set, errors) = ScriptSet::load_each(&sources);
        self.generated = Some(set.glsl.clone());
        if errors.is_empty() {
            self.scripts = Some(Arc::new(set));
        }
        errors
    }

    /// The embedded default scripts, for a window whose own scripts fail at start-up: it
    /// opens on these, and the first good save of the workspace's scripts replaces them.
    pub fn load_default_scripts(&mut self) -> Result<Arc<ScriptSet>, ScriptError> {
        let sources: Vec<(String, String)> = SCRIPTS
            .iter()
            .map(|(n, t)| (format!("<embedded>/scripts/{n}"), t.to_string()))
            .collect();
        let set = Arc::new(ScriptSet::load(&sources)?);
        self.generated = Some(set.glsl.clone());
        self.scripts = Some(set.clone());
        Ok(set)
    }

    /// The embedded default shaders with this workspace's generated surfaces: what a window
    /// whose own shaders fail at start-up draws with until their first good save.
    pub fn default_shaders(&self) -> DefaultShaders<'_> {
        DefaultShaders(self)
    }

    /// The scripts of the last successful load.
    pub fn scripts(&self) -> Option<&Arc<ScriptSet>> {
        self.scripts.as_ref()
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The workspace's shaders/ folder, if it has one (else the embedded defaults are used).
    pub fn shader_dir(&self) -> Option<PathBuf> {
        let dir = self.root.join("shaders");
        dir.is_dir().then_some(dir)
    }

    /// The workspace's textures/ folder, if it has one (else the embedded defaults are used).
    pub fn texture_dir(&self) -> Option<PathBuf> {
        let dir = self.root.join("textures");
        dir.is_dir().then_some(dir)
    }

    /// Decodes the texture cycle: the good textures in order, one error per bad file.
    pub fn load_textures(&self) -> (Vec<TextureImage>, Vec<TextureError>) {
        textures::load_all(self.texture_dir().as_deref())
    }

    /// A short description for logs and the overlay.
    pub fn describe(&self) -> String {
        let root = display(&self.root);
        let mut parts: Vec<String> = [
            ("shaders", self.shader_dir().is_some()),
            ("scripts", self.root.join("scripts").is_dir()),
            ("textures", self.texture_dir().is_some()),
        ]
        .iter()
        .filter(|(_, here)| *here)
        .map(|(name, _)| format!("{name}/"))
        .collect();
        if let Some(s) = &self.script {
            parts.push(display(s));
        }
        if parts.is_empty() {
            return "embedded defaults".to_string();
        }
        format!("{root}: {}", parts.join(" "))
    }

    /// Writes the embedded defaults into `dir` (created if needed). Existing files are kept
    /// and reported, never overwritten. Returns (written, kept) paths.
    pub fn init(dir: &Path) -> Result<(Vec<String>, Vec<String>), WorkspaceError> {
        let mut files: Vec<(String, Cow<[u8]>)> = Vec::new();
        let shaders = SHADERS
            .iter()
            .map(|(n, t)| (format!("shaders/{n}"), t.as_bytes().into()));
        files.extend(shaders);
        let scripts = SCRIPTS
            .iter()
            .map(|(n, t)| (format!("scripts/{n}"), t.as_bytes().into()));
        files.extend(scripts);
        let textures = textures::EMBEDDED.iter();
        files.extend(textures.map(|(n, b)| (format!("textures/{n}"), (*b).into())));
        write_files(dir, files)
    }
}

/// Writes `files` (a path inside `dir` with `/`, and its bytes) into `dir`, making folders as
/// needed: a starter, a lab folder, relief's defaults. Existing files are kept and reported,
/// never overwritten. Returns (written, kept) paths.
pub fn write_files<'a>(
    dir: &Path,
    files: impl IntoIterator<Item = (String, Cow<'a, [u8]>)>,
) -> Result<(Vec<String>, Vec<String>), WorkspaceError> {
    let mut written = Vec::new();
    let mut kept = Vec::new();
    let werr = |p: &Path, source| WorkspaceError::Write {
        path: display(p),
        source,
    };
    for (rel, bytes) in files {
        let path = rel
            .split('/')
            .fold(dir.to_path_buf(), |p, part| p.join(part));
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| werr(parent, e))?;
        }
        if path.exists() {
            kept.push(display(&path));
            continue;
        }
        std::fs::write(&path, bytes).map_err(|e| werr(&path, e))?;
        written.push(display(&path));
    }
    Ok((written, kept))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader_pp::Loader;

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("relief-ws-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn falls_back_to_embedded_and_init_writes_them() {
        let d = temp_dir("init");
        let ws = Workspace::open(&d).unwrap();
        let (text, shown) = ws.load("surface.tese").unwrap();
        assert!(shown.starts_with("<embedded>"));
        let (written, kept) = Workspace::init(&d).unwrap();
        assert_eq!(
            written.len(),
            SHADERS.len() + SCRIPTS.len() + textures::EMBEDDED.len()
        );
        assert!(kept.is_empty());
        let (text2, shown2) = ws.load("surface.tese").unwrap();
        assert_eq!(text, text2);
        assert!(shown2.ends_with("shaders/surface.tese"), "{shown2}");
        std::fs::write(d.join("shaders/surface.frag"), "edited").unwrap();
        let (_, kept) = Workspace::init(&d).unwrap();
        assert_eq!(
            kept.len(),
            SHADERS.len() + SCRIPTS.len() + textures::EMBEDDED.len()
        );
        assert_eq!(
            std::fs::read_to_string(d.join("shaders/surface.frag")).unwrap(),
            "edited"
        );
        std::fs::remove_file(d.join("shaders/surface.tesc")).unwrap();
        let err = ws.load("surface.tesc").unwrap_err().to_string();
        assert!(
            err.contains("shaders/surface.tesc") && err.contains("No such file"),
            "{err}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn an_older_workspace_gets_the_added_shaders_from_the_binary() {
        let d = temp_dir("older");
        Workspace::init(&d).unwrap();
        let ws = Workspace::open(&d).unwrap();
        for name in ADDED_SHADERS {
            std::fs::remove_file(d.join("shaders").join(name)).unwrap();
            let (text, shown) = ws.load(name).unwrap();
            assert_eq!(shown, format!("<embedded>/shaders/{name}"));
            let embedded = SHADERS.iter().find(|(n, _)| n == name).unwrap().1;
            assert_eq!(text, embedded);
        }
        // The lab's own files stay the workspace's: missing is an error.
        std::fs::remove_file(d.join("shaders/deco.frag")).unwrap();
        assert!(ws.load("deco.frag").is_err());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_missing_root_is_an_error() {
        let err = Workspace::open("/definitely/not/here").unwrap_err();
        assert_eq!(
            err.to_string(),
            "/definitely/not/here: not a directory (give --root an existing folder)"
        );
    }
}
