//! Points per requirement and workspace (docs/scripting.md, "Grading"): a requirement's
//! points are earned when every script that declares it passes in that workspace; there is
//! no partial credit within a requirement (split it into several requirements for that).
//! Then the files gradebooks import: CSV (Moodle, spreadsheets), Gradescope's
//! `results.json`, and a Markdown table for `GITHUB_STEP_SUMMARY`; the last two name the
//! relief that graded (CSV has no place for it that every gradebook's import skips).

use super::Report;
use crate::script::requirement::{id_order, Requirement};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One workspace's points, in the order of [`Grades::requirements`].
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub workspace: String,
    pub earned: Vec<f64>,
    /// Per requirement: the failure lines of its failing scripts (empty when earned).
    pub outputs: Vec<String>,
    pub total: f64,
}

#[derive(Debug, Default)]
pub struct Grades {
    /// Every requirement a script declared, E2 before E10.
    pub requirements: Vec<Requirement>,
    pub rows: Vec<Row>,
    /// The most a workspace can earn.
    pub max: f64,
    /// Declarations of one id with another title or points: `file:line: error: …`. The
    /// requirement earns nothing in any workspace until they agree.
    pub conflicts: Vec<String>,
}

/// Grades each workspace's report.
pub fn grade(graded: &[(String, Report)]) -> Grades {
    // The first declaration of each id, where it was made, and the scripts declaring it.
    let mut declared: BTreeMap<String, (Requirement, String)> = BTreeMap::new();
    let mut scripts: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut conflicts = Vec::new();
    let mut conflicted: BTreeSet<String> = BTreeSet::new();
    for (_, report) in graded {
        for case in &report.cases {
            for r in &case.requirements {
                let here = format!("{}:{}", case.file, r.line);
                match declared.get(&r.id) {
                    Some((first, at)) => {
                        if let Some(e) = r.conflict(first, at) {
                            let line = format!("{here}:1: error: {e}");
                            if !conflicts.contains(&line) {
                                conflicts.push(line);
                            }
                            conflicted.insert(r.id.clone());
                        }
                    }
                    None => {
                        declared.insert(r.id.clone(), (r.clone(), here));
                    }
                }
                let files = scripts.entry(r.id.clone()).or_default();
                if !files.contains(&case.file) {
                    files.push(case.file.clone());
                }
            }
        }
    }
    let mut requirements: Vec<Requirement> = declared.into_values().map(|(r, _)| r).collect();
    requirements.sort_by(|a, b| id_order(&a.id, &b.id));
    let rows = graded
        .iter()
        .map(|(workspace, report)| {
            let mut earned = Vec::new();
            let mut outputs = Vec::new();
            for r in &requirements {
                let mut why = Vec::new();
                for file in &scripts[&r.id] {
                    match report.cases.iter().find(|c| &c.file == file) {
                        Some(c) if c.failures.is_empty() => {}
                        Some(c) => why.extend(c.failures.iter().cloned()),
                        None => why.push(format!("{file}: not run")),
                    }
                }
                if conflicted.contains(&r.id) {
                    why.push(format!(
                        "{}: declared with different titles or points",
                        r.id
                    ));
                }
                earned.push(if why.is_empty() { r.points } else { 0.0 });
                outputs.push(super::shown(&why).join("\n"));
            }
            let total = earned.iter().sum();
            Row {
                workspace: workspace.clone(),
                earned,
                outputs,
                total,
            }
        })
        .collect();
    let max = requirements.iter().map(|r| r.points).sum();
    Grades {
        requirements,
        rows,
        max,
        conflicts,
    }
}

/// A CSV field, quoted when it must be (RFC 4180).
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

impl Grades {
    /// `workspace,E1,…,total` and a row per workspace.
    pub fn csv(&self) -> String {
        let mut out = String::from("workspace");
        for r in &self.requirements {
            out.push(',');
            out.push_str(&field(&r.id));
        }
        out.push_str(",total\n");
        for row in &self.rows {
            out.push_str(&field(&row.workspace));
            for e in &row.earned {
                out.push(',');
                out.push_str(&e.to_string());
            }
            out.push(',');
            out.push_str(&row.total.to_string());
            out.push('\n');
        }
        out
    }

