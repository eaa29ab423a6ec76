//! The lab kit's starter: the reference shaders with the parts a student writes cut out
//! (docs/workspaces.md, "Workspaces"; ARCHITECTURE.md, "The lab kit").
//!
//! The reference shaders mark each such part in place, as GLSL comments, so they compile
//! and run as they are:
//!
//! ```text
//!     //@lab E3 Displace by the function (key f): z = facteurZ (uZScale) times Fct(uFunction, p).
//!     return uZScale * Fct(uFunction, p);
//!     //@stub return 0.0;
//!     //@end
//! ```
//!
//! The starter keeps everything outside the marks. Inside, the `//@lab` lines become
//! `// TODO E3: …`, the reference lines go, each `//@stub` line becomes code, and `//@end`
//! becomes `// END E3`. So starter and reference come from the same file and cannot drift; a
//! stub must compile on its own. The student's part is what stands between `// TODO E3` and
//! `// END E3`: grading puts the reference's code in every other part ([`splice`]).

pub mod folder;
pub mod mutate;
pub mod proof;
pub mod splice;

pub use folder::{Lab, LabError};

use std::collections::BTreeMap;
use std::path::Path;

/// A workspace's shaders graded for some requirements ([`graded`]).
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Graded {
    /// The texts to compile in place of the workspace's files: the reference's code in each
    /// marked part of another requirement. Only the files this changes.
    pub overrides: BTreeMap<String, String>,
    /// Marks that make no part, and the parts whose marks are gone (their code stays as
    /// written, so it counts for every requirement): one line each.
    pub marks: Vec<String>,
    /// The given code's lines that differ from the starter's: one line per file.
    pub given: Vec<String>,
}

/// The workspace `root`'s shaders as `lab` grades the requirements `keep`: every marked part
/// of another requirement holds the reference's code, `keep`'s hold the student's. None when
/// the workspace has no shaders/ or no lab marks in it (not a lab workspace).
pub fn graded(root: &Path, keep: &[String], lab: &Lab) -> Option<Graded> {
    let dir = root.join("shaders");
    let mut out = Graded::default();
    let mut marked = false;
    for (name, reference) in &lab.shaders {
        let path = dir.join(name);
        // A file that leaves the workspace (a link) is the loader's error, never read here.
        if !crate::confine::within(&path, root) {
            continue;
        }
        let Ok(student) = std::fs::read_to_string(&path) else {
            continue;
        };
        // As the student finds it in their workspace, wherever the workspace is.
        let shown = format!("shaders/{name}");
        let s = splice::splice(&student, reference, keep);
        marked |= s.parts > 0;
        for (line, what) in &s.problems {
            out.marks.push(format!("{shown}:{line}: {what}"));
        }
        for id in &s.lost {
            out.marks.push(format!(
                "{shown}: the marks of {id}'s part (// TODO {id}: … // END {id}) are gone or \
                 moved, so your code there counts for every requirement: put them back as the \
                 starter has them"
            ));
        }
        if let Some(line) = splice::given_changes(&shown, &student, reference) {
            out.given.push(line);
        }
        if s.text.lines().ne(student.lines()) {
            out.overrides.insert(name.to_string(), s.text);
        }
    }
    marked.then_some(out)
}

/// A mark that does not make a block, at its 1-based line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{line}: {what}")]
pub struct MarkError {
    pub line: usize,
    pub what: String,
}

/// One cut part: its requirement, its first `//@lab` line, and where its reference lines
/// were (1-based, inclusive).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    pub requirement: String,
    pub opened: usize,
    pub first: usize,
    pub last: usize,
}

enum State {
    Outside,
    Lab(Block),
}

/// A `//@lab` block being read: its id, the `//@lab` line, the reference lines' span once
/// they have started, and how many `//@stub` lines followed them.
struct Block {
    id: String,
    opened: usize,
    reference: Option<(usize, usize)>,
    stubs: usize,
}

