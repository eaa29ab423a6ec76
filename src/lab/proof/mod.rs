//! `relief lab check`: a lab proves itself (docs/instructors.md, "Prove your lab").
//!
//! 1. **Well formed.** Every marked part names a requirement that a check declares; the
//!    requirements with no marked part are given (tp6's E10–E12).
//! 2. **Reference and starter.** The reference earns full marks; the starter compiles and
//!    loses exactly the requirements whose parts it cuts.
//! 3. **Mutation.** Each marked part of the reference is broken on purpose, one plausible bug
//!    at a time ([`super::mutate`]), in a workspace that is the reference everywhere else, and
//!    graded in child processes like a student's: first by its own requirement's checks, then,
//!    for a mutant they let through, by the others'. A mutant that no check kills and whose
//!    every check read exactly what the reference's did (probes, counts, screenshots) is
//!    equivalent, counted apart; the others survived.
//!
//! Each workspace it grades is written under a scratch folder, one per run.

mod mutation;
mod table;

use super::mutate::{self, Kind};
use super::{folder, Lab};
use crate::testrun::isolate::{self, Isolation};
use crate::testrun::{self, Case, Options, Report};
use std::borrow::Cow;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use table::{json, table};

/// How a proof runs.
pub struct ProofOptions {
    /// At most this many mutants of each marked part.
    pub max_mutants: usize,
    /// Mutants graded side by side.
    pub jobs: usize,
    /// The children that grade.
    pub isolation: Isolation,
    /// Where the reference, the starter and the mutants are written (emptied first).
    pub scratch: PathBuf,
}

/// What a lab proved.
#[derive(Debug, Default, serde::Serialize)]
pub struct Proof {
    pub lab: String,
    pub title: String,
    /// What is wrong with the lab, one line each; none: the lab passes.
    pub problems: Vec<String>,
    /// The requirements a check declares and no part marks: the given ones.
    pub given: Vec<String>,
    /// The reference's points, and the most there are.
    pub reference_points: (f64, f64),
    /// The requirements the starter loses.
    pub starter_loses: Vec<String>,
    /// Each marked requirement's mutants, in the checks' order.
    pub requirements: Vec<Mutated>,
}

/// One requirement's mutants and what became of them.
#[derive(Debug, Default, serde::Serialize)]
pub struct Mutated {
    pub id: String,
    pub title: String,
    pub parts: usize,
    pub mutants: usize,
    pub killed: usize,
    /// Killed only by another requirement's checks.
    pub by_others: Vec<Outcome>,
    pub survived: Vec<Outcome>,
    pub equivalent: Vec<Outcome>,
    /// Mutants that do not compile: no test of the checks, counted apart.
    pub uncompiled: usize,
}

impl Mutated {
    /// The share of the non-equivalent, compiling mutants that the requirement's own checks
    /// kill; None when there are none.
    pub fn score(&self) -> Option<f64> {
        let n = self.killed + self.by_others.len() + self.survived.len();
        (n > 0).then(|| self.killed as f64 / n as f64)
    }
}

/// A mutant the requirement's own checks let through: where, what, and who killed it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Outcome {
    /// `reference/shaders/NAME:LINE` inside the lab.
    pub at: String,
    pub kind: Kind,
    pub from: String,
    pub to: String,
    /// The requirements whose checks killed it.
    pub killed_by: Vec<String>,
}

/// One mutant on its way through the grading.
struct Trial {
    requirement: String,
    outcome: Outcome,
    root: PathBuf,
}

