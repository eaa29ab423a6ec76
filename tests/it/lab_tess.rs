//! The tess lab's content (labs/tess/): its reference surface.tesc is relief's own with the
//! lab's marks in place of tp6's, so it compiles and draws as relief does, and its starter
//! cuts T1–T3; and `project`, which its checks measure the screen with, agrees with `probe`.

use crate::common;

use std::path::Path;
use std::process::Command;

/// A shader's lines without its mark lines (`//@lab`, `//@stub`, `//@end`).
fn unmarked(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//@"))
        .collect()
}

fn read(rel: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_tess_reference_is_relief_s_tesc_outside_its_marks() {
    let lab = read("labs/tess/reference/shaders/surface.tesc");
    let own = read("shaders/surface.tesc");
    let (ours, theirs) = (unmarked(&lab), unmarked(&own));
    for (n, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        assert_eq!(
            a,
            b,
            "labs/tess/reference/shaders/surface.tesc, line {} unmarked",
            n + 1
        );
    }
    assert_eq!(ours.len(), theirs.len(), "the unmarked files' lengths");
    let (starter, parts) = relief::lab::starter(&lab).unwrap_or_else(|e| panic!("{e}"));
    assert!(!starter.contains("//@"), "a mark is left in the starter");
    let mut ids: Vec<String> = parts.into_iter().map(|p| p.requirement).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids, ["T1", "T2", "T3"]);
}

/// `relief test` of one script against relief's own workspace: its success and its lines.
fn check(name: &str, body: &str) -> (bool, String) {
    let dir = common::fresh("lab_tess", name);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, body).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(["test", "--root", env!("CARGO_MANIFEST_DIR")])
        .arg(&path)
        .env_remove("RELIEF_HEADLESS")
        .output()
        .expect("run relief");
    let out = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (o.status.success(), out)
}

/// A drawn point projects back onto the centre of the pixel that showed it, where the frame
/// is mono (the levels' view); clip w is the point's distance along the view axis; a call at
/// the top level or behind the camera is one line at its place.
#[test]
fn project_puts_a_drawn_point_back_on_its_pixel() {
    let (ok, out) = check(
        "agrees",
        r#"set("decorations", false);
at(0, || {
    for q in [[300, 300], [450, 340], [600, 280]] {
        let p = probe(q[0], q[1]);
        assert(p.hit, `no surface at ${q}`);
        let s = project(p.x, p.y, p.z);
        assert(abs(s.px - q[0] - 0.5) < 0.02 && abs(s.py - q[1] - 0.5) < 0.02,
            `pixel ${q} projects to ${s.px}, ${s.py}`);
        assert(s.depth > -1.0 && s.depth < 1.0, `depth ${s.depth}`);
    }
    camera(0, 90, 10);
    let o = project(0, 0, 0);
    assert(abs(o.w - 10.0) < 1e-3, `w ${o.w}`);
});
"#,
    );
    assert!(ok, "{out}");
    for (name, body, said) in [
        (
            "toplevel",
            "project(0, 0, 0);\nassert(true);\n",
            "project() works inside at() and bind() closures",
        ),
        (
            "behind",
            "at(0, || { camera(0, 90, 10); project(20, 0, 0); });\n",
            "project(20, 0, 0): the point is behind the camera",
        ),
    ] {
        let (ok, out) = check(name, body);
        assert!(!ok, "{name}: {out}");
        assert!(
            out.lines()
                .any(|l| l.contains(&format!("{name}.rhai:")) && l.contains(said)),
            "{name}: no line saying {said:?}:\n{out}"
        );
    }
}
