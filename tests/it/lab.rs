//! The lab kit's starter (`relief init --lab tp6`, src/lab/mod.rs): it is the reference with the
//! student's parts cut out, it compiles, and it draws what the course's base code shows, a
//! flat square at level 1, whatever the keys ask; the reference on the same scene does not.

use crate::common;

use common::scene;
use relief::capture::Offscreen;
use relief::render::Output;
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::process::{Command, Output as Run};

pub fn relief(args: &[&str]) -> Run {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .expect("run relief")
}

pub fn text(o: &Run) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn fresh(name: &str) -> PathBuf {
    common::fresh("lab", name)
}

fn offscreen(root: &Path) -> Offscreen {
    let mut ws = Workspace::open(root).unwrap();
    ws.load_scripts().unwrap_or_else(|e| panic!("{e}"));
    let (images, bad) = ws.load_textures();
    assert!(bad.is_empty(), "{bad:?}");
    let (o, refused) = Offscreen::new(&ws, &images).unwrap_or_else(|e| panic!("{e}"));
    assert!(refused.is_empty(), "{refused:?}");
    o
}

/// (drawn pixels, the largest |z|, the largest |x| or |y|, primitives) of `keys`' scene.
fn drawn(o: &Offscreen, keys: &str) -> (usize, f32, f32, u64) {
    o.renderer.enable_stats(o.gpu());
    let img = o
        .floats(&scene(450, 300, keys, &[]), Output::Position)
        .unwrap();
    let primitives = o.renderer.wait_stats().expect("counted").primitives;
    let (mut n, mut z, mut xy) = (0, 0f32, 0f32);
    for p in img.pixels().filter(|p| p[3] > 0.0) {
        n += 1;
        z = z.max(p[2].abs());
        xy = xy.max(p[0].abs()).max(p[1].abs());
    }
    (n, z, xy, primitives)
}

#[test]
fn the_starter_compiles_and_draws_the_flat_square_at_level_1() {
    let dir = fresh("starter");
    let d = dir.to_str().unwrap();
    let o = relief(&["init", "--lab", "tp6", d]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("the tp6 starter"), "{}", text(&o));
    // Every cut part is a TODO, and no mark is left.
    let mut todos = Vec::new();
    for entry in std::fs::read_dir(dir.join("shaders")).unwrap() {
        let source = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        assert!(!source.contains("//@"), "a mark is left");
        for line in source.lines() {
            if let Some(rest) = line.trim().strip_prefix("// TODO E") {
                todos.push(rest.split(':').next().unwrap().parse::<u32>().unwrap());
            }
        }
    }
    todos.sort();
    todos.dedup();
    assert_eq!(todos, (1..=9).collect::<Vec<_>>());
    // It compiles as it stands.
    let o = relief(&["check", "--root", d]);
    assert!(o.status.success(), "{}", text(&o));

    // Level 1, one patch: 2 triangles, flat, the corners where the vertex stage puts them
    // (the model matrix is the student's to apply), even at level 40 with function 3.
    let starter = offscreen(&dir);
    for keys in [
        "",
        "f f f u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u u",
    ] {
        let (n, z, xy, primitives) = drawn(&starter, keys);
        assert!(n > 1000, "{keys:?}: only {n} pixels drawn");
        assert_eq!(z, 0.0, "{keys:?}: the starter is not flat");
        assert!(xy <= 1.0 + 1e-5, "{keys:?}: reaches {xy}");
        assert_eq!(primitives, 2, "{keys:?}");
    }
    // The control: the reference on the same scenes is displaced, scaled and subdivided.
    let reference = common::offscreen();
    let (_, z, xy, primitives) = drawn(&reference, "f f f u u u u u u u u u u");
    assert!(
        z > 0.1 && xy > 1.5 && primitives > 2,
        "{z} {xy} {primitives}"
    );
}

