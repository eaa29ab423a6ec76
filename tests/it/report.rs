//! `relief test --report DIR`: the HTML report, checked as a file and in a real browser
//! (headless Chromium: every image loads after the folder is moved elsewhere).
//!
//! Needs Chromium (`apt-get install chromium`, as .ci/run does). Without it the browser half
//! fails when CI is set, and says it did not run otherwise.

use std::path::{Path, PathBuf};
use std::process::Command;

fn temp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("report-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Three scripts in `dir/t`: a screenshot against another scene's golden (fails), one
/// against its own (passes), and a failing assert.
fn scenario(dir: &Path) {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let t = dir.join("t");
    for (name, golden) in [
        ("a", "e03_functions/function-4.png"),
        ("b", "e01_default/default.png"),
    ] {
        std::fs::create_dir_all(t.join("golden").join(name)).unwrap();
        std::fs::copy(
            repo.join("tests/scenes/golden").join(golden),
            t.join("golden").join(name).join("x.png"),
        )
        .unwrap();
        std::fs::write(t.join(format!("{name}.rhai")), "screenshot(\"x\");\n").unwrap();
    }
    std::fs::write(
        t.join("c.rhai"),
        "at(0, || assert(get(\"z_scale\") > 5, \"too flat\"));\n",
    )
    .unwrap();
}

fn report(dir: &Path) -> String {
    scenario(dir);
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args([
            "--root",
            env!("CARGO_MANIFEST_DIR"),
            "test",
            "t",
            "--report",
            "out",
        ])
        .current_dir(dir)
        .env_remove("DISPLAY")
        .output()
        .expect("run relief");
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.ends_with("1 passed, 2 failed\n"), "{out}");
    // Moved, as a CI artefact would be: relative paths must still hold.
    std::fs::rename(dir.join("out"), dir.join("moved")).unwrap();
    std::fs::read_to_string(dir.join("moved/index.html")).unwrap()
}

#[test]
fn the_report_puts_failures_first_with_their_images_and_lines() {
    let dir = temp("file");
    let html = report(&dir);
    let at = |s: &str| {
        html.find(s)
            .unwrap_or_else(|| panic!("{s:?} missing from:\n{html}"))
    };
    assert!(at("FAIL t/a.rhai") < at("FAIL t/c.rhai") && at("FAIL t/c.rhai") < at("ok t/b.rhai"));
    at("1 passed, 2 failed");
    at("llvmpipe");
    at("t/c.rhai:1:10: error: too flat");
    at("score 0.");
    at("(at least 0.99 to pass)");
    assert!(
        at("<details class=\"case passed\">") > at("FAIL t/c.rhai"),
        "passing scripts fold away"
    );
    assert!(
        !html.contains("<script") && !html.contains("http"),
        "no script, no network"
    );
    // Golden, actual and diff of the failure, and the passing script's thumbnail, all copied.
    let srcs: Vec<&str> = html
        .split("src=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect();
    assert_eq!(srcs.len(), 4, "{srcs:?}");
    for src in srcs {
        assert!(src.starts_with("img/"), "{src} is relative");
        assert!(dir.join("moved").join(src).is_file(), "{src} was copied");
    }
}

#[test]
fn every_image_of_the_report_loads_in_a_browser() {
    let chromium = ["chromium", "chromium-browser"].into_iter().find(|c| {
        std::env::var_os("PATH")
            .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(c).is_file()))
    });
    let Some(chromium) = chromium else {
        assert!(
            std::env::var_os("CI").is_none(),
            "headless Chromium is needed to check the report: apt-get install chromium"
        );
        eprintln!("NOT RUN: no chromium on PATH (apt-get install chromium)");
        return;
    };
    let dir = temp("browser");
    let html = report(&dir);
    // A copy of the page that records, once loaded, each image's natural width.
    let probe = "<script>window.addEventListener('load', () => { for (const i of document.images) \
                 { i.setAttribute('data-w', i.naturalWidth); } document.body.setAttribute('data-done', 'yes'); });</script>";
    let page = dir.join("moved/probe.html");
    std::fs::write(&page, html.replace("</body>", &format!("{probe}</body>"))).unwrap();
    let o = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=5000",
            &format!("--user-data-dir={}", dir.join("profile").display()),
            "--dump-dom",
            &format!("file://{}", page.display()),
        ])
        .output()
        .expect("run chromium");
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(
        dom.contains("data-done=\"yes\""),
        "the page did not finish loading:\n{dom}"
    );
    let widths: Vec<u32> = dom
        .split("data-w=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    assert_eq!(widths.len(), 4, "{dom}");
    assert!(
        widths.iter().all(|&w| w > 0),
        "an image did not load: {widths:?}"
    );
}

#[test]
fn grading_runs_the_same_tests_against_each_workspace_into_one_grid() {
    let dir = temp("grading");
    let relief = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_relief"))
            .args(args)
            .current_dir(&dir)
            .env_remove("DISPLAY")
            .output()
            .expect("run relief")
    };
    for ws in ["alice", "bob"] {
        assert!(relief(&["init", ws]).status.success());
    }
    // Bob left his shader broken: his cells fail with his file:line, Alice's pass.
    let frag = dir.join("bob/shaders/surface.frag");
    let text = std::fs::read_to_string(&frag).unwrap();
    std::fs::write(&frag, format!("{text}oops\n")).unwrap();
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let (a, b) = (
        scenes.join("e01_default.rhai"),
        scenes.join("e11_z_scale.rhai"),
    );
    let o = relief(&[
        "test",
        "--root",
        "alice",
        "--root",
        "bob",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--junit",
        "grades.xml",
        "--report",
        "grades",
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.ends_with("2 passed, 2 failed\n"), "{out}");
    assert!(
        out.contains("bob/shaders/surface.frag:"),
        "bob's own file:line: {out}"
    );
    for (ws, failures) in [("alice", "0"), ("bob", "2")] {
        let xml = std::fs::read_to_string(dir.join(format!("grades-{ws}.xml"))).unwrap();
        assert!(
            xml.contains(&format!("tests=\"2\" failures=\"{failures}\"")),
            "{ws}: {xml}"
        );
    }
    let html = std::fs::read_to_string(dir.join("grades/index.html")).unwrap();
    let rows: Vec<&str> = html.split("<tr><th><a href=\"#w").skip(1).collect();
    assert_eq!(rows.len(), 2, "{html}");
    assert!(
        rows[0].starts_with("0\">alice") && rows[0].matches(">pass<").count() == 2,
        "{}",
        rows[0]
    );
    assert!(
        rows[1].starts_with("1\">bob") && rows[1].matches(">FAIL<").count() == 2,
        "{}",
        rows[1]
    );
    assert!(rows[1].contains("bob/shaders/surface.frag:"), "{}", rows[1]);
    // Other verbs take one workspace.
    let o = relief(&["--root", "alice", "--root", "bob", "shot", "-o", "x.png"]);
    assert_eq!(o.status.code(), Some(2));
}
