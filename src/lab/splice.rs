//! Grading one requirement on its own (docs/instructors.md, "One mistake, one requirement").
//!
//! A student's shader keeps each part they write between marks: `// TODO E7: …` opens it,
//! `// END E7` closes it (the starter writes both; see [`super::starter`]). The reference
//! marks the same parts with `//@lab E7 …` … `//@end`. To grade E7, [`splice`] puts the
//! reference's code in every other marked part and leaves E7's as the student wrote it, so
//! E7's checks see E7's mistakes and no other part's. The code outside the marks (the given
//! code) stays the student's; [`given_changes`] says which of its lines differ from the
//! starter's, for the failures of whatever requirement they break.

use super::starter;
use similar::{capture_diff_slices, Algorithm, DiffOp};

/// One marked part of a shader: its requirement and the 0-based lines of its opening and
/// closing marks. Its code is the lines strictly between them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    pub id: String,
    pub open: usize,
    pub close: usize,
}

/// The requirement a line opens a part of: `// TODO E7: …` or `//@lab E7 …`.
fn opening(line: &str) -> Option<&str> {
    let rest = line.trim_start();
    let id = if let Some(r) = rest.strip_prefix("//@lab ") {
        r.split_whitespace().next()?
    } else {
        let r = rest
            .strip_prefix("//")?
            .trim_start()
            .strip_prefix("TODO ")?;
        r.split_whitespace().next()?.trim_end_matches(':')
    };
    super::is_id(id).then_some(id)
}

/// Whether `line` closes the part of `id`: `// END E7` or `//@end`.
fn closing(line: &str, id: &str) -> bool {
    let rest = line.trim_start();
    if rest.starts_with("//@end") {
        return true;
    }
    let Some(r) = rest.strip_prefix("//") else {
        return false;
    };
    let mut words = r.split_whitespace();
    words.next() == Some("END") && words.next() == Some(id)
}

/// The stray `// END Ek` a line is, if any (one with no part open).
fn stray_end(line: &str) -> Option<&str> {
    let r = line.trim_start().strip_prefix("//")?;
    let mut words = r.split_whitespace();
    (words.next() == Some("END"))
        .then(|| words.next())
        .flatten()
        .filter(|id| super::is_id(id))
}

/// The well-formed parts of `text`, and a line for each mark that makes none (1-based line:
/// what is wrong).
pub fn blocks(text: &str) -> (Vec<Block>, Vec<(usize, String)>) {
    let mut found = Vec::new();
    let mut problems = Vec::new();
    let mut open: Option<(String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        if let Some((id, at)) = &open {
            if closing(line, id) {
                found.push(Block {
                    id: id.clone(),
                    open: *at,
                    close: i,
                });
                open = None;
                continue;
            }
            match opening(line) {
                // The reference's further `//@lab E7` lines say more of the same part.
                Some(more) if more == id && line.trim_start().starts_with("//@lab") => {}
                Some(other) => {
                    problems.push((
                        *at + 1,
                        format!("// TODO {id} has no // END {id} before line {}", i + 1),
                    ));
                    open = Some((other.to_string(), i));
                }
                None => {}
            }
            continue;
        }
        if let Some(id) = opening(line) {
            open = Some((id.to_string(), i));
        } else if let Some(id) = stray_end(line) {
            problems.push((i + 1, format!("// END {id} closes no // TODO {id}")));
        }
    }
    if let Some((id, at)) = open {
        problems.push((at + 1, format!("// TODO {id} has no // END {id} after it")));
    }
    (found, problems)
}

/// A student's shader file graded for some requirements: the text to compile, and what
/// could not be spliced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Spliced {
    pub text: String,
    /// The requirements of the reference's parts that the student's marks no longer hold:
    /// their code stays as the student's file has it.
    pub lost: Vec<String>,
    /// The marks that make no part: `line: what`.
    pub problems: Vec<(usize, String)>,
    /// How many well-formed parts the student's file has.
    pub parts: usize,
}

