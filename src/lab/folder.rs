//! A lab as data (docs/instructors.md, "Write your own lab"): a folder of
//!
//! - `lab.toml`: the lab's `id` and `title`, nothing else (the requirements, their titles and
//!   points are the checks' `requirement()` calls);
//! - `reference/`: a workspace (`shaders/`, `scripts/`, `textures/`) whose shaders mark the
//!   parts a student writes ([`super::starter`]);
//! - `checks/`: the check scripts, with their goldens in `checks/golden/`;
//! - optionally a `README.md`, the lab statement given to the students with the starter.
//!
//! Anything else in the folder (hidden files, notes) is not read.
//!
//! A shader or a folder the reference lacks is relief's own (embedded), with relief's marks
//! removed, so a lab marks only the files it is about. The built-in labs are such folders,
//! embedded from the repository's `labs/`; tp6's reference is relief's own shaders, which
//! carry its marks.

use super::{starter, MarkError, Part};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

static BUILT_IN: include_dir::Dir = include_dir::include_dir!("$CARGO_MANIFEST_DIR/labs");

/// The built-in lab whose marks relief's own shaders carry: its reference is them.
pub const OWN_MARKS: &str = "tp6";

/// A file of a lab folder that is not what it must be, or a mark that makes no part: one
/// line, `file:line: what` (or `file: what`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{at}: {what}")]
pub struct LabError {
    pub at: String,
    pub what: String,
}

fn error(at: impl Into<String>, what: impl Into<String>) -> LabError {
    LabError {
        at: at.into(),
        what: what.into(),
    }
}

/// `lab.toml`.
#[derive(Debug, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    id: String,
    title: String,
}

/// A lab, read and whole: its reference has every shader of relief's set.
#[derive(Debug, Clone)]
pub struct Lab {
    pub id: String,
    pub title: String,
    /// How the lab's files are named in its lines: the folder as given, or a built-in lab's
    /// name, the folder `relief lab export NAME NAME` writes.
    pub shown: String,
    /// What [`resolve`] takes to read the lab again: the built-in lab's name or the folder.
    pub source: String,
    /// The reference's shaders: file name → text, every file of relief's set and any others
    /// the lab has.
    pub shaders: BTreeMap<String, String>,
    /// The reference's other files (`scripts/…`, `textures/…`): path → bytes. A folder it
    /// lacks is relief's own defaults.
    pub files: BTreeMap<String, Vec<u8>>,
    /// The checks, path inside `checks/` → bytes.
    pub checks: BTreeMap<String, Vec<u8>>,
    /// The lab statement, when the folder has a README.md.
    pub readme: Option<Vec<u8>>,
}

/// The names of the built-in labs, in order.
pub fn built_in_names() -> Vec<&'static str> {
    let mut names: Vec<&str> = BUILT_IN
        .dirs()
        .filter_map(|d| d.path().to_str())
        .filter(|n| BUILT_IN.get_file(format!("{n}/lab.toml")).is_some())
        .collect();
    // The course's own lab first.
    names.sort_by_key(|n| (*n != OWN_MARKS, *n));
    names
}

/// The lab that `--lab` names: a built-in lab's name, else a lab folder.
pub fn resolve(spec: &str) -> Result<Lab, LabError> {
    resolve_as(spec, &format!("--lab {spec}"))
}

/// [`resolve`], for an argument shown as `arg` in its error.
pub fn resolve_as(spec: &str, arg: &str) -> Result<Lab, LabError> {
    if let Some(lab) = built_in(spec) {
        return lab;
    }
    let dir = Path::new(spec);
    if dir.is_dir() {
        return open(dir);
    }
    Err(error(
        arg,
        format!(
            "no such lab; the labs are: {} (or give a lab folder: lab.toml, reference/, checks/)",
            built_in_names().join(", ")
        ),
    ))
}

/// The built-in lab `name`, if there is one.
pub fn built_in(name: &str) -> Option<Result<Lab, LabError>> {
    let dir = BUILT_IN.get_dir(name)?;
    let shown = name.to_string();
    let mut tree = Tree::default();
    collect_embedded(dir, dir.path(), &mut tree);
    Some(assemble(&shown, name, tree, name == OWN_MARKS))
}

/// The lab folder `dir`.
pub fn open(dir: &Path) -> Result<Lab, LabError> {
    let shown = crate::paths::shown(dir);
    let mut tree = Tree::default();
    collect_folder(dir, dir, &shown, &mut tree)?;
    assemble(&shown, &dir.to_string_lossy(), tree, false)
}

/// A lab folder's files, path (with `/`) → bytes.
#[derive(Default)]
struct Tree(BTreeMap<String, Vec<u8>>);

fn collect_embedded(dir: &include_dir::Dir, top: &Path, tree: &mut Tree) {
    for file in dir.files() {
        if let Ok(rel) = file.path().strip_prefix(top) {
            let rel = rel.to_string_lossy().replace('\\', "/");
            tree.0.insert(rel, file.contents().to_vec());
        }
    }
    for sub in dir.dirs() {
        collect_embedded(sub, top, tree);
    }
}

