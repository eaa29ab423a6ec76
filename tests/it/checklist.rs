//! The live checklist (F2, src/checklist/) on its worker thread: it grades the workspace's
//! checks per requirement as `relief test --grades` does, runs again on request with the
//! files as they are then, keeps only the newest request's results, and says so when a
//! workspace has no checks. Three of the lab's checks keep the runs short: E1 (the starter
//! cuts it), E10 and E11 (relief's own, passed by the starter).

use crate::common;

use relief::checklist::{Checklist, Results, State};
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn fresh(name: &str) -> PathBuf {
    common::fresh("checklist", name)
}

/// A starter with three of the lab's checks and their goldens.
fn starter(name: &str) -> PathBuf {
    let dir = fresh(name);
    crate::common::init_starter(&dir);
    for entry in std::fs::read_dir(dir.join("checks")).unwrap() {
        let path = entry.unwrap().path();
        let keep = ["e01.rhai", "e10.rhai", "e11.rhai"];
        if path.is_file() && !keep.iter().any(|k| path.ends_with(k)) {
            std::fs::remove_file(path).unwrap();
        }
    }
    dir
}

/// Starts the worker; the receiver gets a message per update, as the window's event loop.
fn start(root: &Path) -> (Checklist, mpsc::Receiver<()>) {
    let (tx, rx) = mpsc::channel();
    let list = Checklist::start(root, move || {
        let _ = tx.send(());
    });
    (list, rx)
}

/// Polls until `done` holds of the state (a minute at most).
fn until(list: &mut Checklist, rx: &mpsc::Receiver<()>, done: impl Fn(&State) -> bool) {
    let started = Instant::now();
    while !done(&list.state) {
        let left = Duration::from_secs(120).saturating_sub(started.elapsed());
        assert!(!left.is_zero(), "no result in 120 s: {:?}", list.state);
        let _ = rx.recv_timeout(left);
        list.poll();
    }
}

fn finished(runs: u32) -> impl Fn(&State) -> bool {
    move |s: &State| s.runs >= runs && s.running.is_none()
}

fn marks(r: &Results) -> Vec<(String, bool, f64)> {
    r.items
        .iter()
        .map(|i| (i.id.clone(), i.passed, i.points))
        .collect()
}

#[test]
fn grades_the_workspace_per_requirement_and_follows_its_files() {
    let dir = starter("follows");
    let (mut list, rx) = start(&dir);
    list.request(false);
    until(&mut list, &rx, finished(1));
    let r = list.state.results.clone().expect("results");
    assert_eq!(
        marks(&r),
        vec![
            ("E1".into(), false, 10.0),
            ("E10".into(), true, 5.0),
            ("E11".into(), true, 5.0)
        ]
    );
    assert_eq!((r.earned, r.max), (10.0, 20.0));
    let e1 = r.items[0].failures.join("\n");
    assert!(e1.contains("e01.rhai") && e1.contains("E1"), "{e1}");
    // Named in the workspace, and nothing of the worker's temporary folder.
    let root = dir.display().to_string();
    assert!(
        !e1.contains(&root) && !e1.contains("relief-checklist-"),
        "{e1}"
    );
    assert!(r.unlisted.is_empty());

    // The student writes E1 (the reference's tessellation control stage): the next run
    // sees it.
    let reference = fresh("follows-reference");
    Workspace::init(&reference).unwrap();
    let tesc = Path::new("shaders/surface.tesc");
    std::fs::copy(reference.join(tesc), dir.join(tesc)).unwrap();
    list.request(false);
    until(&mut list, &rx, finished(2));
    let r = list.state.results.clone().expect("results");
    assert!(r.items.iter().all(|i| i.passed), "{:?}", r.items);
    assert_eq!(r.earned, 20.0);
}

#[test]
fn only_the_newest_request_is_shown() {
    let dir = starter("newest");
    let (mut list, rx) = start(&dir);
    list.request(false);
    until(&mut list, &rx, |s| {
        s.running.is_some_and(|(done, _)| done >= 1)
    });
    // Superseded after it ran e01: e01 no longer loads, and only the run that saw that is
    // shown (the first run's E1 item would be there).
    std::fs::write(
        dir.join("checks/e01.rhai"),
        "requirement(\"E1\", \"x\", 10);\nlet = ;\n",
    )
    .unwrap();
    list.request(false);
    until(&mut list, &rx, finished(1));
    assert_eq!(list.state.runs, 1, "the superseded run is not shown");
    let r = list.state.results.clone().unwrap();
    assert!(r.items.iter().all(|i| i.id != "E1"), "{r:?}");
    let e01 = r.unlisted.iter().find(|(f, _)| f.ends_with("e01.rhai"));
    assert!(e01.is_some_and(|(_, why)| !why.is_empty()), "{r:?}");
}

#[test]
fn a_workspace_without_checks_says_how_to_get_them() {
    let dir = fresh("none");
    Workspace::init(&dir).unwrap();
    std::fs::remove_dir_all(dir.join("checks")).ok();
    let (mut list, rx) = start(&dir);
    list.request(false);
    until(&mut list, &rx, |s| s.note.is_some());
    let note = list.state.note.clone().unwrap();
    assert!(note.contains("relief init --lab tp6"), "{note}");
    assert!(note.contains("checks"), "{note}");
    assert!(list.state.results.is_none());
}

/// A run switches between the texts of its requirements (src/lab/splice.rs), and after a
/// save the checklist meets again every text the save did not change: a program whose text
/// comes back is the one kept from before, not compiled again, and it draws what it drew.
#[test]
fn a_text_that_comes_back_is_not_compiled_again() {
    use relief::build::Refresh;
    use std::collections::BTreeMap;
    use std::sync::Arc;
    let mut o = common::offscreen();
    o.builder.keep_programs(8);
    let mut ws = Workspace::open(env!("CARGO_MANIFEST_DIR")).unwrap();
    ws.load_scripts().unwrap();
    let frag = include_str!("../../shaders/surface.frag");
    let with = |to: &str| {
        let mut texts = BTreeMap::new();
        texts.insert(
            "surface.frag".to_string(),
            frag.replace("out vec4 fragColor;", &format!("out vec4 fragColor;\n{to}")),
        );
        ws.clone().with_overrides(Some(Arc::new(texts)))
    };
    let s = common::scene(300, 200, "f f", &[]);
    let before = common::color(&o, &s);
    let linked = |o: &mut relief::capture::Offscreen, loader: &Workspace| match o
        .builder
        .refresh(&o.headless.gpu, &mut o.renderer, loader, false)
        .unwrap()
    {
        Refresh::Rebuilt { linked, .. } => linked,
        other => panic!("{other:?}"),
    };
    let b = with("const float B = 1.0;");
    let first = linked(&mut o, &b);
    assert!(
        first >= 2,
        "the colour and numeric surfaces include surface.frag: {first}"
    );
    assert_eq!(linked(&mut o, &ws), 0, "the first text came back");
    assert_eq!(common::color(&o, &s), before, "and draws as before");
    assert_eq!(linked(&mut o, &b), 0, "so did the second");
    assert_eq!(
        linked(&mut o, &with("const float C = 2.0;")),
        first,
        "a new text is compiled"
    );
}
