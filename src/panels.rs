//! What the window's panels show, as plain data: the reload machinery's status (filled in
//! by `live`) and the checklist's results (filled in by `checklist`'s worker). `overlay`
//! paints them and needs neither of the modules that fill them (ARCHITECTURE.md, "Layers").

/// What the user sees of the reload machinery (overlay, title, HUD).
#[derive(Clone, Debug, Default)]
pub struct Status {
    /// Current shader errors, `file:line:col: error: message` each; empty when all is well.
    pub shader_errors: Vec<String>,
    /// Texture problems from the last texture reload.
    pub texture_errors: Vec<String>,
    /// The script error of the last script reload (the previous surfaces stay).
    pub script_errors: Vec<String>,
    pub last_compile_ms: Option<f64>,
    /// Programs compiled since start (a rebuild of unchanged sources is not counted).
    pub compiles: u32,
    pub last_reload: Option<std::time::Instant>,
    /// A save building in the background: what it compiles, and for how long so far.
    pub compiling: Option<(String, std::time::Duration)>,
}

/// One requirement as the panel shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub id: String,
    pub title: String,
    pub points: f64,
    pub passed: bool,
    /// The first failure line of a failing requirement.
    pub failure: Option<String>,
}

/// The last complete run.
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    pub items: Vec<Item>,
    pub earned: f64,
    pub max: f64,
    /// Scripts that declare no requirement, with their first failure if they failed.
    pub unlisted: Vec<(String, Option<String>)>,
    /// Wall time from the request to the last result.
    pub seconds: f64,
}

/// What the panel shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct State {
    /// The latest complete run (kept on screen while the next one goes).
    pub results: Option<Results>,
    /// A run in progress: scripts done and scripts in all.
    pub running: Option<(usize, usize)>,
    /// Why there is nothing to run, or what stopped the run (one line).
    pub note: Option<String>,
    /// Runs finished since start.
    pub runs: u32,
}
