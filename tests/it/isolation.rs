//! Grading untrusted workspaces (src/testrun/isolate/): with several `--root`s each
//! workspace runs in child processes, and a workspace that hangs, eats memory, crashes or
//! cannot be opened fails alone, one line per script, while the others' JUnit and grades
//! are exactly those of a run without it.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn checks() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("labs/tp6/checks")
}

/// Three of the lab's checks: two asserts-only, one with screenshots.
fn scripts() -> Vec<String> {
    ["e01.rhai", "e02.rhai", "e05.rhai"]
        .iter()
        .map(|s| checks().join(s).to_string_lossy().into_owned())
        .collect()
}

/// A class folder with a workspace per name, each from `relief init`.
fn class(group: &str, names: &[&str]) -> PathBuf {
    let dir = common::fresh("isolation", group);
    std::fs::create_dir_all(&dir).unwrap();
    for name in names {
        let o = relief(&dir, &["init", name]);
        assert!(o.status.success(), "{}", text(&o));
    }
    dir
}

/// Makes `ws`'s fragment shader compile for minutes and grow to gigabytes: Mesa unrolls
/// the loop into a giant array's stores.
fn hang(ws: &Path) {
    slow(ws, "surface.frag", Slow::Array);
}

/// Two shapes of shader that Mesa takes minutes and gigabytes to compile.
#[derive(Clone, Copy, Debug)]
enum Slow {
    /// A loop filling a 200000-float array, unrolled into as many stores.
    Array,
    /// 22 functions each calling the one before twice: 2^21 calls once inlined.
    Calls,
}

/// Appends a `shape` of slow code to `file`'s main. The constant is new each run, so that
/// Mesa's disk cache never knows the shader.
fn slow(ws: &Path, file: &str, shape: Slow) {
    let path = ws.join("shaders").join(file);
    let source = std::fs::read_to_string(&path).unwrap();
    let nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    // A use of the slow value that changes nothing drawn, in a form each stage allows.
    let (coord, effect) = if file.ends_with(".frag") {
        ("gl_FragCoord.x", "discard")
    } else {
        ("gl_TessCoord.x * 100.0", "gl_Position.z += 1.0")
    };
    let (decls, body) = match shape {
        Slow::Array => (
            "float big[200000];\n".to_string(),
            format!("    for (int i = 0; i < 200000; i++) big[i] = float(i) * 0.{nonce:09};\n    if (big[int({coord})] < -1.0) {effect};\n"),
        ),
        Slow::Calls => {
            let mut decls = format!("float f0(float x) {{ return sin(x * 0.{nonce:09}); }}\n");
            for i in 1..22 {
                decls.push_str(&format!(
                    "float f{i}(float x) {{ return f{p}(x) + f{p}(x * 1.5); }}\n",
                    p = i - 1
                ));
            }
            (decls, format!("    if (f21({coord}) < -1e9) {effect};\n"))
        }
    };
    let source = source.replacen("void main()", &format!("{decls}void main()"), 1);
    let end = source.rfind('}').unwrap();
    std::fs::write(&path, format!("{}{body}}}\n", &source[..end])).unwrap();
}

fn command(dir: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_relief"));
    cmd.args(args)
        .current_dir(dir)
        .env_remove("RELIEF_HEADLESS");
    cmd
}

