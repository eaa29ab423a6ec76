//! What the window's panels show, as plain data: the reload machinery's status (filled in
//! by `live`), the checklist's results (filled in by `checklist`'s worker) and the
//! timeline's steps (filled in by the window from its session). `overlay` paints them and
//! needs none of the modules that fill them (ARCHITECTURE.md, "Layers").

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
    /// The last step key, when it could not go where it asked (a step the timeline does not
    /// have). Apart from `script_errors`: the scripts are fine, and the checklist runs.
    pub step_error: Option<String>,
}

/// One step of the timeline, as the step list (F3) shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub title: String,
    /// When it begins, in timeline seconds.
    pub t: f64,
    /// The play waits there for the next key.
    pub hold: bool,
    /// The step the play is in.
    pub current: bool,
}

/// What the step list shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Steps {
    /// In the order of the play.
    pub steps: Vec<Step>,
    /// The play waits at the current step's hold.
    pub held: bool,
}

/// The lines of an error's text, each distinct line once, in order: a file that several
/// stages include fails in each of them with the same `file:line:col: error: message`, and
/// the error panel shows it once.
pub fn error_lines(text: &str) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for line in text.lines() {
        if !lines.iter().any(|l| l == line) {
            lines.push(line.to_string());
        }
    }
    lines
}

/// One requirement as the panel shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub id: String,
    pub title: String,
    pub points: f64,
    pub passed: bool,
    /// A failing requirement's failure lines, as the panel shows them (empty when it
    /// passed).
    pub failures: Vec<String>,
}

/// The last complete run.
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    pub items: Vec<Item>,
    pub earned: f64,
    pub max: f64,
    /// Scripts that declare no requirement, with their failure lines (none: it passed).
    pub unlisted: Vec<(String, Vec<String>)>,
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
    /// The workspace's last reload failed: no check runs until a good save, and the
    /// results shown are the last good save's.
    pub broken: Option<Broken>,
}

/// What a reload left failing in the workspace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Broken {
    Shaders,
    Scripts,
    Both,
}

impl Broken {
    /// From the reload's errors; None when there are none.
    pub fn of(shaders_failed: bool, scripts_failed: bool) -> Option<Broken> {
        match (shaders_failed, scripts_failed) {
            (true, true) => Some(Broken::Both),
            (true, false) => Some(Broken::Shaders),
            (false, true) => Some(Broken::Scripts),
            (false, false) => None,
        }
    }

    /// The checklist's status line while it lasts.
    pub fn status(self) -> &'static str {
        match self {
            Broken::Shaders => "the shaders do not compile: the checks wait for a good save",
            Broken::Scripts => "a script does not load: the checks wait for a good save",
            Broken::Both => {
                "the shaders do not compile and a script does not load: the checks wait for a good save"
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_repeated_by_several_stages_is_one_line_in_order() {
        let common = "shaders/surface_common.glsl:40:1: error: syntax error, unexpected '}'";
        let other = "shaders/surface.frag:9:5: error: `x' undeclared";
        let near = "shaders/surface_common.glsl:41:1: error: syntax error, unexpected '}'";
        let text = [common, other, common, near, common].join("\n");
        assert_eq!(error_lines(&text), vec![common, other, near]);
        assert!(error_lines("").is_empty());
    }

    #[test]
    fn what_a_reload_left_failing() {
        assert_eq!(Broken::of(false, false), None);
        assert_eq!(Broken::of(true, false), Some(Broken::Shaders));
        assert_eq!(Broken::of(false, true), Some(Broken::Scripts));
        assert_eq!(Broken::of(true, true), Some(Broken::Both));
        for b in [Broken::Shaders, Broken::Scripts, Broken::Both] {
            assert!(
                b.status().ends_with("the checks wait for a good save"),
                "{b:?}"
            );
        }
        assert!(Broken::Shaders
            .status()
            .starts_with("the shaders do not compile"));
    }
}
