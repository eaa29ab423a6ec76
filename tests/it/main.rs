//! The integration tests, as one binary: each module is a suite (docs/testing.md lists them
//! and says what each holds relief to), so the crate is linked into one test executable
//! instead of one per suite. `cargo test --test it e2e::` runs one suite, `cargo test --test
//! it e2e::pace::` one of its files.
//!
//! libtest runs every test of this binary on threads side by side, whatever its suite: a
//! suite here keeps nothing process-wide (no environment variable set, no logger, no current
//! directory, no signal handler, no allocator), names its scratch folders after itself, and
//! starts its own Xvfb on a free display. The suites that need a process of their own are
//! binaries of their own beside this one: tests/contexts.rs, tests/soak/ and tests/fuzz/
//! (each says why at its top).

mod common;
mod mutation;

mod baked;
mod checklist;
mod cli;
mod compare;
mod crlf;
mod demos;
mod deviation;
mod e2e;
mod gl41;
mod headless;
mod hidpi;
mod isolation;
mod keys_v_f12;
mod lab;
mod lab_folder;
mod lab_solutions;
mod lab_tess;
mod layers;
mod links;
mod mutants;
mod mutants_rust;
mod readme;
mod reload;
mod render;
mod report;
mod rules;
mod scenes;
mod script;
mod session;
mod stats;
mod steps;
mod tessellation;
mod textures;
mod timeline;
mod window_shots;