/// `student` with the code of each of its parts whose requirement is not in `keep` replaced
/// by the reference's code of that part (`reference`: the file with `//@lab` marks). Parts
/// are matched by requirement and order within the file.
pub fn splice(student: &str, reference: &str, keep: &[String]) -> Spliced {
    let ref_lines: Vec<&str> = reference.lines().collect();
    let ref_parts = starter(reference).map(|(_, p)| p).unwrap_or_default();
    let lines: Vec<&str> = student.lines().collect();
    let (found, problems) = blocks(student);
    let nth = |blocks: &[(String, usize)], id: &str, upto: usize| {
        blocks[..upto].iter().filter(|(b, _)| b == id).count()
    };
    let ref_ids: Vec<(String, usize)> = ref_parts
        .iter()
        .map(|p| (p.requirement.clone(), p.first))
        .collect();
    let ids: Vec<(String, usize)> = found.iter().map(|b| (b.id.clone(), b.open)).collect();
    // The reference's code for each found part, when it is one to replace.
    let mut replace: Vec<Option<&[&str]>> = vec![None; found.len()];
    let mut matched = vec![false; ref_parts.len()];
    for (k, b) in found.iter().enumerate() {
        let n = nth(&ids, &b.id, k);
        let Some(j) =
            (0..ref_parts.len()).find(|&j| ref_ids[j].0 == b.id && nth(&ref_ids, &b.id, j) == n)
        else {
            continue;
        };
        matched[j] = true;
        let p = &ref_parts[j];
        let code = &ref_lines[p.first - 1..p.last];
        // A part that is the reference's already stays as it is: the text compiled for each
        // requirement of a correct workspace is then one text, built once.
        let same =
            code_key(code.iter().copied()) == code_key(lines[b.open + 1..b.close].iter().copied());
        if !keep.contains(&b.id) && !same {
            replace[k] = Some(code);
        }
    }
    let mut lost: Vec<String> = ref_parts
        .iter()
        .zip(&matched)
        .filter(|(_, m)| !**m)
        .map(|(p, _)| p.requirement.clone())
        .collect();
    lost.dedup();
    let mut text = String::with_capacity(student.len() + reference.len() / 4);
    let mut i = 0;
    for (b, code) in found.iter().zip(&replace) {
        let Some(code) = code else { continue };
        for line in &lines[i..=b.open] {
            text.push_str(line);
            text.push('\n');
        }
        for line in code.iter() {
            text.push_str(line);
            text.push('\n');
        }
        i = b.close;
    }
    for line in &lines[i.min(lines.len())..] {
        text.push_str(line);
        text.push('\n');
    }
    Spliced {
        text,
        lost,
        problems,
        parts: found.len(),
    }
}

/// A line's code as compared: comments and spacing dropped.
fn line_key(line: &str) -> String {
    let code = line.split("//").next().unwrap_or("");
    code.chars().filter(|c| !c.is_whitespace()).collect()
}

/// The code of `lines` as compared.
fn code_key<'a>(lines: impl Iterator<Item = &'a str>) -> String {
    lines.map(line_key).collect::<Vec<_>>().join("")
}

/// The given code's lines of `text` (outside every marked part, marks included), each as
/// its 1-based number, its text as compared (comments and blanks dropped) and as written.
fn given(text: &str) -> Vec<(usize, String, &str)> {
    let (parts, _) = blocks(text);
    text.lines()
        .enumerate()
        .filter(|(i, _)| !parts.iter().any(|b| (b.open..=b.close).contains(i)))
        .filter_map(|(i, line)| {
            let key = line_key(line);
            (!key.is_empty()).then(|| (i + 1, key, line.trim()))
        })
        .collect()
}