    /// Gradescope's `results.json` for one workspace's row.
    pub fn gradescope(&self, row: &Row) -> String {
        let tests: Vec<serde_json::Value> = self
            .requirements
            .iter()
            .zip(&row.earned)
            .zip(&row.outputs)
            .map(|((r, earned), output)| {
                serde_json::json!({
                    "name": format!("{} {}", r.id, r.title),
                    "score": earned,
                    "max_score": r.points,
                    "output": if output.is_empty() { "passed".to_string() } else { output.clone() },
                    "visibility": "visible",
                })
            })
            .collect();
        let doc = serde_json::json!({
            "score": row.total,
            "output": graded_by(),
            "tests": tests,
        });
        serde_json::to_string_pretty(&doc).expect("JSON values serialise") + "\n"
    }

    /// A Markdown table: a row per workspace, a column per requirement and the total.
    pub fn markdown(&self) -> String {
        let mut out = String::from("| workspace |");
        for r in &self.requirements {
            out.push_str(&format!(" {} ({}) |", r.id, r.points));
        }
        out.push_str(&format!(" total ({}) |\n|---|", self.max));
        out.push_str(&"---:|".repeat(self.requirements.len() + 1));
        out.push('\n');
        for row in &self.rows {
            out.push_str(&format!("| {} |", row.workspace.replace('|', "\\|")));
            for (e, output) in row.earned.iter().zip(&row.outputs) {
                let mark = if output.is_empty() { "✓" } else { "✗" };
                out.push_str(&format!(" {mark} {e} |"));
            }
            out.push_str(&format!(" **{}** |\n", row.total));
        }
        out.push_str(&format!("\n{}\n", graded_by()));
        out
    }
}

/// Which relief graded: Gradescope shows it above the tests, the job summary below its table.
fn graded_by() -> String {
    format!("graded by relief {}", crate::version::VERSION)
}

/// The kinds of file `--grades` writes, from FILE's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Csv,
    Gradescope,
}

/// A `--grades` file that cannot be written: its extension names no format, or the write
/// failed.
#[derive(Debug, thiserror::Error)]
pub enum GradesError {
    #[error("--grades {}: expected a .csv file (a gradebook's import) or a .json file (Gradescope's results.json)", crate::paths::shown(.0))]
    Format(PathBuf),
    #[error("--grades {}: {source}", crate::paths::shown(path))]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl Format {
    /// `grades.csv` → CSV, `results.json` → Gradescope; anything else is an error line.
    pub fn of(path: &Path) -> Result<Format, GradesError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
        {
            Some(e) if e == "csv" => Ok(Format::Csv),
            Some(e) if e == "json" => Ok(Format::Gradescope),
            _ => Err(GradesError::Format(path.to_path_buf())),
        }
    }
}

/// Writes `grades` as `path` asks: one CSV, or one Gradescope file per workspace (the
/// workspace's name before the extension when there are several). Returns the files written.
pub fn write(path: &Path, grades: &Grades, several: bool) -> Result<Vec<PathBuf>, GradesError> {
    let files: Vec<(PathBuf, String)> = match Format::of(path)? {
        Format::Csv => vec![(path.to_path_buf(), grades.csv())],
        Format::Gradescope => grades
            .rows
            .iter()
            .map(|row| {
                let file = if several {
                    super::suffixed(path, &row.workspace)
                } else {
                    path.to_path_buf()
                };
                (file, grades.gradescope(row))
            })
            .collect(),
    };
    for (file, text) in &files {
        std::fs::write(file, text).map_err(|source| GradesError::Write {
            path: file.clone(),
            source,
        })?;
    }
    Ok(files.into_iter().map(|(f, _)| f).collect())
}
