//! Labs as data (src/lab/folder.rs, src/lab/proof/): a lab is a folder an instructor writes
//! without touching relief. tp6 exported gives the starter the built-in one gives; a lab made
//! from it with one mark and one check of the instructor's own gives that TODO, full marks
//! for the reference and a mutation table; every mistake in a lab folder is one line naming
//! its file and line.

use crate::common;
use crate::lab::{relief, text};
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file under `dir`, relative path → bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else {
                let rel = path
                    .strip_prefix(dir)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.push((rel, std::fs::read(&path).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// tp6 exported into a fresh folder.
fn exported(name: &str) -> PathBuf {
    let dir = common::fresh("lab-folder", name);
    let o = relief(&["lab", "export", "tp6", s(&dir)]);
    assert!(o.status.success(), "{}", text(&o));
    dir
}

#[test]
fn the_exported_tp6_gives_the_built_in_starter() {
    let dir = exported("export");
    for must in [
        "lab.toml",
        "reference/shaders/surface.tese",
        "checks/e03.rhai",
    ] {
        assert!(dir.join(must).is_file(), "{must} not exported");
    }
    let (built_in, from_folder) = (dir.with_extension("a"), dir.with_extension("b"));
    let _ = std::fs::remove_dir_all(&built_in);
    let _ = std::fs::remove_dir_all(&from_folder);
    for (lab, ws) in [("tp6", &built_in), (s(&dir), &from_folder)] {
        let o = relief(&["init", "--lab", lab, s(ws)]);
        assert!(o.status.success(), "{}", text(&o));
    }
    assert_eq!(files(&built_in), files(&from_folder));
    let tese = std::fs::read_to_string(from_folder.join("shaders/surface.tese")).unwrap();
    assert!(
        tese.contains("// TODO E3:") && !tese.contains("//@"),
        "{tese}"
    );
}

/// The instructor's own lab: tp6's reference with every mark removed, one new mark around
/// the clip planes' code, and one check of their own.
fn own_lab(dir: &Path) {
    let tese = dir.join("reference/shaders/surface.tese");
    let text = std::fs::read_to_string(&tese).unwrap();
    let mut out = String::new();
    for line in text.lines().filter(|l| !l.trim_start().starts_with("//@")) {
        if line.contains("gl_ClipDistance[0] =") {
            out.push_str("    //@lab C1 Cut the surface above z = 2 with the first clip plane.\n");
            out.push_str(line);
            out.push('\n');
            out.push_str("    //@stub gl_ClipDistance[0] = 1.0;\n    //@end\n");
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    std::fs::write(&tese, out).unwrap();
    for (name, _) in relief::workspace::SHADERS {
        let path = dir.join("reference/shaders").join(name);
        if *name != "surface.tese" {
            let t = std::fs::read_to_string(&path).unwrap();
            std::fs::write(&path, relief::lab::folder::unmarked(&t)).unwrap();
        }
    }
    std::fs::remove_dir_all(dir.join("checks")).unwrap();
    std::fs::create_dir_all(dir.join("checks")).unwrap();
    std::fs::write(
        dir.join("checks/c1.rhai"),
        r#"requirement("C1", "The top clip plane", 100);
set("z_scale", 5);
set("tess_inner", 32);
set("tess_outer", 32);
at(0, || {
    // facteurZ·Fct reaches far above 2: nothing drawn may rise above the plane z = 2.
    set("camera_phi", 40);
    let top = -1000.0;
    for j in 0..16 {
        for i in 0..24 {
            let p = probe(30 + i * 35, 20 + j * 36);
            if p.hit && p.z > top { top = p.z; }
        }
    }
    assert(top <= 2.001, `C1: the surface is drawn up to z = ${top}, above the clip plane z = 2`);
});
"#,
    )
    .unwrap();
    let toml = "id = \"clip\"\ntitle = \"Clip planes\"\n";
    std::fs::write(dir.join("lab.toml"), toml).unwrap();
}

#[test]
fn a_lab_of_ones_own_gives_its_todo_full_marks_and_a_mutation_table() {
    let dir = exported("own");
    own_lab(&dir);
    let ws = dir.with_extension("starter");
    let _ = std::fs::remove_dir_all(&ws);
    let o = relief(&["init", "--lab", s(&dir), s(&ws)]);
    assert!(o.status.success(), "{}", text(&o));
    let tese = std::fs::read_to_string(ws.join("shaders/surface.tese")).unwrap();
    assert!(tese.contains("// TODO C1: Cut the surface"), "{tese}");
    assert!(!tese.contains("TODO E"), "tp6's marks are gone: {tese}");
    let o = relief(&["lab", "check", s(&dir), "--max-mutants", "4", "--json"]);
    let said = text(&o);
    assert!(o.status.success(), "{said}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let json: serde_json::Value =
        serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {said}"));
    assert_eq!(
        json["reference_points"],
        serde_json::json!([100.0, 100.0]),
        "{said}"
    );
    assert_eq!(json["starter_loses"], serde_json::json!(["C1"]), "{said}");
    let row = &json["requirements"][0];
    assert_eq!(row["id"], "C1", "{said}");
    let mutants = row["mutants"].as_u64().unwrap();
    assert!((1..=4).contains(&mutants), "at most --max-mutants: {said}");
    let accounted = row["killed"].as_u64().unwrap()
        + ["by_others", "survived", "equivalent"]
            .iter()
            .map(|k| row[k].as_array().unwrap().len() as u64)
            .sum::<u64>()
        + row["uncompiled"].as_u64().unwrap();
    assert_eq!(accounted, mutants, "every mutant is counted once: {said}");
    assert!(row["killed"].as_u64().unwrap() > 0, "{said}");
}

#[test]
fn every_mistake_in_a_lab_folder_is_one_line_at_its_file_and_line() {
    let dir = exported("errors");
    let tese = dir.join("reference/shaders/surface.tese");
    let good = std::fs::read_to_string(&tese).unwrap();
    let line_of = |needle: &str| good.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let shown = |rel: &str| format!("{}/{rel}", s(&dir));
    // A mark without its end: the line after its stubs, which moved up by one.
    let open = line_of("//@lab E2 Two clip planes");
    let after = line_of("gl_Position = uProj") - 1;
    std::fs::write(
        &tese,
        good.replace("    //@end\n    gl_Position", "    gl_Position"),
    )
    .unwrap();
    let o = relief(&["init", "--lab", s(&dir), s(&dir.with_extension("ws"))]);
    let said = text(&o);
    assert_eq!(o.status.code(), Some(2), "{said}");
    let want = format!(
        "{}:{after}: the E2 block opened at line {open} needs its //@end here",
        shown("reference/shaders/surface.tese")
    );
    assert!(said.contains(&want), "{want:?} in {said}");
    assert_eq!(said.trim().lines().count(), 1, "{said}");
    // An unknown requirement (no mutants: the lines are what is tested).
    std::fs::write(&tese, good.replace("//@lab E2 ", "//@lab Z9 ")).unwrap();
    let o = relief(&["lab", "check", s(&dir), "--max-mutants", "0"]);
    let said = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let want = format!(
        "{}:{open}: //@lab Z9: no check declares requirement Z9",
        shown("reference/shaders/surface.tese")
    );
    assert!(said.contains(&want), "{want:?} in {said}");
    // A stub that does not compile, named at its reference line.
    let stub = line_of("//@stub gl_ClipDistance[0] = 1.0;");
    std::fs::write(
        &tese,
        good.replace(
            "//@stub gl_ClipDistance[0] = 1.0;",
            "//@stub gl_ClipDistance[0] = nope;",
        ),
    )
    .unwrap();
    let o = relief(&["lab", "check", s(&dir), "--max-mutants", "0"]);
    let said = String::from_utf8_lossy(&o.stdout).to_string();
    let want = format!(
        "a stub does not compile: {}:{stub}:",
        shown("reference/shaders/surface.tese")
    );
    assert!(said.contains(&want), "{want:?} in {said}");
    std::fs::write(&tese, &good).unwrap();
    // A check that does not load: named in the lab folder, at its line.
    std::fs::write(
        dir.join("checks/e99.rhai"),
        "requirement(\"E9\", \"x\", 1);\nlet x = ;\n",
    )
    .unwrap();
    let o = relief(&["lab", "check", s(&dir), "--max-mutants", "0"]);
    let said = String::from_utf8_lossy(&o.stdout).to_string();
    let want = format!("{}:2:", shown("checks/e99.rhai"));
    assert!(said.contains(&want), "{want:?} in {said}");
    assert!(
        !said.contains("relief-lab-check-"),
        "no scratch path: {said}"
    );
    std::fs::remove_file(dir.join("checks/e99.rhai")).unwrap();
    // lab.toml: a key it does not have, at its line.
    std::fs::write(
        dir.join("lab.toml"),
        "id = \"x\"\ntitle = \"X\"\npoints = 3\n",
    )
    .unwrap();
    let o = relief(&["lab", "check", s(&dir)]);
    let said = text(&o);
    assert_eq!(o.status.code(), Some(2), "{said}");
    assert!(
        said.contains(&format!("{}:3: unknown key \"points\"", shown("lab.toml"))),
        "{said}"
    );
    assert_eq!(said.trim().lines().count(), 1, "{said}");
}

/// Both shipped labs prove themselves, a mutant per part (the whole run, every mutant, is
/// `relief lab check tp6 --max-mutants 1000`: docs/instructors.md, "Prove your lab").
#[test]
fn the_shipped_labs_prove_themselves() {
    for (lab, marked) in [
        ("tess", &["T1", "T2", "T3"][..]),
        (
            "tp6",
            &["E1", "E2", "E3", "E4", "E5", "E6", "E7", "E8", "E9"][..],
        ),
    ] {
        let o = relief(&["lab", "check", lab, "--max-mutants", "1"]);
        let said = text(&o);
        assert!(o.status.success(), "{lab}: {said}");
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(stdout.contains("reference: 100 of 100"), "{said}");
        assert!(
            stdout.contains(&format!("starter: loses {}", marked.join(", "))),
            "{said}"
        );
        for id in marked {
            let row = stdout
                .lines()
                .find(|l| l.starts_with(&format!("{id} ")))
                .unwrap_or_else(|| panic!("no row for {id}: {said}"));
            let cells: Vec<&str> = row.split_whitespace().collect();
            assert_eq!(cells.len(), 9, "{row}");
        }
    }
    let ws = common::fresh("lab-folder", "tess-starter");
    let o = relief(&["init", "--lab", "tess", s(&ws)]);
    assert!(o.status.success(), "{}", text(&o));
    let tesc = std::fs::read_to_string(ws.join("shaders/surface.tesc")).unwrap();
    for id in ["T1", "T2", "T3"] {
        assert!(tesc.contains(&format!("// TODO {id}:")), "{id}: {tesc}");
    }
    assert!(ws.join("README.md").is_file() && ws.join("checks/t1.rhai").is_file());
    let toml = std::fs::read_to_string(ws.join("lab.toml")).unwrap();
    assert!(toml.contains("id = \"tess\""), "{toml}");
}

/// `relief lab check` tells an equivalent mutant from a survivor by `Case::observed`, what a
/// check read from what was drawn: the same for the same drawing in two runs, or for a
/// shader changed in its comments only, and another for a shader that draws otherwise.
#[test]
fn what_a_check_read_is_the_same_for_the_same_drawing_only() {
    use relief::testrun::{Options, Runner};
    let dir = common::fresh("lab-folder", "observed");
    relief::workspace::Workspace::init(&dir).unwrap();
    let check = dir.join("probe.rhai");
    std::fs::write(
        &check,
        "at(0, || { let p = probe(450, 300); assert(p.hit, \"the surface\"); assert(get(\"primitives\") > 0, \"drawn\"); });\n",
    )
    .unwrap();
    let observed = || {
        let mut opts = Options::new(&dir);
        opts.lab = None;
        let case = Runner::new(opts).unwrap().run_one(&check);
        assert!(case.failures.is_empty(), "{:?}", case.failures);
        case.observed
    };
    let first = observed();
    assert_eq!(
        observed(),
        first,
        "two runs of the same drawing read the same"
    );
    let common_glsl = dir.join("shaders/surface_common.glsl");
    let text = std::fs::read_to_string(&common_glsl).unwrap();
    std::fs::write(&common_glsl, format!("// a comment\n{text}")).unwrap();
    assert_eq!(observed(), first, "a comment changes nothing drawn");
    let taller = text.replace(
        "return uZScale * Fct(uFunction, p);",
        "return 1.5 * uZScale * Fct(uFunction, p);",
    );
    assert_ne!(taller, text, "the mutated line is in the shader");
    std::fs::write(&common_glsl, taller).unwrap();
    assert_ne!(observed(), first, "a taller surface reads otherwise");
}

/// Which lab grades a workspace: the one its lab.toml names, tp6 without one, none for a
/// lab relief does not have or a lab.toml that is a link out of the workspace.
#[test]
fn a_workspace_is_graded_by_the_lab_its_lab_toml_names() {
    use relief::lab::folder::of_workspace;
    let dir = common::fresh("lab-folder", "of-workspace");
    std::fs::create_dir_all(&dir).unwrap();
    let id = |d: &Path| of_workspace(d).map(|lab| lab.id);
    assert_eq!(id(&dir).as_deref(), Some("tp6"), "no lab.toml: tp6");
    let toml = dir.join("lab.toml");
    std::fs::write(&toml, "id = \"tess\"\ntitle = \"T\"\n").unwrap();
    assert_eq!(id(&dir).as_deref(), Some("tess"));
    std::fs::write(&toml, "id = \"mine\"\ntitle = \"M\"\n").unwrap();
    assert_eq!(id(&dir), None, "a lab relief does not have");
    #[cfg(unix)]
    {
        let outside = dir.with_extension("lab.toml");
        std::fs::write(&outside, "id = \"tess\"\ntitle = \"T\"\n").unwrap();
        std::fs::remove_file(&toml).unwrap();
        std::os::unix::fs::symlink(&outside, &toml).unwrap();
        assert_eq!(id(&dir), None, "a link out of the workspace is never read");
    }
}
