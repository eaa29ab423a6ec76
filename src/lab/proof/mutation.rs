//! The proof's mutation stage: each marked part's mutants written as workspaces, graded by
//! their own requirement's checks, and those let through by the other checks, then told
//! apart by what every check read ([`super::Proof`]).

use super::{folder, mutate, Declared, Lab, Mutated, Outcome, Proof, ProofOptions, Trial};
use crate::testrun::isolate;
use crate::testrun::{Options, Report};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub(super) fn run(
    lab: &Lab,
    declared: &Declared,
    reference: &Report,
    scripts: &[PathBuf],
    opts: &ProofOptions,
    say: &mut dyn FnMut(&str),
    proof: &mut Proof,
) {
    let mut rows: BTreeMap<String, Mutated> = BTreeMap::new();
    let trials = match trials(lab, declared, opts, &mut rows) {
        Ok(t) => t,
        Err(e) => {
            proof.problems.push(e);
            return;
        }
    };
    // What the reference's checks read, per script.
    let expected: BTreeMap<&str, u64> = reference
        .cases
        .iter()
        .map(|c| (c.file.as_str(), c.observed))
        .collect();
    for id in &declared.order {
        let Some(row) = rows.get_mut(id) else {
            continue;
        };
        let own: Vec<PathBuf> = declared.scripts[id].clone();
        let others: Vec<PathBuf> = scripts
            .iter()
            .filter(|s| !own.contains(s))
            .cloned()
            .collect();
        let mine: Vec<&Trial> = trials.iter().filter(|t| &t.requirement == id).collect();
        say(&format!(
            "{id}: {} mutants, graded by {id}'s checks",
            mine.len()
        ));
        let first = graded(&mine, &own, opts);
        let mut through: Vec<(&Trial, Report)> = Vec::new();
        for (trial, report) in mine.iter().zip(first) {
            if report.cases.iter().any(|c| c.uncompiled) {
                row.uncompiled += 1;
            } else if report.cases.iter().any(|c| !c.failures.is_empty()) {
                row.killed += 1;
            } else {
                through.push((trial, report));
            }
        }
        if through.is_empty() {
            continue;
        }
        say(&format!(
            "{id}: {} let through, graded by the other checks",
            through.len()
        ));
        let let_through: Vec<&Trial> = through.iter().map(|(t, _)| *t).collect();
        let second = graded(&let_through, &others, opts);
        for ((trial, own_report), report) in through.into_iter().zip(second) {
            let mut outcome = trial.outcome.clone();
            outcome.killed_by = killers(&report);
            let same = own_report
                .cases
                .iter()
                .chain(&report.cases)
                .all(|c| expected.get(c.file.as_str()) == Some(&c.observed));
            match (outcome.killed_by.is_empty(), same) {
                (false, _) => row.by_others.push(outcome),
                (true, true) => row.equivalent.push(outcome),
                (true, false) => row.survived.push(outcome),
            }
        }
    }
    proof.requirements = declared
        .order
        .iter()
        .filter_map(|id| rows.remove(id))
        .collect();
}

/// The requirements whose scripts failed in `report`.
fn killers(report: &Report) -> Vec<String> {
    let mut ids: Vec<String> = report
        .cases
        .iter()
        .filter(|c| !c.failures.is_empty())
        .flat_map(|c| c.requirements.iter().map(|r| r.id.clone()))
        .collect();
    ids.dedup();
    ids
}

/// `trials` graded by `scripts`, in child processes, as many at a time as the options say.
/// A mutant is graded on its files as they are: they are the reference's everywhere else.
fn graded(trials: &[&Trial], scripts: &[PathBuf], opts: &ProofOptions) -> Vec<Report> {
    if scripts.is_empty() {
        return trials.iter().map(|_| Report::default()).collect();
    }
    let workspaces: Vec<Options> = trials
        .iter()
        .map(|t| {
            let mut o = Options::new(&t.root);
            o.lab = None;
            o.out_dir = opts
                .scratch
                .join("out")
                .join(t.root.file_name().unwrap_or_default());
            o
        })
        .collect();
    isolate::run_all(&opts.isolation, scripts, &workspaces, opts.jobs, &|_, _| {})
}

/// Every part's mutants, each written as a workspace: the reference, unmarked, with one
/// line of one part changed. Each marked requirement gets its row.
fn trials(
    lab: &Lab,
    declared: &Declared,
    opts: &ProofOptions,
    rows: &mut BTreeMap<String, Mutated>,
) -> Result<Vec<Trial>, String> {
    let unmarked: BTreeMap<&str, String> = lab
        .shaders
        .iter()
        .map(|(n, t)| (n.as_str(), folder::unmarked(t)))
        .collect();
    let reference = opts.scratch.join("reference");
    let others: Vec<String> = lab
        .reference_files()
        .into_iter()
        .map(|(p, _)| p)
        .filter(|p| !p.starts_with("shaders/"))
        .collect();
    let mut out = Vec::new();
    for (name, part) in lab.parts() {
        let id = &part.requirement;
        let Some(title) = declared.titles.get(id) else {
            continue;
        };
        let row = rows.entry(id.clone()).or_insert_with(|| Mutated {
            id: id.clone(),
            title: title.clone(),
            ..Mutated::default()
        });
        row.parts += 1;
        let text = &lab.shaders[&name];
        let all = mutate::mutants(text, part.first, part.last);
        for m in mutate::pick(&all, opts.max_mutants) {
            row.mutants += 1;
            let root = opts
                .scratch
                .join("mutants")
                .join(format!("{:04}", out.len()));
            let lines: Vec<&str> = text.lines().collect();
            let mutated: String = lines
                .iter()
                .enumerate()
                .map(|(i, l)| if i + 1 == m.line { m.to.as_str() } else { l })
                .fold(String::new(), |s, l| s + l + "\n");
            let mut shaders = unmarked.clone();
            shaders.insert(name.as_str(), folder::unmarked(&mutated));
            write_mutant(&root, &shaders, &reference, &others)
                .map_err(|e| format!("{}: {e}", crate::paths::shown(&root)))?;
            let at = folder::shown_in(&lab.shown, &format!("reference/shaders/{name}"));
            out.push(Trial {
                requirement: id.clone(),
                outcome: Outcome {
                    at: format!("{at}:{}", m.line),
                    kind: m.kind,
                    from: m.from.trim().to_string(),
                    to: m.to.trim().to_string(),
                    killed_by: Vec::new(),
                },
                root,
            });
        }
    }
    Ok(out)
}

/// A mutant's workspace: its shaders, and the reference's other files linked (else copied)
/// from the reference's workspace.
fn write_mutant(
    root: &Path,
    shaders: &BTreeMap<&str, String>,
    reference: &Path,
    others: &[String],
) -> std::io::Result<()> {
    let dir = root.join("shaders");
    std::fs::create_dir_all(&dir)?;
    for (name, text) in shaders {
        std::fs::write(dir.join(name), text)?;
    }
    for rel in others {
        let from = rel
            .split('/')
            .fold(reference.to_path_buf(), |p, s| p.join(s));
        let to = rel.split('/').fold(root.to_path_buf(), |p, s| p.join(s));
        if let Some(parent) = to.parent() {
            std::fs::create_dir_all(parent)?;
        }
        if std::fs::hard_link(&from, &to).is_err() {
            std::fs::copy(&from, &to)?;
        }
    }
    Ok(())
}
