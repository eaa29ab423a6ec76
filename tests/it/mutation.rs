//! What a mutant is, for both mutation suites (tests/it/mutants.rs: shader lines in a copy of the
//! workspace; tests/it/mutants_rust.rs: source lines in a copy of the crate), and the copying
//! that tests/it/mutants.rs and tests/it/lab_solutions/ share.

use std::path::Path;

/// Copies the files of `from` (not its folders: the repo's scripts/ also holds CI scripts)
/// into `to`, created if needed.
pub fn copy_files(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        if path.is_file() {
            std::fs::copy(&path, to.join(path.file_name().unwrap())).unwrap();
        }
    }
}

/// One plausible bug: one exact text in one file, replaced.
pub struct Mutant {
    pub name: &'static str,
    /// The file: a shader of shaders/ (tests/it/mutants.rs) or a path in the crate
    /// (tests/it/mutants_rust.rs).
    pub file: &'static str,
    /// The exact text replaced (it must occur once in the file) and its replacement.
    pub from: &'static str,
    pub to: &'static str,
    /// Script stems in tests/scenes/ to run first.
    pub suspects: &'static [&'static str],
}