/// Proves `lab`; `say` hears what it is doing, a line at a time.
pub fn prove(lab: &Lab, opts: &ProofOptions, say: &mut dyn FnMut(&str)) -> Proof {
    let mut proof = Proof {
        lab: lab.id.clone(),
        title: lab.title.clone(),
        ..Proof::default()
    };
    if let Err(e) = prepare(&opts.scratch) {
        proof.problems.push(e);
        return proof;
    }
    let lab = Arc::new(lab.clone());
    let checks = opts.scratch.join("checks");
    let scripts = match write(
        &checks,
        lab.checks.iter().map(|(p, b)| (p.clone(), b.clone())),
    )
    .and_then(|()| testrun::collect(std::slice::from_ref(&checks)).map_err(|e| e.to_string()))
    {
        Ok(s) => s,
        Err(e) => {
            proof.problems.push(e);
            return proof;
        }
    };
    say("the reference, graded");
    let reference = grade(&lab, "reference", lab.reference_files(), &scripts, opts);
    let declared = declarations(&reference);
    well_formed(&lab, &declared, &mut proof);
    held_to_full_marks(&lab, &reference, &mut proof);
    say("the starter, graded");
    let starter = grade(&lab, "starter", lab.starter_files(), &scripts, opts);
    loses_its_cuts(&lab, &declared, &starter, &mut proof);
    if reference.cases.iter().any(|c| !c.failures.is_empty()) {
        proof
            .problems
            .push("mutation: not run, since the reference does not pass its own checks".into());
        relabel(&mut proof, &lab, opts);
        return proof;
    }
    mutation::run(&lab, &declared, &reference, &scripts, opts, say, &mut proof);
    relabel(&mut proof, &lab, opts);
    proof
}

/// The lines name the lab's own files, not their copies in the scratch folder.
fn relabel(proof: &mut Proof, lab: &Lab, opts: &ProofOptions) {
    let copy = crate::paths::shown(&opts.scratch.join("checks"));
    let own = folder::shown_in(&lab.shown, "checks");
    for line in &mut proof.problems {
        *line = line.replace(&copy, &own);
    }
}

fn prepare(scratch: &Path) -> Result<(), String> {
    let _ = std::fs::remove_dir_all(scratch);
    std::fs::create_dir_all(scratch).map_err(|e| format!("{}: {e}", crate::paths::shown(scratch)))
}

