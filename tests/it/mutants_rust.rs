//! Mutation tests for the Rust side of a frame, the way cargo-mutants does it: the GL state
//! that src/render/mod.rs sets for the two stereo modes cannot be a shader line, so each
//! mutant here is one line of the crate's source changed in a copy of the crate, which is
//! built (`cargo build --offline --bin relief`) and must fail a scene script through
//! `relief test`. Production code has no switch for this; the mutated binary is just relief.
//!
//! - Rot: a mutant whose original text is not exactly once in its file fails this test,
//!   naming the mutant and the file, before anything is built.
//! - The copy lives in `<target>/mutants-rust/` (`crate/` and its own `target/`, since the
//!   running `cargo test` holds the lock on ours), so a second run is incremental. Its
//!   target is seeded from this test's own profile directory, so only relief itself is
//!   compiled: the dependencies are the ones `cargo test` just built. For their hashes to
//!   match, the build also builds an empty integration test, which makes cargo unify the
//!   dev-dependencies' features as `cargo test` does.
//! - Each mutant's run starts with a control script (mono, untouched by either mutant) that
//!   must pass on the same binary, so a build or run that can pass nothing is never taken for
//!   a kill. Then its suspects; only a survivor plays every script in tests/scenes/.
//!
//! The shader mutants are tests/it/mutants.rs; docs/testing.md lists both.

use crate::mutation;

use mutation::Mutant;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const MUTANTS: &[Mutant] = &[
    Mutant {
        name: "the anaglyph masks swapped",
        file: "src/render/mod.rs",
        from: "gpu.color_mask(left, !left, !left);",
        to: "gpu.color_mask(!left, left, left);",
        suspects: &["e12_stereo"],
    },
    Mutant {
        name: "the double-stereo eyes swapped (the left eye drawn on the right)",
        file: "src/render/mod.rs",
        from: "let x = if eye == Eye::Left { 0 } else { half };",
        to: "let x = if eye == Eye::Left { half } else { 0 };",
        suspects: &["e12_stereo", "mouse_light_double"],
    },
];

/// Mono, goldens and probes: it passes on every mutant above or the setup is broken.
const CONTROL: &str = "e01_default";

/// What the crate's build reads besides Cargo.toml and Cargo.lock: src/, the shaders,
/// scripts, textures and labs it embeds (`include_str!`, `include_dir!`) and the benches its
/// manifest names (build.rs is copied on its own).
const TREES: &[&str] = &["src", "shaders", "scripts", "textures", "labs", "benches"];

/// The empty integration test built beside the binary (see the module comment).
const UNIFY: &str = "unify_dev_features";

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `<target>/<profile>/`, where `cargo test` built this test and its dependencies: the test
/// runs as `<target>/<profile>/deps/it-<hash>`, whatever CARGO_TARGET_DIR says.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(Path::parent).unwrap().to_path_buf();
    assert!(
        dir.join("deps").is_dir() && dir.join(".fingerprint").is_dir(),
        "{} is not a cargo profile directory (this test runs from {})",
        dir.display(),
        exe.display()
    );
    dir
}

/// cargo's flag for the profile whose directory is `dir` ("debug" is the dev profile).
fn profile_args(dir: &Path) -> Vec<String> {
    match dir.file_name().unwrap().to_str().unwrap() {
        "debug" => vec!["--profile".into(), "dev".into()],
        name => vec!["--profile".into(), name.into()],
    }
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.is_file() {
            out.push(path);
        }
    }
}

fn copy_tree(from: &Path, to: &Path) {
    let mut all = Vec::new();
    files(from, &mut all);
    for f in all {
        let dest = to.join(f.strip_prefix(from).unwrap());
        std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
        std::fs::copy(&f, &dest).unwrap();
    }
}