fn collect_folder(dir: &Path, top: &Path, shown: &str, tree: &mut Tree) -> Result<(), LabError> {
    let rel_of = |p: &Path| {
        p.strip_prefix(top)
            .unwrap_or(p)
            .to_string_lossy()
            .replace('\\', "/")
    };
    let entries =
        std::fs::read_dir(dir).map_err(|e| error(shown_in(shown, &rel_of(dir)), e.to_string()))?;
    for entry in entries {
        let path = entry
            .map_err(|e| error(shown_in(shown, &rel_of(dir)), e.to_string()))?
            .path();
        let rel = rel_of(&path);
        // A lab kept in a repository has its .git, an editor its swap files: not the lab's.
        if path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        {
            continue;
        }
        if path.is_dir() {
            collect_folder(&path, top, shown, tree)?;
        } else {
            let bytes =
                std::fs::read(&path).map_err(|e| error(shown_in(shown, &rel), e.to_string()))?;
            tree.0.insert(rel, bytes);
        }
    }
    Ok(())
}

/// `rel` inside the lab shown as `shown`.
pub fn shown_in(shown: &str, rel: &str) -> String {
    if rel.is_empty() {
        return shown.to_string();
    }
    format!("{}/{rel}", shown.trim_end_matches('/'))
}

/// The lab from its files: its manifest read, its reference whole, its marks well formed.
fn assemble(shown: &str, source: &str, tree: Tree, own_marks: bool) -> Result<Lab, LabError> {
    let mut tree = tree.0;
    let at = |rel: &str| shown_in(shown, rel);
    let manifest = tree.remove("lab.toml").ok_or_else(|| {
        error(
            at("lab.toml"),
            "missing: a lab folder has lab.toml (id, title), reference/ and checks/",
        )
    })?;
    let manifest = manifest_of(&at("lab.toml"), &manifest)?;
    let mut lab = Lab {
        id: manifest.id,
        title: manifest.title,
        shown: shown.to_string(),
        source: source.to_string(),
        shaders: BTreeMap::new(),
        files: BTreeMap::new(),
        checks: BTreeMap::new(),
        readme: tree.remove("README.md"),
    };
    for (rel, bytes) in tree {
        if let Some(name) = rel.strip_prefix("reference/shaders/") {
            let text = String::from_utf8(bytes).map_err(|_| error(at(&rel), "not UTF-8 text"))?;
            lab.shaders.insert(name.to_string(), text);
        } else if let Some(path) = rel.strip_prefix("reference/") {
            lab.files.insert(path.to_string(), bytes);
        } else if let Some(path) = rel.strip_prefix("checks/") {
            lab.checks.insert(path.to_string(), bytes);
        }
        // Anything else beside them (notes, a course's own files) is the instructor's.
    }
    if !lab.checks.keys().any(|p| p.ends_with(".rhai")) {
        return Err(error(
            at("checks"),
            "no check scripts (*.rhai): a lab needs its checks",
        ));
    }
    for (name, text) in crate::workspace::SHADERS {
        if !lab.shaders.contains_key(*name) {
            let text = if own_marks {
                text.to_string()
            } else {
                unmarked(text)
            };
            lab.shaders.insert(name.to_string(), text);
        }
    }
    for (name, text) in &lab.shaders {
        starter(text).map_err(|e| mark_error(&at(&format!("reference/shaders/{name}")), e))?;
    }
    Ok(lab)
}

fn mark_error(file: &str, e: MarkError) -> LabError {
    error(format!("{file}:{}", e.line), e.what)
}

/// `lab.toml`'s id and title, each checked.
fn manifest_of(shown: &str, bytes: &[u8]) -> Result<Manifest, LabError> {
    let text = std::str::from_utf8(bytes).map_err(|_| error(shown, "not UTF-8 text"))?;
    let manifest: Manifest = toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(1, |s| {
            text[..s.start.min(text.len())].lines().count().max(1)
        });
        let what = e.message().lines().next().unwrap_or_default().to_string();
        // serde names an unknown key without its place: its line is the key's own.
        let key = what
            .strip_prefix("unknown field `")
            .and_then(|r| r.split('`').next());
        let line = key
            .and_then(|k| text.lines().position(|l| l.trim_start().starts_with(k)))
            .map_or(line, |i| i + 1);
        let what = match key {
            Some(k) => format!(
                "unknown key {k:?}: a lab.toml has id and title only (the checks say the rest)"
            ),
            None => what,
        };
        error(format!("{shown}:{line}"), what)
    })?;
    let line_of = |key: &str| {
        text.lines()
            .position(|l| l.trim_start().starts_with(key))
            .map_or(1, |i| i + 1)
    };
    let good_id = manifest
        .id
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic())
        && manifest
            .id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-".contains(c));
    if !good_id {
        return Err(error(
            format!("{shown}:{}", line_of("id")),
            format!(
                "id {:?}: a lab's id is a short name of letters, digits, _ and - (such as \"tp6\")",
                manifest.id
            ),
        ));
    }
    if manifest.title.trim().is_empty() {
        return Err(error(
            format!("{shown}:{}", line_of("title")),
            "the lab needs a title",
        ));
    }
    Ok(manifest)
}

