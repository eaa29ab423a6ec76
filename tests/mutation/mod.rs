//! What a mutant is, for both mutation suites (tests/mutants.rs: shader lines in a copy of the
//! workspace; tests/mutants_rust.rs: source lines in a copy of the crate).

/// One plausible bug: one exact text in one file, replaced.
pub struct Mutant {
    pub name: &'static str,
    /// The file: a shader of shaders/ (tests/mutants.rs) or a path in the crate
    /// (tests/mutants_rust.rs).
    pub file: &'static str,
    /// The exact text replaced (it must occur once in the file) and its replacement.
    pub from: &'static str,
    pub to: &'static str,
    /// Script stems in tests/scenes/ to run first.
    pub suspects: &'static [&'static str],
}
