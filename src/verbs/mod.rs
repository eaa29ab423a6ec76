//! The verbs of the command line, as library calls: the window, `shot`, `record`, `test`,
//! `check`, `transpile` and `init` (README, "Command line"). `src/main.rs` only parses the
//! arguments into these options and turns a [`Failure`] into its lines and exit code. Lines
//! meant for stdout go to the `out` each verb is given, its diagnostics (warnings, skipped
//! textures, summaries meant for a person) to its `err`.

mod check;
pub mod lab;
mod record;
mod shot;
mod test;

pub use check::check;
pub use record::{record, RecordOptions};
pub use shot::{shot, ShotOptions};
pub use test::{test, TestOptions};

// What the binary needs from the layers below, so that it uses `verbs` and `app` alone
// (ARCHITECTURE.md, "Layers").
pub use crate::render::Output;
pub use crate::script::timeline::MAX_SECONDS;
pub use crate::testrun::isolate::{default_jobs, Isolation, Limits};
pub use crate::testrun::Shard;
pub use crate::version::VERSION;

use crate::scene::{BindingError, Effect, Scene};
use crate::script::ScriptSet;
use crate::session::Session;
use crate::textures::TextureImage;
use crate::workspace::{Workspace, WorkspaceError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A verb that did not succeed. Its text is one line per problem (each gets the `relief: `
/// prefix unless it starts with `relief`); its kind is the exit code: 2 for bad usage or a
/// file that could not be read or written, 1 for what a check or test found.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad arguments or values, or input that does not load (a script, a shader): exit 2.
    #[error("{0}")]
    Usage(String),
    /// A file or stream that could not be read or written: exit 2.
    #[error(transparent)]
    Io(Box<dyn std::error::Error + Send + Sync>),
    /// What a check or test found: exit 1.
    #[error("{0}")]
    Failed(String),
}

impl Failure {
    /// The exit code of the binary (README, "Command line").
    pub fn code(&self) -> u8 {
        match self {
            Failure::Usage(_) | Failure::Io(_) => 2,
            Failure::Failed(_) => 1,
        }
    }
}

/// A file (or standard output) that could not be read or written, as the user named it.
#[derive(Debug, thiserror::Error)]
#[error("{what}: {source}")]
pub struct IoFailure {
    pub what: String,
    #[source]
    pub source: std::io::Error,
}

/// Bad usage or input that does not load: exit code 2.
pub fn usage(message: impl ToString) -> Failure {
    Failure::Usage(message.to_string())
}

/// `what` (a path as the user gave it, or a stream) could not be read or written: exit code 2.
pub fn io(what: impl ToString, source: std::io::Error) -> Failure {
    Failure::Io(Box::new(IoFailure {
        what: what.to_string(),
        source,
    }))
}

/// What a check or test found: exit code 1.
pub fn failed(message: impl ToString) -> Failure {
    Failure::Failed(message.to_string())
}

impl From<WorkspaceError> for Failure {
    fn from(e: WorkspaceError) -> Failure {
        match e {
            WorkspaceError::NotADirectory(_) => usage(e),
            WorkspaceError::Write { .. } => Failure::Io(Box::new(e)),
        }
    }
}

impl From<crate::capture::CaptureError> for Failure {
    fn from(e: crate::capture::CaptureError) -> Failure {
        Failure::Io(Box::new(e))
    }
}

impl From<crate::capture::record::RecordError> for Failure {
    fn from(e: crate::capture::record::RecordError) -> Failure {
        if e.is_io() {
            Failure::Io(Box::new(e))
        } else {
            usage(e)
        }
    }
}

impl From<crate::session::SessionError> for Failure {
    fn from(e: crate::session::SessionError) -> Failure {
        match e {
            crate::session::SessionError::Record(e) => e.into(),
            _ => usage(e),
        }
    }
}

impl From<crate::testrun::CollectError> for Failure {
    fn from(e: crate::testrun::CollectError) -> Failure {
        match e {
            crate::testrun::CollectError::Read { .. } => Failure::Io(Box::new(e)),
            _ => usage(e),
        }
    }
}

impl From<crate::testrun::grades::GradesError> for Failure {
    fn from(e: crate::testrun::grades::GradesError) -> Failure {
        match e {
            crate::testrun::grades::GradesError::Write { .. } => Failure::Io(Box::new(e)),
            _ => usage(e),
        }
    }
}

impl From<crate::testrun::ReportError> for Failure {
    fn from(e: crate::testrun::ReportError) -> Failure {
        Failure::Io(Box::new(e))
    }
}

/// The scene options every verb with a scene takes: `--keys`, `--set`, `--time`.
#[derive(Clone, Debug, Default)]
pub struct SceneOptions {
    /// Key presses applied in order, e.g. "f f g PAGEUP".
    pub keys: String,
    /// NAME=VALUE property settings, applied first, in order.
    pub sets: Vec<String>,
    /// Scene time in seconds (a script's timeline plays to it instead, in `shot`).
    pub time: Option<f64>,
}

/// Opens the workspace with the verb's SCRIPT and loads its scripts' surfaces (their
/// warnings are the set's, for the verb to print: [`say`]).
pub fn open_workspace(
    root: &Path,
    script: Option<PathBuf>,
) -> Result<(Workspace, Arc<ScriptSet>), Failure> {
    let mut workspace = Workspace::open(root)?.with_script(script);
    let set = workspace.load_scripts().map_err(usage)?;
    Ok((workspace, set))
}

/// Decodes the workspace's textures; a bad file is skipped, never fatal: its line comes back
/// beside the good ones, for the verb to print.
pub fn textures(workspace: &Workspace) -> (Vec<TextureImage>, Vec<String>) {
    let (good, bad) = workspace.load_textures();
    let skipped = bad
        .iter()
        .map(|e| format!("relief: {e} (skipped; the other textures stay)"))
        .collect();
    (good, skipped)
}

/// Writes each of `lines` on `err`, a line each.
pub fn say(err: &mut dyn Write, lines: impl IntoIterator<Item = impl std::fmt::Display>) {
    for line in lines {
        let _ = writeln!(err, "{line}");
    }
}

/// The lines of textures the driver refused, as a verb prints them.
fn refused_lines(refused: &[impl std::fmt::Display]) -> impl Iterator<Item = String> + '_ {
    refused.iter().map(|e| format!("relief: {e} (skipped)"))
}