fn mark(line: &str) -> Option<(&str, &str)> {
    let rest = line.trim_start().strip_prefix("//@")?;
    let (word, text) = rest.split_once(' ').unwrap_or((rest, ""));
    Some((word, text))
}

fn fail(line: usize, what: impl Into<String>) -> MarkError {
    MarkError {
        line,
        what: what.into(),
    }
}

/// The starter's text of `source`, and the parts it cut. The marks' indentation is kept.
pub fn starter(source: &str) -> Result<(String, Vec<Part>), MarkError> {
    cut(source).map(|c| (c.out, c.parts))
}

/// For each line of `source`'s starter, the line of `source` it comes from (1-based): a
/// starter's compile error named at its reference line.
pub fn starter_origins(source: &str) -> Result<Vec<usize>, MarkError> {
    let c = cut(source)?;
    let mut origins = Vec::with_capacity(c.out.len() / 32);
    let mut from = c.origins.iter();
    for _ in c.out.lines() {
        origins.push(from.next().copied().unwrap_or(0));
    }
    Ok(origins)
}

fn cut(source: &str) -> Result<Cutter, MarkError> {
    let mut cut = Cutter {
        out: String::with_capacity(source.len()),
        parts: Vec::new(),
        state: State::Outside,
        origins: Vec::new(),
    };
    for (i, line) in source.lines().enumerate() {
        let before = cut.out.len();
        cut.line(i + 1, line)?;
        if cut.out.len() > before {
            cut.origins.push(i + 1);
        }
    }
    if let State::Lab(Block { id, opened, .. }) = cut.state {
        return Err(fail(
            opened,
            format!("the {id} block is never closed with //@end"),
        ));
    }
    Ok(cut)
}

/// The starter as it is written, a line of the reference at a time.
struct Cutter {
    out: String,
    parts: Vec<Part>,
    state: State,
    /// The source line of each line written so far.
    origins: Vec<usize>,
}

impl Cutter {
    /// Line `n`: kept outside a block, cut inside one, a mark turned into the starter's.
    fn line(&mut self, n: usize, line: &str) -> Result<(), MarkError> {
        let indent = &line[..line.len() - line.trim_start().len()];
        match (mark(line), &mut self.state) {
            (None, State::Outside) => {
                self.out.push_str(line);
                self.out.push('\n');
            }
            (None, State::Lab(block)) => {
                if block.stubs > 0 {
                    let (id, opened) = (&block.id, block.opened);
                    return Err(fail(
                        n,
                        format!("the {id} block opened at line {opened} needs its //@end here, after its //@stub lines"),
                    ));
                }
                block.reference = Some(block.reference.map_or((n, n), |(first, _)| (first, n)));
            }
            (Some(("lab", text)), State::Outside) => {
                let Some((id, say)) = text.split_once(' ').filter(|(id, _)| is_id(id)) else {
                    return Err(fail(
                        n,
                        "//@lab needs a requirement id (such as E3) and what to write",
                    ));
                };
                self.out.push_str(&format!("{indent}// TODO {id}: {say}\n"));
                self.state = State::Lab(Block {
                    id: id.to_string(),
                    opened: n,
                    reference: None,
                    stubs: 0,
                });
            }
            (Some(("lab", text)), State::Lab(block)) => {
                let say = block.todo_more(n, text)?;
                self.out.push_str(&format!("{indent}//   {say}\n"));
            }
            (Some(("stub", code)), State::Lab(block)) => {
                block.stubs += 1;
                self.out.push_str(&format!("{indent}{code}\n"));
            }
            (Some(("end", _)), State::Lab(block)) => {
                let part = block.close(n)?;
                self.out
                    .push_str(&format!("{indent}// END {}\n", part.requirement));
                self.parts.push(part);
                self.state = State::Outside;
            }
            (Some((word, _)), State::Outside) if word == "stub" || word == "end" => {
                return Err(fail(n, format!("//@{word} outside a //@lab block")));
            }
            (Some((word, _)), _) => {
                return Err(fail(
                    n,
                    format!("//@{word}: expected //@lab, //@stub or //@end"),
                ))
            }
        }
        Ok(())
    }
}