/// The crate at `krate`, fresh from the repo, as its own workspace.
fn copy_crate(krate: &Path) {
    for tree in TREES {
        let _ = std::fs::remove_dir_all(krate.join(tree));
        if repo().join(tree).is_dir() {
            copy_tree(&repo().join(tree), &krate.join(tree));
        }
    }
    if repo().join("build.rs").exists() {
        std::fs::copy(repo().join("build.rs"), krate.join("build.rs")).unwrap();
    }
    std::fs::copy(repo().join("Cargo.lock"), krate.join("Cargo.lock")).unwrap();
    let mut manifest = std::fs::read_to_string(repo().join("Cargo.toml")).unwrap();
    if !manifest.contains("[workspace]") {
        // Not a member of whatever workspace holds the target directory.
        manifest.push_str("\n[workspace]\n");
    }
    std::fs::write(krate.join("Cargo.toml"), manifest).unwrap();
    let _ = std::fs::remove_dir_all(krate.join("tests"));
    std::fs::create_dir_all(krate.join("tests")).unwrap();
    std::fs::write(
        krate.join(format!("tests/{UNIFY}.rs")),
        "//! Built so that cargo resolves features as `cargo test` does.\n",
    )
    .unwrap();
}

/// Gives `to` (a profile directory) the build products of `from` that it lacks, so that
/// cargo finds the dependencies fresh. deps/ is hard-linked (rustc replaces an rlib or a
/// binary it rebuilds), except the dep-info files; the rest is copied, because cargo
/// rewrites fingerprints and build-script outputs in place, and a shared file would let the
/// mutant build change ours. Returns the files added.
fn seed(from: &Path, to: &Path) -> usize {
    let mut added = 0;
    for sub in ["deps", "build", ".fingerprint"] {
        let mut all = Vec::new();
        files(&from.join(sub), &mut all);
        for f in all {
            let dest = to.join(f.strip_prefix(from).unwrap());
            if dest.exists() {
                continue;
            }
            std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
            let link = sub == "deps" && f.extension().is_none_or(|e| e != "d");
            if !link || std::fs::hard_link(&f, &dest).is_err() {
                // With its time: cargo takes an output older than its inputs as stale.
                std::fs::copy(&f, &dest).unwrap();
                let modified = std::fs::metadata(&f).unwrap().modified().unwrap();
                let file = std::fs::File::options().write(true).open(&dest).unwrap();
                file.set_modified(modified).unwrap();
            }
            added += 1;
        }
    }
    added
}

/// Builds the binary in `krate`; returns the seconds it took and the crates compiled.
fn build(m: &Mutant, krate: &Path, target: &Path, profile: &[String]) -> (f64, Vec<String>) {
    let started = Instant::now();
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .current_dir(krate)
        .args(["build", "--offline", "--bin", "relief", "--test", UNIFY])
        .arg("--target-dir")
        .arg(target)
        .args(profile)
        .env_remove("CARGO_TARGET_DIR")
        // Each mutant rebuilds relief alone: incremental compilation pays there, even when
        // the outer build (a CI clone) turned it off.
        .env_remove("CARGO_INCREMENTAL")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "mutant {:?} ({}) does not build, so it tests nothing:\n{stderr}",
        m.name,
        m.file
    );
    let compiled = stderr
        .lines()
        .filter_map(|l| l.trim().strip_prefix("Compiling "))
        .map(|c| c.split(' ').next().unwrap_or(c).to_string())
        .collect();
    (started.elapsed().as_secs_f64(), compiled)
}

/// One script's line in `relief test`'s output: its stem and its first failure, if any.
struct Outcome {
    stem: String,
    failure: Option<String>,
}

/// `relief test` on `paths` with the mutated binary; its exit code, outcomes and all output.
fn relief_test(bin: &Path, krate: &Path, paths: &[PathBuf]) -> (Option<i32>, Vec<Outcome>, String) {
    let out = Command::new(bin)
        .arg("test")
        .args(paths)
        .arg("--root")
        .arg(krate)
        // Failing frames go to <cwd>/target/relief-test/, the mutants' own target.
        .current_dir(krate.parent().unwrap())
        .env_remove("CARGO_TARGET_DIR")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut outcomes: Vec<Outcome> = Vec::new();
    for line in stdout.lines() {
        let stem = |rest: &str| {
            let file = rest.split(" (").next().unwrap_or(rest);
            Path::new(file)
                .file_stem()
                .map_or(String::new(), |s| s.to_string_lossy().into_owned())
        };
        if let Some(rest) = line.strip_prefix("ok   ") {
            outcomes.push(Outcome {
                stem: stem(rest),
                failure: None,
            });
        } else if let Some(rest) = line.strip_prefix("FAIL ") {
            outcomes.push(Outcome {
                stem: stem(rest),
                failure: Some(String::new()),
            });
        } else if let Some(detail) = line.strip_prefix("     ") {
            if let Some(Outcome {
                failure: Some(f), ..
            }) = outcomes.last_mut()
            {
                if f.is_empty() {
                    *f = detail.to_string();
                }
            }
        }
    }
    let all = format!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    (out.status.code(), outcomes, all)
}