/// The scripts' scene at `size` after the options: sets, then keys (a script's binding runs
/// for its key), then the time.
pub fn scene_from(
    options: &SceneOptions,
    size: (u32, u32),
    texture_count: usize,
    scripts: &ScriptSet,
) -> Result<Scene, Failure> {
    let mut scene = scripts.scene(size.0, size.1, texture_count);
    scene
        .configure_with(
            &options.sets,
            &options.keys,
            options.time,
            &mut |scene, key| {
                scripts
                    .press(key, scene)
                    .map(|effects| effects.last().copied().unwrap_or(Effect::None))
                    .map_err(|e| std::sync::Arc::new(e) as BindingError)
            },
        )
        .map_err(usage)?;
    Ok(scene)
}

/// `relief [SCRIPT]`: opens the window on the workspace at `root` and runs until it closes.
/// The window keeps `err` for its lines (saves, recordings, reload errors) while it is open.
pub fn window(
    root: &Path,
    script: Option<PathBuf>,
    options: &SceneOptions,
    mut err: Box<dyn Write>,
) -> Result<(), Failure> {
    if let Some(s) = &script {
        // `relief shoot`: a mistyped verb, not a script.
        if !s.exists() && s.extension().is_none() && s.components().count() == 1 {
            return Err(usage(format!(
                "{}: not a verb (shot, record, test, check, transpile, init, lab) nor a script file",
                s.display()
            )));
        }
    }
    // A student who left a script broken still gets the window: it opens on the embedded
    // default scripts under the error, and the first good save goes live (ARCHITECTURE.md,
    // "One session"). The headless verbs keep exit 2.
    let mut workspace = Workspace::open(root)?.with_script(script);
    let (surfaces, script_errors) = match workspace.load_scripts_all() {
        Ok(set) => (set, Vec::new()),
        Err(errors) => {
            let set = workspace.load_default_scripts().map_err(usage)?;
            (set, errors.iter().map(|e| e.to_string()).collect())
        }
    };
    say(&mut err, surfaces.warnings());
    let (images, skipped) = textures(&workspace);
    say(&mut err, skipped);
    let scene = scene_from(options, (900, 600), images.len(), &surfaces)?;
    let session = Session::new(surfaces, scene);
    crate::app::run(workspace, session, images, script_errors, err).map_err(usage)
}

/// `relief transpile SCRIPT`: the GLSL of the script's surfaces.
pub fn transpile(script: &Path, out: &mut dyn Write) -> Result<(), Failure> {
    let shown = crate::paths::shown(script);
    let source = std::fs::read_to_string(script).map_err(|e| io(&shown, e))?;
    let loaded = crate::script::Script::load(&shown, &source).map_err(failed)?;
    for s in &loaded.surfaces {
        let _ = writeln!(
            out,
            "// surface {:?}: {} (from `{}`)",
            s.name, s.glsl, s.function
        );
    }
    let _ = writeln!(out, "{}", loaded.glsl);
    Ok(())
}
