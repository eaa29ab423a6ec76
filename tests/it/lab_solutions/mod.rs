//! The kit's checks (labs/tp6/checks/) against other students' work than relief's own, graded as a
//! class is (docs/instructors.md, "One mistake, one requirement"): every check runs on a
//! student's workspace, made from the starter with each TODO part written in, and the
//! requirements lost are compared with those the work gets wrong.
//!
//! - correct solutions written another way keep every point: the course's own lighting
//!   (light directions computed per vertex, normalised and interpolated) and a normal
//!   normalised in the fragment stage instead of the evaluation stage; and so does the
//!   reference on two stand-ins for another GPU (vertices moved by under a pixel, colours
//!   changed by up to 1.5 levels);
//! - a typical mistake inside a TODO part loses exactly its own requirement, even one whose
//!   effect reaches other requirements' pictures (the splice grades each on its own);
//! - a mistake in the given code loses at least the requirement it serves, and every
//!   failing requirement names the given line that differs from the starter;
//! - a student's real solution, ported, loses exactly the requirements its code gets wrong;
//! - no failing requirement shows more than four lines, and each names its requirement.
//!
//! Each solution or mistake is a few exact edits of the reference shaders, run through one
//! in-process runner (the way tests/it/mutants.rs runs its mutants).

mod cases;
use crate::mutation;

use cases::*;
use relief::testrun::{self, grades, Options, Report, Runner};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn checks() -> Vec<PathBuf> {
    testrun::collect(&[repo().join("labs/tp6/checks")]).unwrap()
}

