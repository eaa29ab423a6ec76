//! `relief init [--lab LAB|DIR] WS` and `relief lab export LAB DIR`: a workspace, a lab's
//! starter, or a lab folder written out (docs/instructors.md, "Write your own lab").
//! `relief lab check DIR` is [`crate::lab::proof`].

use super::{usage, Failure};
use crate::lab::{folder, proof, Lab, LabError};
use crate::testrun::isolate::Isolation;
use crate::workspace::{self, Workspace};
use std::borrow::Cow;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

impl From<LabError> for Failure {
    fn from(e: LabError) -> Failure {
        usage(e)
    }
}

/// The lab `--lab` names: a built-in lab's name, or a lab folder.
pub fn resolve(spec: &str) -> Result<Arc<Lab>, Failure> {
    Ok(Arc::new(folder::resolve(spec)?))
}

/// `relief init [--lab LAB|DIR] DIR`: the default shaders, scripts and textures to edit, or a
/// lab's starter. Existing files are kept, and named.
pub fn init(dir: &Path, lab: Option<&str>, out: &mut dyn Write) -> Result<(), Failure> {
    let (what, (written, kept)) = match lab {
        Some(spec) => {
            let lab = folder::resolve(spec)?;
            let files = lab.starter_files().into_iter().map(owned);
            (
                format!("the {} starter: ", lab.id),
                workspace::write_files(dir, files)?,
            )
        }
        None => (String::new(), Workspace::init(dir)?),
    };
    let next = format!("run `relief --root {}` to edit them live", dir.display());
    say_written(&what, (&written, &kept), dir, &next, out);
    Ok(())
}

/// `relief lab export LAB DIR`: the lab as a folder to start one's own from.
pub fn export(spec: &str, dir: &Path, out: &mut dyn Write) -> Result<(), Failure> {
    let lab = folder::resolve_as(spec, spec)?;
    let files = lab.folder_files().into_iter().map(owned);
    let (written, kept) = workspace::write_files(dir, files)?;
    let what = format!("the {} lab's ", lab.id);
    let next = format!(
        "mark your reference, then run `relief lab check {}`",
        dir.display()
    );
    say_written(&what, (&written, &kept), dir, &next, out);
    Ok(())
}

fn owned((path, bytes): (String, Vec<u8>)) -> (String, Cow<'static, [u8]>) {
    (path, Cow::Owned(bytes))
}

/// What was written into `dir` and what was kept, and what to do next.
fn say_written(
    what: &str,
    (written, kept): (&[String], &[String]),
    dir: &Path,
    next: &str,
    out: &mut dyn Write,
) {
    let _ = writeln!(
        out,
        "relief: wrote {what}{} files into {} ({} existing kept); {next}",
        written.len(),
        dir.display(),
        kept.len(),
    );
    for path in kept {
        let _ = writeln!(out, "relief: kept {path} (not overwritten)");
    }
}

/// `relief lab check LAB`: the lab proves itself ([`crate::lab::proof`]); the table (or JSON)
/// on `out`, its progress on `err`. Exit 1 when the lab has a problem.
pub fn check(
    spec: &str,
    json: bool,
    max_mutants: usize,
    jobs: usize,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), Failure> {
    let lab = folder::resolve_as(spec, spec)?;
    let exe =
        std::env::current_exe().map_err(|e| super::io("cannot find relief's executable", e))?;
    let scratch = std::env::temp_dir().join(format!("relief-lab-check-{}", std::process::id()));
    let opts = proof::ProofOptions {
        max_mutants,
        jobs,
        isolation: Isolation::new(exe),
        scratch: scratch.clone(),
    };
    let proved = proof::prove(&lab, &opts, &mut |line| {
        let _ = writeln!(err, "relief: lab check: {line}");
    });
    let _ = std::fs::remove_dir_all(&scratch);
    let text = if json {
        proof::json(&proved)
    } else {
        proof::table(&proved)
    };
    let _ = writeln!(out, "{}", text.trim_end());
    if proved.problems.is_empty() {
        Ok(())
    } else {
        Err(super::failed(format!(
            "lab check: {} problem(s) in {}",
            proved.problems.len(),
            lab.shown
        )))
    }
}