/// `text` without its lab marks: the reference's code kept, every `//@` line dropped.
pub fn unmarked(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        if !line.trim_start().starts_with("//@") {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

impl Lab {
    /// The lab's `lab.toml`, as written into a lab folder and a starter.
    pub fn manifest(&self) -> String {
        let m = Manifest {
            id: self.id.clone(),
            title: self.title.clone(),
        };
        toml::to_string(&m).unwrap_or_default()
    }

    /// Every marked part of the reference: its shader's name and the part.
    pub fn parts(&self) -> Vec<(String, Part)> {
        let mut out = Vec::new();
        for (name, text) in &self.shaders {
            // assemble() made sure every shader's marks cut.
            if let Ok((_, parts)) = starter(text) {
                out.extend(parts.into_iter().map(|p| (name.clone(), p)));
            }
        }
        out
    }

    /// The reference workspace's files, path inside it → bytes: the shaders as marked, the
    /// other files the lab has, relief's defaults for a folder it lacks.
    pub fn reference_files(&self) -> Vec<(String, Vec<u8>)> {
        let mut out: Vec<(String, Vec<u8>)> = self
            .shaders
            .iter()
            .map(|(n, t)| (format!("shaders/{n}"), t.clone().into_bytes()))
            .collect();
        out.extend(self.files.iter().map(|(p, b)| (p.clone(), b.clone())));
        let has = |dir: &str| self.files.keys().any(|p| p.starts_with(dir));
        if !has("scripts/") {
            let scripts = crate::workspace::SCRIPTS.iter();
            out.extend(scripts.map(|(n, t)| (format!("scripts/{n}"), t.as_bytes().to_vec())));
        }
        if !has("textures/") {
            let textures = crate::textures::EMBEDDED.iter();
            out.extend(textures.map(|(n, b)| (format!("textures/{n}"), b.to_vec())));
        }
        out
    }

    /// The student's starter, path inside the workspace → bytes: the reference with its parts
    /// cut, the checks, the lab's `lab.toml` (which lab the workspace is, for grading) and
    /// its README.md.
    pub fn starter_files(&self) -> Vec<(String, Vec<u8>)> {
        let mut out = self.reference_files();
        for (path, bytes) in &mut out {
            if path.starts_with("shaders/") {
                let text = String::from_utf8_lossy(bytes).to_string();
                // assemble() made sure every shader's marks cut.
                if let Ok((cut, _)) = starter(&text) {
                    *bytes = cut.into_bytes();
                }
            }
        }
        out.extend(self.own_files());
        out
    }

    /// The checks (`checks/…`), `lab.toml` and the README.md: what a starter and a lab
    /// folder both hold besides the reference.
    fn own_files(&self) -> Vec<(String, Vec<u8>)> {
        let mut out = self.check_files();
        out.push(("lab.toml".to_string(), self.manifest().into_bytes()));
        if let Some(readme) = &self.readme {
            out.push(("README.md".to_string(), readme.clone()));
        }
        out
    }

    /// The checks as files of a workspace or a lab folder (`checks/…`).
    pub fn check_files(&self) -> Vec<(String, Vec<u8>)> {
        let checks = self.checks.iter();
        checks
            .map(|(p, b)| (format!("checks/{p}"), b.clone()))
            .collect()
    }

    /// The lab as a folder: `lab.toml`, `reference/`, `checks/` and its README.md.
    pub fn folder_files(&self) -> Vec<(String, Vec<u8>)> {
        let mut out: Vec<(String, Vec<u8>)> = self
            .reference_files()
            .into_iter()
            .map(|(p, b)| (format!("reference/{p}"), b))
            .collect();
        out.extend(self.own_files());
        out
    }
}

/// Which lab the workspace `root` is, for grading it: the lab its `lab.toml` names when
/// relief has it built in; tp6 when it has none (a workspace of an older `relief init --lab
/// tp6`, or relief's own). None: a lab relief does not have (its reference is the
/// instructor's; `relief test --lab DIR` grades with it), or a `lab.toml` that cannot be read.
pub fn of_workspace(root: &Path) -> Option<Lab> {
    let path: PathBuf = root.join("lab.toml");
    // A file that leaves the workspace (a link) is never read.
    if path.exists() && !crate::confine::within(&path, root) {
        return None;
    }
    let id = match std::fs::read(&path) {
        Ok(bytes) => manifest_of(&crate::paths::shown(&path), &bytes).ok()?.id,
        Err(_) => OWN_MARKS.to_string(),
    };
    built_in(&id)?.ok()
}