/// The reference's `text` as a student who wrote each part as the reference has it hands it
/// in: the starter's marks (`// TODO Ek: …` … `// END Ek`) around the reference's lines.
fn handed_in(text: &str) -> String {
    let mut out = String::new();
    let mut open: Option<String> = None;
    for line in text.lines() {
        let indent = &line[..line.len() - line.trim_start().len()];
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix("//@lab ") {
            let (id, say) = rest.split_once(' ').unwrap();
            if open.is_none() {
                out.push_str(&format!("{indent}// TODO {id}: {say}\n"));
                open = Some(id.to_string());
            }
        } else if t.starts_with("//@stub") {
        } else if t.starts_with("//@end") {
            let id = open.take().unwrap();
            out.push_str(&format!("{indent}// END {id}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// A student's workspace to edit: the reference's shaders handed in, the repo's scripts and
/// textures; and a runner on it.
fn workspace(name: &str) -> (PathBuf, Runner) {
    let ws = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("lab-solutions")
        .join(name);
    let _ = std::fs::remove_dir_all(&ws);
    for dir in ["shaders", "scripts", "textures"] {
        mutation::copy_files(&repo().join(dir), &ws.join(dir));
    }
    let runner = Runner::new(Options {
        out_dir: ws.join("out"),
        ..Options::new(&ws)
    })
    .unwrap();
    (ws, runner)
}

/// Puts the reference's shaders back, applies `edits` (each original text must be there
/// exactly once, and the reference's marks are kept), then hands the files in.
fn hand_in(ws: &Path, what: &str, edits: &[Edit]) {
    mutation::copy_files(&repo().join("shaders"), &ws.join("shaders"));
    for (file, from, to) in edits {
        let path = ws.join("shaders").join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text.matches(from).count(),
            1,
            "{what}: shaders/{file} should hold {from:?} exactly once; update it with the shader"
        );
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    }
    for entry in std::fs::read_dir(ws.join("shaders")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, handed_in(&text)).unwrap();
    }
}

/// The workspace graded by every check: the requirements lost, each with what it shows, and
/// the points of each requirement.
fn graded_points(runner: &mut Runner) -> (Vec<(String, String)>, BTreeMap<String, f64>) {
    let cases = checks().iter().map(|c| runner.run_one(c)).collect();
    let report = Report {
        cases,
        ..Report::default()
    };
    let g = grades::grade(&[(String::new(), report)]);
    assert_eq!(g.max, 100.0, "the kit's points");
    let lost = g
        .requirements
        .iter()
        .zip(&g.rows[0].outputs)
        .filter(|(_, output)| !output.is_empty())
        .map(|(r, output)| (r.id.clone(), output.clone()))
        .collect();
    let points = g
        .requirements
        .iter()
        .map(|r| (r.id.clone(), r.points))
        .collect();
    (lost, points)
}

fn graded(runner: &mut Runner) -> Vec<(String, String)> {
    graded_points(runner).0
}

fn ids(lost: &[(String, String)]) -> BTreeSet<String> {
    lost.iter().map(|(id, _)| id.clone()).collect()
}

/// What a student is shown of each lost requirement: at most four lines, each naming it.
fn assert_actionable(what: &str, lost: &[(String, String)]) {
    for (id, output) in lost {
        let lines: Vec<&str> = output.lines().collect();
        assert!(
            lines.len() <= 4,
            "{what}: {id} shows {} lines:\n{output}",
            lines.len()
        );
        assert!(
            output.contains(&format!("{id}:")) || output.contains(&format!("{id} ")),
            "{what}: {id}'s failure does not name {id}:\n{output}"
        );
    }
}

fn shown(lost: &[(String, String)]) -> String {
    lost.iter()
        .map(|(id, out)| format!("  {id}: {}", out.replace('\n', "\n      ")))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn correct_solutions_and_other_gpus_keep_every_point() {
    let (ws, mut runner) = workspace("solutions");
    for (name, edits) in [
        ("the reference, handed in", &[][..]),
        (
            "the course's per-vertex light directions",
            PER_VERTEX_LIGHTS,
        ),
        (
            "the normal normalised in the fragment stage",
            NORMALISED_LATER,
        ),
        (
            "a GPU that puts vertices up to 0.9 pixel away",
            VERTICES_MOVED,
        ),
        (
            "a GPU whose colours are up to 1.5 levels off",
            COLOURS_CHANGED,
        ),
    ] {
        hand_in(&ws, name, edits);
        let lost = graded(&mut runner);
        assert!(lost.is_empty(), "{name} loses points:\n{}", shown(&lost));
    }
}

#[test]
fn a_typical_mistake_loses_exactly_its_own_requirement() {
    let (ws, mut runner) = workspace("mistakes");
    let shader_dir = ws.join("shaders").display().to_string();
    let mut wrong = Vec::new();
    let (mut taken, mut worth) = (0.0, 0.0);
    for m in MISTAKES {
        hand_in(&ws, m.name, m.edits);
        let (lost, points) = graded_points(&mut runner);
        let want: BTreeSet<String> = m.loses.iter().map(|s| s.to_string()).collect();
        for (_, output) in &lost {
            assert!(
                !output
                    .lines()
                    .any(|l| l.starts_with(&shader_dir) && l.contains(": error:")),
                "mistake {:?} does not compile, so it tests nothing: {output}",
                m.name
            );
        }
        assert_actionable(m.name, &lost);
        eprintln!("{:<72} loses {:?}", m.name, ids(&lost));
        for (_, output) in &lost {
            eprintln!("    {}", output.lines().next().unwrap_or_default());
        }
        let points = |set: &BTreeSet<String>| -> f64 { set.iter().map(|id| points[id]).sum() };
        taken += points(&ids(&lost));
        worth += points(&want);
        if ids(&lost) != want {
            wrong.push(format!(
                "{} loses {:?}, not {:?}:\n{}",
                m.name,
                ids(&lost),
                want,
                shown(&lost)
            ));
        }
    }
    eprintln!("points taken / points the faulty requirements are worth: {taken} / {worth}");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn a_mistake_in_the_given_code_names_its_line() {
    let (ws, mut runner) = workspace("given");
    for m in GIVEN_MISTAKES {
        hand_in(&ws, m.name, m.edits);
        let lost = graded(&mut runner);
        eprintln!("{:<72} loses {:?}", m.name, ids(&lost));
        assert!(
            ids(&lost).contains(m.loses),
            "{} keeps {}:\n{}",
            m.name,
            m.loses,
            shown(&lost)
        );
        assert_actionable(m.name, &lost);
        for (id, output) in &lost {
            let first = output.lines().next().unwrap_or_default();
            assert!(
                first.contains(m.line) && first.contains("differs from the starter"),
                "{}: {id}'s first line does not name the given line {}:\n{output}",
                m.name,
                m.line
            );
        }
    }
}

#[test]
fn a_students_real_solution_loses_what_its_code_gets_wrong() {
    let (ws, mut runner) = workspace("ported");
    hand_in(&ws, "the course's student", PORTED);
    let lost = graded(&mut runner);
    let want: BTreeSet<String> = PORTED_LOSES.iter().map(|s| s.to_string()).collect();
    assert_eq!(ids(&lost), want, "\n{}", shown(&lost));
    assert_actionable("the course's student", &lost);
}