#[test]
fn init_lab_keeps_existing_files_and_refuses_an_unknown_lab() {
    let dir = fresh("kept");
    let d = dir.to_str().unwrap();
    assert!(relief(&["init", "--lab", "tp6", d]).status.success());
    let mine = dir.join("shaders/surface.tese");
    std::fs::write(&mine, "// my work\n").unwrap();
    let o = relief(&["init", "--lab", "tp6", d]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "// my work\n");
    assert!(
        text(&o)
            .lines()
            .any(|l| l.starts_with("relief: kept ") && l.contains("surface.tese")),
        "{}",
        text(&o)
    );

    let o = relief(&["init", "--lab", "tp7", fresh("tp7").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let said = text(&o);
    // The labs relief has, listed by name (tp6 among them).
    let listed = said
        .trim()
        .strip_prefix("relief: --lab tp7: no such lab; the labs are: ")
        .unwrap_or_else(|| panic!("{said}"));
    assert!(listed.split([',', ' ']).any(|l| l == "tp6"), "{said}");
    assert_eq!(said.trim().lines().count(), 1, "{said}");
    assert!(!fresh("tp7").exists());
}

/// A numeric E3 check: what was drawn against facteurZ·Fct on the CPU, where it is displaced.
const E3_CHECK: &str = r#"requirement("E3", "Displacement by Fct(x, y)", 10);
set("function", 3);
at(0, || {
    let seen = 0.0;
    for py in [200, 300, 400] {
        for px in [300, 450, 600] {
            let p = probe(px, py);
            if p.hit && abs(p.z) < 1.9 {
                let want = height(p.x, p.y);
                seen = max(seen, abs(want));
                assert(abs(p.z - want) < 0.05, `E3: at (${p.x}, ${p.y}) z = ${p.z}, facteurZ·Fct gives ${want}`);
            }
        }
    }
    assert(seen > 0.1, "E3: no probe reached a displaced point");
});
"#;

/// Two workspaces, the reference and the starter, graded by checks of two requirements.
fn class(name: &str, checks: &[(&str, &str)]) -> PathBuf {
    let dir = fresh(name);
    std::fs::create_dir_all(dir.join("checks")).unwrap();
    for (file, text) in checks {
        std::fs::write(dir.join("checks").join(file), text).unwrap();
    }
    let d = |w: &str| dir.join(w).to_str().unwrap().to_string();
    assert!(relief(&["init", &d("ref")]).status.success());
    assert!(relief(&["init", "--lab", "tp6", &d("stu")])
        .status
        .success());
    dir
}

fn grade(dir: &Path, extra: &[&str]) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_relief"));
    cmd.args(["test", "--root", "ref", "--root", "stu", "checks"])
        .args(extra)
        .current_dir(dir)
        .env_remove("RELIEF_HEADLESS")
        .env("GITHUB_STEP_SUMMARY", dir.join("summary.md"));
    cmd.output().expect("run relief test")
}

#[test]
fn grades_give_a_requirements_points_when_all_its_scripts_pass() {
    let dir = class(
        "grades",
        &[
            ("e03.rhai", E3_CHECK),
            // E11 twice: its points once, when both pass.
            (
                "e11.rhai",
                "requirement(\"E11\", \"facteurZ\", 2.5);\nassert(true);\n",
            ),
            (
                "e11b.rhai",
                "requirement(\"E11\", \"facteurZ\", 2.5);\nassert(get(\"z_scale\") != 0.0);\n",
            ),
        ],
    );
    let o = grade(
        &dir,
        &[
            "--grades",
            "g.csv",
            "--grades",
            "results.json",
            "--report",
            "report",
        ],
    );
    // The starter fails E3: exit 1, and the grades are written all the same.
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("points stu: 2.5 of 12.5"), "{}", text(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("g.csv")).unwrap(),
        "workspace,E3,E11,total\nref,10,2.5,12.5\nstu,0,2.5,2.5\n"
    );
    // The gradebooks name the relief that graded, as `relief --version` does.
    let version = Command::new(env!("CARGO_BIN_EXE_relief"))
        .arg("--version")
        .output()
        .unwrap();
    let version = String::from_utf8(version.stdout).unwrap();
    let graded_by = format!("graded by {}", version.trim());
    for (who, score, e3) in [("ref", 12.5, 10.0), ("stu", 2.5, 0.0)] {
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("results-{who}.json"))).unwrap(),
        )
        .unwrap();
        assert_eq!(json["score"], score, "{who}: {json}");
        assert_eq!(json["output"], graded_by, "{who}: {json}");
        let tests = json["tests"].as_array().unwrap();
        assert_eq!(tests.len(), 2);
        assert_eq!(tests[0]["name"], "E3 Displacement by Fct(x, y)");
        assert_eq!(tests[0]["score"], e3);
        assert_eq!(tests[0]["max_score"], 10.0);
        assert_eq!(tests[0]["visibility"], "visible");
        let output = tests[0]["output"].as_str().unwrap();
        if who == "stu" {
            assert!(
                output.contains("checks/e03.rhai:") && output.contains("E3: "),
                "{output}"
            );
        } else {
            assert_eq!(output, "passed");
        }
    }
    // The HTML grid: a column per requirement and the total, rows by total, highest first,
    // a failure's lines folded in its cell.
    let html = std::fs::read_to_string(dir.join("report/index.html")).unwrap();
    assert!(
        html.contains("<th title=\"Displacement by Fct(x, y)\">E3 <small>(10)</small></th><th title=\"facteurZ\">E11 <small>(2.5)</small></th><th>total <small>(of 12.5)</small></th>"),
        "{html}"
    );
    let (ref_row, stu_row) = (
        html.find(">ref</a></th>").unwrap(),
        html.find(">stu</a></th>").unwrap(),
    );
    assert!(ref_row < stu_row, "the higher total first");
    assert!(
        html.contains(
            "<td class=\"pass\">✓ 10</td><td class=\"pass\">✓ 2.5</td><td><b>12.5</b></td>"
        ),
        "{html}"
    );
    assert!(
        html.contains("<td class=\"fail\"><details><summary>✗ 0</summary><small>checks/e03.rhai:"),
        "{html}"
    );
    let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(
        summary.contains("| workspace | E3 (10) | E11 (2.5) | total (12.5) |"),
        "{summary}"
    );
    assert!(
        summary.contains("| stu | ✗ 0 | ✓ 2.5 | **2.5** |"),
        "{summary}"
    );
    assert!(summary.contains(&format!("\n{graded_by}\n")), "{summary}");
}