/// How the given code of `student` (file `shown`) differs from the reference's, which is the
/// starter's: one line naming the first given line that differs and counting the others, or
/// None when they are the same up to comments and spacing.
pub fn given_changes(shown: &str, student: &str, reference: &str) -> Option<String> {
    let ours = given(reference);
    let theirs = given(student);
    let a: Vec<&str> = ours.iter().map(|(_, k, _)| k.as_str()).collect();
    let b: Vec<&str> = theirs.iter().map(|(_, k, _)| k.as_str()).collect();
    let ops = capture_diff_slices(Algorithm::Myers, &a, &b);
    let mut changed = ops.iter().filter(|op| !matches!(op, DiffOp::Equal { .. }));
    let first = changed.next()?;
    let more: usize = changed
        .map(|op| op.old_range().len().max(op.new_range().len()))
        .sum::<usize>()
        + first.old_range().len().max(first.new_range().len())
        - 1;
    let line_of = |k: usize| {
        theirs
            .get(k)
            .map_or(theirs.last().map_or(1, |t| t.0 + 1), |t| t.0)
    };
    let said = match *first {
        DiffOp::Replace {
            old_index,
            new_index,
            ..
        } => format!(
            "{shown}:{} differs from the starter's given code: `{}` (the starter has `{}`)",
            line_of(new_index),
            theirs[new_index].2,
            ours[old_index].2
        ),
        DiffOp::Insert { new_index, .. } => format!(
            "{shown}:{} is not in the starter's given code: `{}`",
            line_of(new_index),
            theirs[new_index].2
        ),
        DiffOp::Delete {
            old_index,
            new_index,
            ..
        } => format!(
            "{shown}:{}: the starter's given line `{}` is missing before this line",
            line_of(new_index),
            ours[old_index].2
        ),
        DiffOp::Equal { .. } => return None,
    };
    let more = match more {
        0 => String::new(),
        1 => " (and 1 more given line)".to_string(),
        n => format!(" (and {n} more given lines)"),
    };
    Some(format!("{said}{more}: put it back as it was?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const REFERENCE: &str = "given();\n  //@lab E3 Displace:\n  //@lab E3 by Fct.\n  real3();\n  //@stub fake3();\n  //@end\nmiddle();\n  //@lab E4 Normal.\n  real4a();\n  real4b();\n  //@stub fake4();\n  //@end\nlast();\n";

    fn starter_of(reference: &str) -> String {
        starter(reference).unwrap().0
    }

    fn keep(ids: &[&str]) -> Vec<String> {
        ids.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn the_starter_and_the_reference_mark_the_same_parts() {
        let ids = |t: &str| blocks(t).0.into_iter().map(|b| b.id).collect::<Vec<_>>();
        assert_eq!(ids(REFERENCE), ["E3", "E4"]);
        assert_eq!(ids(&starter_of(REFERENCE)), ["E3", "E4"]);
        assert!(blocks(REFERENCE).1.is_empty());
    }

    #[test]
    fn every_part_but_the_graded_ones_gets_the_reference_code() {
        let student = starter_of(REFERENCE).replace("fake4();", "mine4();");
        let s = splice(&student, REFERENCE, &keep(&["E4"]));
        assert_eq!(
            s.text,
            "given();\n  // TODO E3: Displace:\n  real3();\n  // END E3\nmiddle();\n  // TODO E4: Normal.\n  mine4();\n  // END E4\nlast();\n"
        );
        assert!(s.lost.is_empty() && s.problems.is_empty());
        // Grading E3: E4's part is the reference's two lines.
        let s = splice(&student, REFERENCE, &keep(&["E3"]));
        assert!(s.text.contains("fake3();") && s.text.contains("real4a();\n  real4b();"));
        assert!(!s.text.contains("mine4"));
        // The reference spliced into itself is itself, and so is a part already right.
        assert_eq!(splice(REFERENCE, REFERENCE, &keep(&[])).text, REFERENCE);
        let right = student.replace("fake3();", "real3(); // mine");
        assert_eq!(splice(&right, REFERENCE, &keep(&["E4"])).text, right);
    }

    #[test]
    fn lost_marks_keep_the_students_code_and_say_so() {
        let student = starter_of(REFERENCE).replace("  // END E3\n", "");
        let s = splice(&student, REFERENCE, &keep(&["E4"]));
        assert_eq!(
            s.lost,
            ["E3"],
            "E3 runs into E4's TODO, which opens E4's part"
        );
        assert_eq!(s.problems[0].0, 2);
        assert!(
            s.problems[0].1.contains("no // END E3 before line"),
            "{:?}",
            s.problems
        );
        assert!(s.text.contains("fake3();"), "kept as written");
        let student = starter_of(REFERENCE).replace("  // TODO E4: Normal.\n", "");
        let s = splice(&student, REFERENCE, &keep(&["E3"]));
        assert_eq!(s.lost, ["E4"]);
        assert!(
            s.problems[0].1.contains("closes no // TODO E4"),
            "{:?}",
            s.problems
        );
        assert!(
            s.text.contains("fake3();") && s.text.contains("fake4();"),
            "both as written"
        );
    }

    #[test]
    fn given_code_that_differs_is_named_by_its_line() {
        let starter = starter_of(REFERENCE);
        assert_eq!(given_changes("a.glsl", &starter, REFERENCE), None);
        // Comments, blank lines, spacing and the parts' code do not count.
        let same = starter
            .replace("middle();", "  middle( ) ;  // mine")
            .replace("fake4();", "whatever();\nmore();")
            .replace("last();", "\nlast();");
        assert_eq!(given_changes("a.glsl", &same, REFERENCE), None);
        let changed = starter.replace("middle();", "muddle();");
        let line = given_changes("a.glsl", &changed, REFERENCE).unwrap();
        assert!(
            line.starts_with("a.glsl:6 differs from the starter's given code: `muddle();` (the starter has `middle();`)"),
            "{line}"
        );
        let added = starter.replace("last();", "extra();\nlast();");
        let line = given_changes("a.glsl", &added, REFERENCE).unwrap();
        assert!(
            line.starts_with("a.glsl:10 is not in the starter's given code: `extra();`"),
            "{line}"
        );
        let dropped = starter.replace("middle();\n", "");
        let line = given_changes("a.glsl", &dropped, REFERENCE).unwrap();
        assert!(
            line.starts_with(
                "a.glsl:9: the starter's given line `middle();` is missing before this line"
            ),
            "{line}"
        );
        let two = dropped.replace("last();", "lost();\nfound();");
        let line = given_changes("a.glsl", &two, REFERENCE).unwrap();
        assert!(line.contains("(and 1 more given line)"), "{line}");
    }
}