#[test]
fn every_rust_mutant_fails_a_scene_test() {
    let started = Instant::now();
    let scenes = repo().join("tests/scenes");
    let script = |stem: &str| scenes.join(format!("{stem}.rhai"));
    // Rot, before anything is built.
    for m in MUTANTS {
        let text = std::fs::read_to_string(repo().join(m.file)).unwrap();
        assert_eq!(
            text.matches(m.from).count(),
            1,
            "mutant {:?}: {} should hold {:?} exactly once; update the mutant with the code",
            m.name,
            m.file,
            m.from
        );
        for s in m.suspects.iter().chain([&CONTROL]) {
            assert!(script(s).is_file(), "mutant {:?}: no script {s}", m.name);
        }
    }
    let ours = profile_dir();
    let root = ours.parent().unwrap().join("mutants-rust");
    let (krate, target) = (root.join("crate"), root.join("target"));
    let profile_name = ours.file_name().unwrap();
    let seed_started = Instant::now();
    let seeded = seed(&ours, &target.join(profile_name));
    let seed_seconds = seed_started.elapsed().as_secs_f64();
    copy_crate(&krate);
    let bin = target
        .join(profile_name)
        .join(format!("relief{}", std::env::consts::EXE_SUFFIX));
    let mut rows = Vec::new();
    let mut survivors = Vec::new();
    let mut builds = Vec::new();
    for m in MUTANTS {
        let path = krate.join(m.file);
        let original = std::fs::read_to_string(repo().join(m.file)).unwrap();
        std::fs::write(&path, original.replacen(m.from, m.to, 1)).unwrap();
        let (seconds, compiled) = build(m, &krate, &target, &profile_args(&ours));
        eprintln!(
            "built {:?} in {seconds:.1} s, compiled: {}",
            m.name,
            compiled.join(", ")
        );
        builds.push(seconds);
        let mut paths = vec![script(CONTROL)];
        paths.extend(m.suspects.iter().map(|s| script(s)));
        let (code, outcomes, output) = relief_test(&bin, &krate, &paths);
        assert!(
            outcomes
                .iter()
                .any(|o| o.stem == CONTROL && o.failure.is_none()),
            "mutant {:?}: the control script {CONTROL} did not pass on the same build, so \
             this run proves nothing (exit {code:?}):\n{output}",
            m.name
        );
        let killers = |outcomes: Vec<Outcome>, code: Option<i32>, output: &str| {
            let k: Vec<(String, String)> = outcomes
                .into_iter()
                .filter_map(|o| Some((o.stem, o.failure?)))
                .collect();
            // Exit 1 is a failing script; anything else (a crash, a usage error) is not a kill.
            let want = if k.is_empty() { 0 } else { 1 };
            assert_eq!(code, Some(want), "relief test's exit code:\n{output}");
            k
        };
        let mut killer = killers(outcomes, code, &output);
        if killer.is_empty() {
            let (code, outcomes, output) = relief_test(&bin, &krate, std::slice::from_ref(&scenes));
            killer = killers(outcomes, code, &output);
        }
        std::fs::write(&path, &original).unwrap();
        if killer.is_empty() {
            survivors.push(m.name);
        } else {
            rows.push((m.name, killer));
        }
    }
    eprintln!("\n{:<66} killed by", "mutant");
    for (name, killers) in &rows {
        let (script, line) = &killers[0];
        let line: String = line.chars().take(160).collect();
        eprintln!("{name:<66} {script}: {line}");
        for (also, _) in &killers[1..] {
            eprintln!("{:<66} {also} too", "");
        }
    }
    let builds: Vec<String> = builds.iter().map(|s| format!("{s:.1} s")).collect();
    eprintln!(
        "{} mutants, {} killed; {seeded} files seeded in {seed_seconds:.1} s, builds {}, \
         {:.1} s in all",
        MUTANTS.len(),
        rows.len(),
        builds.join(" and "),
        started.elapsed().as_secs_f64()
    );
    assert!(
        survivors.is_empty(),
        "mutants no scene test caught (a missing test each): {survivors:?}"
    );
}