/// `files` written into `dir`, which the scratch folder's emptying left new.
fn write(dir: &Path, files: impl IntoIterator<Item = (String, Vec<u8>)>) -> Result<(), String> {
    let files = files.into_iter().map(|(p, b)| (p, Cow::Owned(b)));
    crate::workspace::write_files(dir, files)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// The workspace of `files` under the scratch folder, graded by every script in child
/// processes, with `lab`'s reference in the other parts as a student's would be.
fn grade(
    lab: &Arc<Lab>,
    name: &str,
    files: Vec<(String, Vec<u8>)>,
    scripts: &[PathBuf],
    opts: &ProofOptions,
) -> Report {
    let root = opts.scratch.join(name);
    if let Err(e) = write(&root, files) {
        let case = Case {
            file: crate::paths::shown(&root),
            failures: vec![e],
            ..Case::default()
        };
        return Report {
            cases: vec![case],
            ..Report::default()
        };
    }
    let mut options = Options::new(&root);
    options.lab = Some(lab.clone());
    options.out_dir = opts.scratch.join("out").join(name);
    isolate::run(&opts.isolation, scripts, &options, &mut |_| {})
}

/// Each requirement the checks declare: its title and the scripts that declare it.
struct Declared {
    order: Vec<String>,
    titles: BTreeMap<String, String>,
    points: BTreeMap<String, f64>,
    scripts: BTreeMap<String, Vec<PathBuf>>,
}

fn declarations(reference: &Report) -> Declared {
    let mut d = Declared {
        order: Vec::new(),
        titles: BTreeMap::new(),
        points: BTreeMap::new(),
        scripts: BTreeMap::new(),
    };
    for case in &reference.cases {
        for r in &case.requirements {
            if !d.titles.contains_key(&r.id) {
                d.order.push(r.id.clone());
                d.titles.insert(r.id.clone(), r.title.clone());
                d.points.insert(r.id.clone(), r.points);
            }
            let scripts = d.scripts.entry(r.id.clone()).or_default();
            scripts.push(PathBuf::from(&case.file));
        }
    }
    d
}

/// Every marked part's requirement is declared; the declared ones without a part are given.
fn well_formed(lab: &Lab, declared: &Declared, proof: &mut Proof) {
    let parts = lab.parts();
    let marked = marked(&parts);
    let ids = declared.order.join(", ");
    for (name, part) in &parts {
        if !declared.titles.contains_key(&part.requirement) {
            let at = folder::shown_in(&lab.shown, &format!("reference/shaders/{name}"));
            let line = part.opened;
            proof.problems.push(format!(
                "{at}:{line}: //@lab {}: no check declares requirement {} (the checks declare {ids})",
                part.requirement, part.requirement
            ));
        }
    }
    if marked.is_empty() {
        proof.problems.push(format!(
            "{}: no marked part (//@lab … //@stub … //@end): the starter would be the reference",
            folder::shown_in(&lab.shown, "reference/shaders")
        ));
    }
    let given = declared.order.iter().filter(|id| !marked.contains(*id));
    proof.given = given.cloned().collect();
}

/// The requirements whose parts `parts` marks.
fn marked(parts: &[(String, super::Part)]) -> BTreeSet<String> {
    parts.iter().map(|(_, p)| p.requirement.clone()).collect()
}

fn held_to_full_marks(lab: &Lab, reference: &Report, proof: &mut Proof) {
    let grades = testrun::grades::grade(&[(lab.id.clone(), reference.clone())]);
    let earned = grades.rows.first().map_or(0.0, |r| r.total);
    proof.reference_points = (earned, grades.max);
    proof.problems.extend(grades.conflicts.iter().cloned());
    for case in reference.cases.iter().filter(|c| !c.failures.is_empty()) {
        let first = testrun::shown(&case.failures).into_iter().next();
        proof.problems.push(format!(
            "the reference fails {}: {}",
            case.file,
            first.unwrap_or_default()
        ));
    }
}

/// The starter loses the requirements it cuts, and only those; a stub that does not compile
/// is named at its reference line.
fn loses_its_cuts(lab: &Lab, declared: &Declared, starter: &Report, proof: &mut Proof) {
    let failing: BTreeSet<&str> = starter
        .cases
        .iter()
        .filter(|c| !c.failures.is_empty())
        .flat_map(|c| c.requirements.iter().map(|r| r.id.as_str()))
        .collect();
    let marked = marked(&lab.parts());
    proof.starter_loses = declared
        .order
        .iter()
        .filter(|id| failing.contains(id.as_str()))
        .cloned()
        .collect();
    if let Some(case) = starter.cases.iter().find(|c| c.uncompiled) {
        let first = case
            .failures
            .first()
            .map(String::as_str)
            .unwrap_or_default();
        let line = first.lines().next().unwrap_or_default();
        proof.problems.push(format!(
            "a stub does not compile: {}",
            at_reference(lab, line)
        ));
        return;
    }
    for id in &declared.order {
        let cut = marked.contains(id);
        let lost = failing.contains(id.as_str());
        if cut && !lost {
            proof.problems.push(format!(
                "the starter keeps {id}'s points: its checks pass on the stubs of {id}'s parts, so they do not test them"
            ));
        }
        if !cut && lost {
            let why = starter
                .cases
                .iter()
                .filter(|c| c.requirements.iter().any(|r| &r.id == id))
                .find_map(|c| c.failures.first().map(|f| format!("{}: {f}", c.file)))
                .unwrap_or_default();
            let why = why.lines().next().unwrap_or_default().to_string();
            proof.problems.push(format!(
                "the starter loses {id}, which it does not cut: {why}"
            ));
        }
    }
}

/// A compile error's `shaders/NAME:LINE` in the starter, as its reference file and line.
fn at_reference(lab: &Lab, line: &str) -> String {
    for (name, text) in &lab.shaders {
        let needle = format!("shaders/{name}:");
        let Some(at) = line.find(&needle) else {
            continue;
        };
        let rest = &line[at + needle.len()..];
        let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
        let (Ok(n), Ok(origins)) = (digits.parse::<usize>(), super::starter_origins(text)) else {
            continue;
        };
        let Some(&origin) = origins.get(n.wrapping_sub(1)) else {
            continue;
        };
        let file = folder::shown_in(&lab.shown, &format!("reference/shaders/{name}"));
        let what = rest[digits.len()..].trim_start_matches(':').trim();
        return format!("{file}:{origin}: {what}");
    }
    line.to_string()
}