impl Block {
    /// A further `//@lab` line of the block's TODO, before its reference lines: its text.
    fn todo_more<'t>(&self, n: usize, text: &'t str) -> Result<&'t str, MarkError> {
        match text.split_once(' ') {
            Some((more, say)) if more == self.id && self.reference.is_none() => Ok(say),
            _ => Err(fail(
                n,
                format!("//@lab inside the {} block (close it with //@end)", self.id),
            )),
        }
    }

    /// The part the block cut, closed by the `//@end` at line `n`.
    fn close(&self, n: usize) -> Result<Part, MarkError> {
        let (id, opened) = (&self.id, self.opened);
        let Some((first, last)) = self.reference else {
            return Err(fail(
                n,
                format!("the {id} block opened at line {opened} has no reference lines"),
            ));
        };
        if self.stubs == 0 {
            return Err(fail(
                n,
                format!("the {id} block opened at line {opened} has no //@stub"),
            ));
        }
        Ok(Part {
            requirement: id.clone(),
            opened,
            first,
            last,
        })
    }
}

/// A requirement's id as a check's `requirement()` declares it: E3, T1, E3a.
fn is_id(id: &str) -> bool {
    crate::script::requirement::Requirement::new(id, "-", 0.0, 0).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "a\n  //@lab E3 Displace it:\n  //@lab E3 by Fct.\n  real();\n  more();\n  //@stub fake();\n  //@end\nb\n";

    #[test]
    fn a_block_becomes_its_todo_and_its_stub() {
        let (text, parts) = starter(SAMPLE).unwrap();
        assert_eq!(
            text,
            "a\n  // TODO E3: Displace it:\n  //   by Fct.\n  fake();\n  // END E3\nb\n"
        );
        assert_eq!(
            parts,
            [Part {
                requirement: "E3".into(),
                opened: 2,
                first: 4,
                last: 5
            }]
        );
        // Outside the marks nothing changes.
        assert_eq!(starter("x\ny\n").unwrap(), ("x\ny\n".to_string(), vec![]));
    }

    #[test]
    fn broken_marks_are_errors_at_their_line() {
        let cases = [
            ("//@lab E3 x\nreal();\n//@stub s;\n", 1, "never closed"),
            ("//@stub s;\n", 1, "outside"),
            ("//@end\n", 1, "outside"),
            ("//@lab 3E x\n", 1, "requirement"),
            ("//@lab x\n", 1, "requirement"),
            ("//@lab E3 x\n//@stub s;\n//@end\n", 3, "no reference"),
            ("//@lab E3 x\nreal();\n//@end\n", 3, "no //@stub"),
            (
                "//@lab E3 x\nreal();\n//@stub s;\nreal();\n//@end\n",
                4,
                "needs its //@end here, after its //@stub",
            ),
            (
                "//@lab E3 x\nreal();\n//@lab E4 y\n",
                3,
                "inside the E3 block",
            ),
            ("//@todo x\n", 1, "expected"),
        ];
        for (source, line, what) in cases {
            let e = starter(source).unwrap_err();
            assert_eq!(e.line, line, "{source:?}: {e}");
            assert!(e.to_string().contains(what), "{source:?}: {e}");
        }
    }

    /// A workspace of the starter's shaders in a temporary folder.
    fn starter_workspace(tag: &str) -> std::path::PathBuf {
        let root = std::env::temp_dir().join(format!("relief-lab-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("shaders")).unwrap();
        for (name, text) in crate::workspace::SHADERS {
            let (cut, _) = starter(text).unwrap();
            std::fs::write(root.join("shaders").join(name), cut).unwrap();
        }
        root
    }

    #[test]
    fn grading_splices_the_other_parts_and_names_changed_given_lines() {
        let root = starter_workspace("graded");
        let tese = root.join("shaders/surface.tese");
        let text = std::fs::read_to_string(&tese).unwrap();
        let changed = text.replace(
            "vec3 world = surfacePoint(xy);",
            "vec3 world = surfacePoint(-xy);",
        );
        std::fs::write(&tese, changed).unwrap();
        let g = graded(&root, &["E2".to_string()], &tp6()).expect("a lab workspace");
        // E2's part stays the stub; E3's part in the same file gets the reference's code.
        let spliced = &g.overrides["surface.tese"];
        assert!(spliced.contains("gl_ClipDistance[0] = 1.0;"), "{spliced}");
        assert!(spliced.contains("vec2 xy = (uModel * mix(a, b, gl_TessCoord.y)).xy;"));
        assert_eq!(g.given.len(), 1, "{:?}", g.given);
        assert!(
            g.given[0].starts_with("shaders/surface.tese:"),
            "{}",
            g.given[0]
        );
        assert!(g.given[0].contains("surfacePoint(-xy)"), "{}", g.given[0]);
        assert!(g.marks.is_empty(), "{:?}", g.marks);
        // No marks anywhere: not a lab workspace.
        let plain = root.join("plain");
        std::fs::create_dir_all(plain.join("shaders")).unwrap();
        std::fs::write(plain.join("shaders/surface.tese"), "void main() {}\n").unwrap();
        assert_eq!(graded(&plain, &["E2".to_string()], &tp6()), None);
        let _ = std::fs::remove_dir_all(&root);
    }

    #[cfg(unix)]
    #[test]
    fn a_shader_linked_from_outside_the_workspace_is_never_read() {
        let root = starter_workspace("linked");
        let outside = root.with_extension("secret");
        std::fs::write(&outside, "secret();\n").unwrap();
        let tese = root.join("shaders/surface.tese");
        std::fs::remove_file(&tese).unwrap();
        std::os::unix::fs::symlink(&outside, &tese).unwrap();
        let g = graded(&root, &["E2".to_string()], &tp6()).expect("the other files are marked");
        let said = format!("{:?}", g);
        assert!(!said.contains("secret"), "{said}");
        let _ = std::fs::remove_dir_all(&root);
        let _ = std::fs::remove_file(&outside);
    }

    fn tp6() -> Lab {
        folder::built_in("tp6").unwrap().unwrap()
    }

    #[test]
    fn the_built_in_tp6_is_relief_s_shaders_and_its_checks() {
        let lab = tp6();
        assert_eq!((lab.id.as_str(), lab.shown.as_str()), ("tp6", "tp6"));
        for (name, text) in crate::workspace::SHADERS {
            assert_eq!(
                lab.shaders[*name], *text,
                "{name}: tp6's reference is relief's own"
            );
        }
        let checks: Vec<&str> = lab.checks.keys().map(String::as_str).collect();
        assert_eq!(checks.len(), 12, "{checks:?}");
        assert!(checks.iter().all(|c| c.ends_with(".rhai")), "{checks:?}");
        assert!(folder::built_in_names().contains(&"tp6"));
    }

    #[test]
    fn the_embedded_shaders_cut_e1_to_e9_and_nothing_else() {
        let mut cut: Vec<String> = Vec::new();
        for (name, text) in crate::workspace::SHADERS {
            let (starter, parts) = starter(text).unwrap_or_else(|e| panic!("{name}:{e}"));
            assert!(!starter.contains("//@"), "{name}: a mark is left");
            cut.extend(parts.into_iter().map(|p| p.requirement));
        }
        cut.sort_by_key(|id| id[1..].parse::<u32>().unwrap());
        cut.dedup();
        assert_eq!(cut, ["E1", "E2", "E3", "E4", "E5", "E6", "E7", "E8", "E9"]);
    }
}
