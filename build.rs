//! Stamps `relief --version` with the commit it was built from (`RELIEF_COMMIT`), so that a
//! student's bug report and an instructor's pinned release name the exact source.
//!
//! The commit comes from, in order: the `RELIEF_COMMIT` variable of the build (a packager
//! that builds from an archive without `.git`), `git rev-parse` in a checkout, or the
//! `.cargo_vcs_info.json` cargo writes into a published crate. Without any: "unknown commit".

use std::path::Path;
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-env-changed=RELIEF_COMMIT");
    let commit = std::env::var("RELIEF_COMMIT")
        .ok()
        .filter(|c| !c.trim().is_empty())
        .or_else(from_git)
        .or_else(from_vcs_info)
        .unwrap_or_else(|| "unknown commit".to_string());
    println!("cargo:rustc-env=RELIEF_COMMIT={}", commit.trim());
}

/// The short hash of HEAD, and a rebuild of this stamp whenever HEAD moves (a commit, a
/// checkout): HEAD names the branch, whose ref file (or packed-refs) holds the hash. The
/// files are where git says they are, so a worktree (whose `.git` is a file) follows its
/// own HEAD too. Outside a checkout, the script runs again at every build: a copy of the
/// crate that shares a target folder with a checkout must not leave its stamp there.
fn from_git() -> Option<String> {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
    };
    let Some(commit) = git(&["rev-parse", "--short=12", "HEAD"]) else {
        println!("cargo:rerun-if-changed=.git");
        return None;
    };
    if let (Some(dir), Some(common)) = (
        git(&["rev-parse", "--git-dir"]),
        git(&["rev-parse", "--git-common-dir"]),
    ) {
        let (dir, common) = (Path::new(&dir), Path::new(&common));
        println!("cargo:rerun-if-changed={}", dir.join("HEAD").display());
        println!(
            "cargo:rerun-if-changed={}",
            common.join("packed-refs").display()
        );
        if let Ok(head) = std::fs::read_to_string(dir.join("HEAD")) {
            if let Some(branch) = head.trim().strip_prefix("ref: ") {
                println!("cargo:rerun-if-changed={}", common.join(branch).display());
            }
        }
    }
    Some(commit)
}

/// `"sha1": "…"` from the file cargo adds to a packaged crate, shortened as git does above.
fn from_vcs_info() -> Option<String> {
    println!("cargo:rerun-if-changed=.cargo_vcs_info.json");
    let info = std::fs::read_to_string(".cargo_vcs_info.json").ok()?;
    let rest = &info[info.find("\"sha1\"")? + "\"sha1\"".len()..];
    let start = rest.find('"')? + 1;
    let sha: String = rest[start..]
        .chars()
        .take_while(char::is_ascii_hexdigit)
        .collect();
    (sha.len() >= 12).then(|| sha[..12].to_string())
}
