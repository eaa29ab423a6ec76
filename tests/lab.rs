//! The lab kit's starter (`relief init --lab tp6`, src/lab.rs): it is the reference with the
//! student's parts cut out, it compiles, and it draws what the course's base code shows, a
//! flat square at level 1, whatever the keys ask; the reference on the same scene does not.

mod common;

use common::scene;
use relief::capture::Offscreen;
use relief::render::Output;
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::process::{Command, Output as Run};

fn relief(args: &[&str]) -> Run {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .expect("run relief")
}

fn text(o: &Run) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn fresh(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("lab")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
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
    assert_eq!(
        text(&o).trim(),
        "relief: --lab tp7: no such lab; the labs are: tp6"
    );
    assert!(!fresh("tp7").exists());
}
