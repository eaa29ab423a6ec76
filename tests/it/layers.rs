//! ARCHITECTURE.md's layer table holds: every module of `src/` is in it, and no module's code
//! names a module its layer may not use (`crate::x` in the library, `relief::x` in
//! `src/main.rs`). The table is read from ARCHITECTURE.md itself, so the document and the
//! code cannot drift apart. Comments and a file's trailing `#[cfg(test)] mod` are not code
//! the layers constrain.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// One row of the table: its name, its modules, and the layers or modules it may use.
struct Layer {
    name: String,
    modules: BTreeSet<String>,
    may_use: String,
}

fn ticked(text: &str) -> Vec<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn table() -> Vec<Layer> {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/ARCHITECTURE.md")).unwrap();
    let section = doc
        .split("\n## Layers")
        .nth(1)
        .and_then(|s| s.split("\n## ").next())
        .expect("ARCHITECTURE.md has a Layers section");
    section
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|---") && !l.starts_with("| layer"))
        .map(|row| {
            let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
            assert_eq!(cells.len(), 3, "a layer row has three cells: {row}");
            Layer {
                name: cells[0].to_string(),
                modules: ticked(cells[1]).into_iter().collect(),
                // The rule's first sentence; what follows explains it.
                may_use: cells[2].split(". ").next().unwrap().to_string(),
            }
        })
        .collect()
}

/// For each module, the modules it may name: its own layer's and those its row allows.
fn allowed(layers: &[Layer]) -> BTreeMap<String, BTreeSet<String>> {
    let layer_of = |token: &str| -> Vec<usize> {
        let token = token.trim().trim_matches('`');
        if token == "everything below" {
            return vec![];
        }
        (0..layers.len())
            .filter(|&i| layers[i].name.starts_with(token) || layers[i].modules.contains(token))
            .collect()
    };
    let mut out = BTreeMap::new();
    for (i, layer) in layers.iter().enumerate() {
        let mut ok: BTreeSet<String> = layer.modules.clone();
        for token in layer.may_use.split(',') {
            let token = token.trim();
            if token == "everything below" {
                for below in &layers[..i] {
                    ok.extend(below.modules.iter().cloned());
                }
            } else if layer.name == "binary" {
                ok.insert(token.trim_matches('`').to_string());
            } else {
                for j in layer_of(token) {
                    assert!(
                        j < i,
                        "{}: may use {token}, which is not below it",
                        layer.name
                    );
                    ok.extend(layers[j].modules.iter().cloned());
                }
            }
        }
        for m in &layer.modules {
            out.insert(m.clone(), ok.clone());
        }
    }
    out
}

/// The modules a source file's code names with `prefix` (`crate::` or `relief::`).
fn named(source: &str, prefix: &str) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    let mut lines = source.lines().peekable();
    while let Some(line) = lines.next() {
        let code = line.split("//").next().unwrap();
        if code.trim() == "#[cfg(test)]"
            && lines.peek().is_some_and(|l| l.trim().starts_with("mod "))
        {
            break;
        }
        for (at, _) in code.match_indices(prefix) {
            let before = code[..at].chars().last();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let rest = &code[at + prefix.len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                names.insert(name);
            }
        }
    }
    names
}

/// Every `.rs` file under `dir`, recursively (also the rules' walk, `super::rules`).
pub(crate) fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_module_names_a_layer_above_its_own() {
    let layers = table();
    let allowed = allowed(&layers);
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    all.sort();
    let mut wrong = Vec::new();
    for path in &all {
        let rel = path.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        if module == "lib" {
            continue;
        }
        // The binary's files (`src/main.rs` and the modules it declares, which the binary's
        // row names) name the library as `relief::`.
        let file = format!("src/{first}");
        let binary = layers.iter().find(|l| l.name == "binary");
        let (module, prefix) = if binary.is_some_and(|b| b.modules.contains(&file)) {
            ("src/main.rs".to_string(), "relief::")
        } else {
            (module, "crate::")
        };
        let Some(ok) = allowed.get(&module) else {
            wrong.push(format!(
                "src/{}: module {module} is not in ARCHITECTURE.md's layer table",
                rel.display()
            ));
            continue;
        };
        let source = std::fs::read_to_string(path).unwrap();
        for name in named(&source, prefix) {
            if !ok.contains(&name) {
                wrong.push(format!(
                    "src/{}: {module} uses {prefix}{name}, a layer it may not use",
                    rel.display()
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} import(s) against the layers:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn the_checker_sees_what_it_must() {
    let src = "use crate::gpu::Gpu; // crate::verbs in a comment\nlet x = my_crate::y;\n#[cfg(test)]\nmod tests { use crate::app; }\n";
    assert_eq!(named(src, "crate::"), BTreeSet::from(["gpu".to_string()]));
    let layers = table();
    let allowed = allowed(&layers);
    assert!(allowed["render"].contains("gpu"));
    assert!(
        !allowed["render"].contains("script"),
        "drawing may not use scripts"
    );
    assert!(!allowed["script"].contains("gpu"), "scripts never use GL");
    assert!(allowed["verbs"].contains("render"));
    assert_eq!(
        allowed["src/main.rs"],
        BTreeSet::from([
            "app".to_string(),
            "verbs".to_string(),
            "src/main.rs".to_string(),
            "src/cli.rs".to_string(),
            "src/process.rs".to_string()
        ])
    );
}