fn relief(dir: &Path, args: &[&str]) -> Output {
    command(dir, args).output().expect("run relief")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// `relief test` over `roots`, with `extra` options, writing junit.xml and g.csv.
fn grade(dir: &Path, roots: &[&str], extra: &[&str]) -> Output {
    let mut args = vec!["test", "--junit", "junit.xml", "--grades", "g.csv"];
    for root in roots {
        args.extend(["--root", root]);
    }
    args.extend(extra);
    let scripts = scripts();
    args.extend(scripts.iter().map(String::as_str));
    relief(dir, &args)
}

/// A workspace's JUnit file without its timings, which differ from run to run.
fn junit(dir: &Path, name: &str) -> String {
    let xml = std::fs::read_to_string(dir.join(format!("junit-{name}.xml"))).unwrap();
    let timing = regex::Regex::new(r#" time="[0-9.]+""#).unwrap();
    timing.replace_all(&xml, "").into_owned()
}

fn grades_row(dir: &Path, name: &str) -> String {
    let csv = std::fs::read_to_string(dir.join("g.csv")).unwrap();
    let row = csv.lines().find(|l| l.starts_with(&format!("{name},")));
    row.unwrap_or_else(|| panic!("no row for {name}: {csv}"))
        .to_string()
}

#[test]
fn a_hung_or_missing_workspace_fails_alone() {
    let dir = class("hung", &["alice", "bob", "carol"]);
    hang(&dir.join("bob"));
    let started = Instant::now();
    let o = grade(
        &dir,
        &["alice", "bob", "nobody", "carol"],
        &["--timeout", "4"],
    );
    let took = started.elapsed();
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    let [e01, e02, e05] = scripts().try_into().unwrap();
    // bob: the first two scripts time out, each named where it was; then the workspace is
    // at fault, and the third does not run.
    let bob = format!(
        "workspace bob\nFAIL {e01}\n     timed out after 4 s in {e01} while playing the timeline\nFAIL {e02}\n     timed out after 4 s in {e02} while playing the timeline\nFAIL {e05}\n     not run: the workspace's first two scripts stopped their child processes (timed out after 4 s in {e02} while playing the timeline)\n"
    );
    assert!(out.contains(&bob), "{out}");
    // A workspace that cannot be opened fails each script with the reason.
    let nobody = format!("workspace nobody\nFAIL {e01}\n     nobody: not a directory (give --root an existing folder)\nFAIL {e02}\n");
    assert!(out.contains(&nobody), "{out}");
    assert!(out.contains("points bob: 0 of 30\n"), "{out}");
    assert!(out.contains("6 passed, 6 failed"), "{out}");
    // Two time limits for bob, not one per script; the rest takes seconds.
    assert!(took < Duration::from_secs(60), "{took:?}");
    // The others, as in a run without bob and nobody.
    let (alice, carol) = (junit(&dir, "alice"), junit(&dir, "carol"));
    let rows = (grades_row(&dir, "alice"), grades_row(&dir, "carol"));
    assert_eq!(rows.0, "alice,10,5,15,30");
    let o = grade(&dir, &["alice", "carol"], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(junit(&dir, "alice"), alice);
    assert_eq!(junit(&dir, "carol"), carol);
    assert_eq!((grades_row(&dir, "alice"), grades_row(&dir, "carol")), rows);
    // Each timed-out script ran its 4 s and was stopped within the supervisor's tick.
    let bob = std::fs::read_to_string(dir.join("junit-bob.xml")).unwrap();
    let times = regex::Regex::new(r#"<testcase [^>]* time="([0-9.]+)""#).unwrap();
    let times: Vec<f64> = times
        .captures_iter(&bob)
        .map(|c| c[1].parse().unwrap())
        .collect();
    assert_eq!(times.len(), 3, "{bob}");
    for t in &times[..2] {
        assert!((4.0..6.0).contains(t), "{bob}");
    }
}

#[test]
fn a_workspace_over_the_memory_limit_is_killed() {
    let dir = class("memory", &["bob", "carol"]);
    hang(&dir.join("bob"));
    // Twice what carol's child peaks at (three checks, one with screenshots), and soon
    // reached by bob's compile, which grows for minutes.
    let o = grade(&dir, &["bob", "carol"], &["--memory", "350"]);
    let out = text(&o);
    let e01 = &scripts()[0];
    assert!(
        out.contains(&format!(
            "FAIL {e01}\n     killed: over the 350 MB memory limit in {e01} while playing the timeline\n"
        )),
        "{out}"
    );
    assert!(out.contains("points carol: 30 of 30"), "{out}");
}

/// The pids of the children grading `ws` of the class in `dir` (tests run side by side,
/// and other classes have a `bob` too: a child runs in its class's folder).
#[cfg(target_os = "linux")]
fn children_of(dir: &Path, ws: &str) -> Vec<String> {
    let dir = dir.canonicalize().unwrap();
    let mut pids = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let cmdline = std::fs::read(entry.path().join("cmdline")).unwrap_or_default();
        let args: Vec<&[u8]> = cmdline.split(|b| *b == 0).collect();
        let child = args.contains(&b"--child".as_slice());
        let here = std::fs::read_link(entry.path().join("cwd")).is_ok_and(|cwd| cwd == dir);
        if child && here && args.contains(&ws.as_bytes()) {
            pids.push(entry.file_name().to_string_lossy().into_owned());
        }
    }
    pids
}

#[cfg(target_os = "linux")]
#[test]
fn a_crashed_child_is_named_by_its_signal() {
    let dir = class("crash", &["bob", "carol"]);
    hang(&dir.join("bob"));
    let mut args = vec!["test", "--root", "bob", "--root", "carol"];
    let scripts = scripts();
    args.push(&scripts[0]);
    let run = command(&dir, &args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // bob's child compiles for minutes: crash it as a driver would.
    let deadline = Instant::now() + Duration::from_secs(60);
    let pid = loop {
        if let Some(pid) = children_of(&dir, "bob").pop() {
            break pid;
        }
        assert!(Instant::now() < deadline, "no child for bob");
        std::thread::sleep(Duration::from_millis(50));
    };
    // Twice: Rust's own SIGSEGV handler (stack-overflow detection) takes the first, puts
    // the default action back and returns; a real fault would fault again at once, a signal
    // sent from outside does not.
    for _ in 0..2 {
        std::thread::sleep(Duration::from_millis(300));
        let _ = Command::new("kill").args(["-SEGV", &pid]).status();
    }
    let o = run.wait_with_output().unwrap();
    let out = text(&o);
    let e01 = &scripts[0];
    // Where the child was when the signal came depends on the machine's speed: still
    // compiling the shaders, or already in the first draw, where the big compile happens.
    let crashed = format!("FAIL {e01}\n     crashed: signal 11 (SIGSEGV) in {e01} while ");
    let at = out.find(&crashed).unwrap_or_else(|| panic!("{out}"));
    let doing = out[at + crashed.len()..].lines().next().unwrap();
    assert!(
        ["compiling the shaders", "playing the timeline"].contains(&doing),
        "{doing:?} in {out}"
    );
    assert!(out.contains("points carol: 10 of 10"), "{out}");
}

#[test]
fn slow_shaders_of_each_shape_and_stage_stop_at_the_time_limit() {
    let cases = [
        ("array-frag", "surface.frag", Slow::Array),
        ("calls-frag", "surface.frag", Slow::Calls),
        ("array-tese", "surface.tese", Slow::Array),
        ("calls-tese", "surface.tese", Slow::Calls),
    ];
    let names: Vec<&str> = cases.iter().map(|c| c.0).collect();
    let dir = class("slow", &names);
    for (name, file, shape) in cases {
        slow(&dir.join(name), file, shape);
    }
    let e01 = scripts()[0].clone();
    // The time limit is under test here (the memory limit is the test above's): the chain of
    // calls takes Mesa's inliner past the default 2048 MB within 3 s on an idle machine, so
    // the limit is raised out of its way (two children at a time, on a 24 GB machine).
    let mut args = vec!["test", "--timeout", "3", "--memory", "6144", "--jobs", "2"];
    for name in &names {
        args.extend(["--root", name]);
    }
    args.push(&e01);
    let started = Instant::now();
    let o = relief(&dir, &args);
    let took = started.elapsed();
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    for name in &names {
        let expected = format!("workspace {name}\nFAIL {e01}\n     timed out after 3 s in {e01} ");
        assert!(out.contains(&expected), "{name}: {out}");
    }
    assert!(out.contains("0 passed, 4 failed"), "{out}");
    // Four limits of 3 s, two at a time, and the start-up of each child.
    assert!(took < Duration::from_secs(40), "{took:?}");
    #[cfg(target_os = "linux")]
    for name in &names {
        assert_eq!(
            children_of(&dir, name),
            Vec::<String>::new(),
            "{name}'s child lives on"
        );
    }
}