#[test]
fn bad_declarations_and_bad_grade_files_are_one_line_each() {
    let dir = class(
        "declarations",
        &[
            (
                "a.rhai",
                "requirement(\"E3\", \"Displacement\", 10);\nassert(true);\n",
            ),
            (
                "b.rhai",
                "assert(true);\nrequirement(\"E3\", \"Displacement\", 5);\n",
            ),
            ("c.rhai", "requirement(\"E4\", \"\", 5);\n"),
            ("d.rhai", "requirement(\"E5\", \"Lights\", -1);\n"),
        ],
    );
    let o = grade(&dir, &["--grades", "g.csv"]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    // The same id with other points: an error at the later declaration, and no points for
    // anyone until they agree.
    assert!(
        out.contains("checks/b.rhai:2:1: error: requirement E3: declared as (\"Displacement\", 5) here but as (\"Displacement\", 10) at checks/a.rhai:1"),
        "{out}"
    );
    assert!(
        out.contains(
            "checks/c.rhai:1:1: error: requirement(\"E4\", \"\", 5): the requirement needs a title"
        ),
        "{out}"
    );
    assert!(out.contains("checks/d.rhai:1:1: error: requirement(\"E5\", \"Lights\", -1): points are a number ≥ 0"), "{out}");
    assert_eq!(
        std::fs::read_to_string(dir.join("g.csv")).unwrap(),
        "workspace,E3,total\nref,0,0\nstu,0,0\n"
    );
    // Files that cannot be written are refused before anything runs.
    for (arg, line) in [
        ("g.txt", "relief: --grades g.txt: expected a .csv file (a gradebook's import) or a .json file (Gradescope's results.json)"),
        ("no/g.csv", "relief: --grades no/g.csv: no such folder no"),
    ] {
        let o = grade(&dir, &["--grades", arg]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert_eq!(text(&o).trim(), line);
    }
}

/// The kit's own checks (labs/tp6/checks/, written into the starter's checks/): the reference
/// earns every point, and the starter fails exactly the requirements whose parts it cut.
#[test]
fn the_reference_passes_every_check_and_the_starter_fails_exactly_what_it_cut() {
    let dir = class("kit", &[]);
    let checks = dir.join("stu/checks");
    // The checks measure numbers: no goldens come with them.
    assert!(checks.join("e01.rhai").is_file() && !checks.join("golden").exists());
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args([
            "test",
            "--root",
            "ref",
            "--root",
            "stu",
            "stu/checks",
            "--grades",
            "g.csv",
        ])
        .current_dir(&dir)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let csv = std::fs::read_to_string(dir.join("g.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let ids: Vec<String> = (1..=12).map(|i| format!("E{i}")).collect();
    assert_eq!(rows[0][1..13], ids, "{csv}");
    assert_eq!(rows[1][0], "ref");
    assert_eq!(
        rows[1][13],
        "100",
        "the reference earns every point:\n{csv}\n{}",
        text(&o)
    );
    // What the starter fails, against what it cut.
    let mut cut: Vec<String> = relief::workspace::SHADERS
        .iter()
        .flat_map(|(_, source)| relief::lab::starter(source).unwrap().1)
        .map(|part| part.requirement)
        .collect();
    cut.sort_by(|a, b| relief::script::requirement::id_order(a, b));
    cut.dedup();
    let failed: Vec<String> = ids
        .iter()
        .zip(&rows[2][1..13])
        .filter(|(_, points)| **points == "0")
        .map(|(id, _)| id.clone())
        .collect();
    assert_eq!(rows[2][0], "stu");
    assert_eq!(failed, cut, "{csv}\n{}", text(&o));
}

/// The lab's CPU references in a check: `shade` and `texel` agree with the reference's drawn
/// pixel to the 8-bit rounding, and a bad call is one line at its place.
#[test]
fn shade_and_texel_answer_in_a_check_and_refuse_bad_calls_with_a_line() {
    let dir = fresh("cpu");
    std::fs::create_dir_all(&dir).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let check = |name: &str, body: &str| {
        let path = dir.join(format!("{name}.rhai"));
        std::fs::write(&path, body).unwrap();
        relief(&["test", "--root", root, path.to_str().unwrap()])
    };
    let o = check(
        "agrees",
        r#"set("decorations", false);
set("function", 0);
set("camera_phi", 20);
set("color_texture", 9);
at(0, || {
    for px in [300, 450, 600] {
        let p = probe(px, 300);
        let t = texel(9, p.u, p.v);
        let s = shade(p, t);
        assert(abs(p.g - s.g) <= 0.5 / 255.0 + 1e-6, `at ${px}: drawn ${p.g}, shade ${s.g}`);
        // The plain material is brighter than the texture's greens here.
        assert(shade(p).g > s.g, `plain ${shade(p).g} against ${s.g}`);
    }
});
"#,
    );
    assert!(o.status.success(), "{}", text(&o));
    for (name, body, said) in [
        (
            "texel0",
            "at(0, || { texel(0, 0.5, 0.5); });\n",
            "texel(0, …): textures are numbered from 1",
        ),
        (
            "texel99",
            "at(0, || { texel(99, 0.5, 0.5); });\n",
            "texture 99 is not loaded",
        ),
        (
            "shadey",
            "at(0, || { shade(#{x: 1.0}); });\n",
            "shade(): the probe has no `y` (pass what probe() returns)",
        ),
        (
            "shadergb",
            "at(0, || { shade(probe(450, 300), [1.0, 0.5]); });\n",
            "shade(): a colour is [r, g, b], got 2 values",
        ),
        (
            "toplevel",
            "shade(#{x: 0.0, y: 0.0, z: 0.0, nx: 0.0, ny: 0.0, nz: -1.0});\nassert(true);\n",
            "shade() works inside at() and bind() closures",
        ),
    ] {
        let o = check(name, body);
        let out = text(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {out}");
        assert!(
            out.lines()
                .any(|l| l.contains(&format!("{name}.rhai:")) && l.contains(said)),
            "{name}: no line saying {said:?}:\n{out}"
        );
    }
}
