//! Grading a class: `cargo bench --bench grade`. docs/performance.md.
//!
//! The class is RELIEF_BENCH_WORKSPACES (default 24) workspaces made by `relief init`,
//! three of them broken as students break them: a syntax error in `scripts/surfaces.rhai`,
//! a wrong sign in the saddle's formula, and a fragment shader that compiles for minutes
//! (the hang). Each workspace is graded with the project's scene tests (tests/scenes/).
//!
//! Whole processes, timed from spawn to exit, wall and CPU (theirs and their children's):
//! - in-process: this bench's own binary calling `relief::verbs::test` with no isolation,
//!   over every workspace but the hang (an in-process run never ends on it) — the floor;
//! - `relief test --jobs 1` over the same workspaces, isolated: the overhead is this
//!   against the floor; the two alternate for RELIEF_BENCH_ROUNDS rounds (default 2);
//! - `relief test --jobs 1` and `--jobs 2` over the whole class, the hang included (with
//!   `--timeout`, RELIEF_BENCH_TIMEOUT, default 20 s).
//!
//! Before each run, every workspace's shaders get a new comment line: Mesa's disk shader
//! cache then knows none of them, as it knows no student's, and within a workspace the
//! scripts after the first find the shaders it compiled, as in a real class.
//! Every run's JUnit files are checked: the good workspaces pass every script, the broken
//! ones fail, and the isolated run's verdicts equal the in-process run's.

// Ends as `relief` does (the binary's process policy, one file for both).
#[allow(unsafe_code, dead_code)]
#[path = "../src/process.rs"]
mod process;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn env_or(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The in-process floor: the workspaces graded one after the other in this process.
fn in_process(args: &[String]) -> ! {
    let (junit, rest) = args.split_first().expect("JUNIT ROOT... -- SCRIPTS");
    let split = rest.iter().position(|a| a == "--").expect("--");
    let options = relief::verbs::TestOptions {
        roots: rest[..split].iter().map(PathBuf::from).collect(),
        paths: rest[split + 1..].iter().map(PathBuf::from).collect(),
        junit: Some(PathBuf::from(junit)),
        jobs: 1,
        ..Default::default()
    };
    // Failures are expected (the wrong sign, the syntax error): the verdicts are in JUnit.
    let _ = relief::verbs::test(&options, &mut std::io::sink(), &mut std::io::stderr());
    process::exit_now(0);
}

/// Replaces `from` by `to` in `ws/file`, once; panics if `from` is not there.
fn edit(ws: &Path, file: &str, from: &str, to: &str) {
    let path = ws.join(file);
    let text = std::fs::read_to_string(&path).expect("read");
    assert!(text.contains(from), "{}: no {from:?}", path.display());
    std::fs::write(&path, text.replacen(from, to, 1)).expect("write");
}

/// A fragment shader that Mesa compiles for minutes, at gigabytes: a loop it unrolls into
/// a giant array's stores. The constant is new each run, so that Mesa's disk cache never
/// knows the shader.
fn hang(ws: &Path) {
    let nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    edit(
        ws,
        "shaders/surface.frag",
        "void main()",
        "float big[200000];\nvoid main()",
    );
    let path = ws.join("shaders/surface.frag");
    let text = std::fs::read_to_string(&path).unwrap();
    let end = text.rfind('}').unwrap();
    let fill = format!(
        "    for (int i = 0; i < 200000; i++) big[i] = float(i) * 0.{nonce:09};\n    \
         if (big[int(gl_FragCoord.x)] < -1.0) discard;\n"
    );
    std::fs::write(&path, format!("{}{fill}}}\n", &text[..end])).unwrap();
}

/// Per workspace name: (scripts, failures) from `junit-<name>.xml` in `dir`.
fn verdicts(dir: &Path, names: &[String]) -> Vec<(usize, usize)> {
    names
        .iter()
        .map(|name| {
            let xml = std::fs::read_to_string(dir.join(format!("junit-{name}.xml")))
                .unwrap_or_else(|e| panic!("{}: junit-{name}.xml: {e}", dir.display()));
            (
                xml.matches("<testcase").count(),
                xml.matches("<failure").count(),
            )
        })
        .collect()
}

/// Appends a comment new to this run to each of the workspaces' shader files.
fn stamp(dir: &Path, names: &[String]) {
    static RUN: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let run = RUN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos();
    for name in names {
        let shaders = dir.join(name).join("shaders");
        for entry in std::fs::read_dir(&shaders).expect("shaders/").flatten() {
            let mut text = std::fs::read_to_string(entry.path()).expect("a shader");
            text.push_str(&format!("// grade bench: run {run}, {nonce}, {name}\n"));
            std::fs::write(entry.path(), text).expect("a shader");
        }
    }
}

struct Run {
    label: &'static str,
    seconds: f64,
    cpu: f64,
    scripts: usize,
    verdicts: Vec<(usize, usize)>,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--in-process") {
        in_process(&args[1..]);
    }
    let count = env_or("RELIEF_BENCH_WORKSPACES", 24).max(4);
    let timeout = env_or("RELIEF_BENCH_TIMEOUT", 20);
    let rounds = env_or("RELIEF_BENCH_ROUNDS", 2).max(1);
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let relief = env!("CARGO_BIN_EXE_relief");
    let dir = std::env::temp_dir().join(format!("relief-bench-grade-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let names: Vec<String> = (1..=count).map(|i| format!("ws{i:02}")).collect();
    for name in &names {
        let ok = Command::new(relief)
            .args(["init", name])
            .current_dir(&dir)
            .output()
            .expect("relief init")
            .status
            .success();
        assert!(ok, "relief init {name} failed");
    }
    // The broken ones, spread through the class.
    let (syntax, sign, hung) = (&names[1], &names[count / 2], &names[count - 1]);
    edit(
        &dir.join(syntax),
        "scripts/surfaces.rhai",
        "fn saddle(x, y) { 0.5 * (x * x - y * y) }",
        "fn saddle(x, y) { 0.5 * (x * x - y * y }",
    );
    edit(
        &dir.join(sign),
        "scripts/surfaces.rhai",
        "0.5 * (x * x - y * y)",
        "0.5 * (x * x + y * y)",
    );
    hang(&dir.join(hung));
    let scenes = repo.join("tests/scenes").to_string_lossy().into_owned();
    let scripts = std::fs::read_dir(repo.join("tests/scenes"))
        .expect("tests/scenes")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "rhai"))
        })
        .count();
    let tame: Vec<String> = names.iter().filter(|n| *n != hung).cloned().collect();

    let me = std::env::current_exe().expect("own path");
    let time = |label: &'static str, mut cmd: Command, out: &str, roots: &[String]| -> Run {
        let out = dir.join(out);
        let _ = std::fs::remove_dir_all(&out);
        std::fs::create_dir_all(&out).expect("out dir");
        stamp(&dir, &names);
        cmd.current_dir(&dir)
            .env_remove("RELIEF_HEADLESS")
            .stdout(std::process::Stdio::null());
        let cpu = children_cpu();
        let t = Instant::now();
        let status = cmd.status().expect("spawn");
        let seconds = t.elapsed().as_secs_f64();
        let cpu = children_cpu() - cpu;
        assert!(status.code().is_some(), "{label}: killed ({status})");
        eprintln!("grade bench: {label}: {seconds:.1} s, {cpu:.1} s of CPU");
        Run {
            label,
            seconds,
            cpu,
            scripts: roots.len() * scripts,
            verdicts: verdicts(&out, roots),
        }
    };
    let isolated = |jobs: &str, out: &str, roots: &[String]| -> Command {
        let mut cmd = Command::new(relief);
        cmd.arg("test")
            .args(["--jobs", jobs, "--timeout", &timeout.to_string()])
            .args(["--junit", &format!("{out}/junit.xml")]);
        for r in roots {
            cmd.args(["--root", r]);
        }
        cmd.arg(&scenes);
        cmd
    };
    let floor = || {
        let mut floor = Command::new(&me);
        floor.arg("--in-process").arg("floor/junit.xml");
        floor.args(&tame).arg("--").arg(&scenes);
        floor
    };

    // The floor and isolation alternate, the order swapped each round, so that a busy
    // moment or a warmer page cache favours neither.
    let (mut floors, mut tames) = (Vec::new(), Vec::new());
    for round in 0..rounds {
        for k in 0..2 {
            if (round + k) % 2 == 0 {
                floors.push(time("in-process, no hang", floor(), "floor", &tame));
            } else {
                let cmd = isolated("1", "tame1", &tame);
                tames.push(time("isolated --jobs 1, no hang", cmd, "tame1", &tame));
            }
        }
    }
    let class1 = time(
        "isolated --jobs 1, the class",
        isolated("1", "class1", &names),
        "class1",
        &names,
    );
    let class2 = time(
        "isolated --jobs 2, the class",
        isolated("2", "class2", &names),
        "class2",
        &names,
    );

    // The verdicts: the good pass all, the broken fail, isolation changes none of them.
    for run in floors.iter().chain(&tames) {
        assert_eq!(
            run.verdicts, floors[0].verdicts,
            "{}: a verdict changed",
            run.label
        );
    }
    assert_eq!(
        class1.verdicts, class2.verdicts,
        "--jobs 2 changed a verdict"
    );
    for (i, name) in names.iter().enumerate() {
        let (n, failed) = class1.verdicts[i];
        assert_eq!(n, scripts, "{name}: {n} scripts reported");
        let broken = [syntax, sign, hung].contains(&name);
        assert_eq!(failed > 0, broken, "{name}: {failed} of {n} failed");
    }
    let _ = std::fs::remove_dir_all(&dir);

    println!(
        "grading {count} workspaces × {scripts} scene tests (3 broken: a syntax error, a wrong \
         sign, a hang at --timeout {timeout}), whole processes; the floor and isolation over \
         the {} without the hang, {rounds} alternated rounds, medians:",
        tame.len()
    );
    let (floor, tame1) = (median(&floors), median(&tames));
    for r in [&floor, &tame1, &class1, &class2] {
        println!(
            "  {:<30} {:>3} workspaces {:>7.1} s wall {:>7.1} s CPU {:>6.2} scripts/s",
            r.label,
            r.verdicts.len(),
            r.seconds,
            r.cpu,
            r.scripts as f64 / r.seconds
        );
    }
    println!(
        "  isolation / in-process: wall {:.3} (rounds: {}), CPU {:.3}",
        tame1.seconds / floor.seconds,
        floors
            .iter()
            .zip(&tames)
            .map(|(f, t)| format!("{:.3}", t.seconds / f.seconds))
            .collect::<Vec<_>>()
            .join(", "),
        tame1.cpu / floor.cpu
    );
    println!(
        "  --jobs 2 / --jobs 1, the class: wall {:.3}",
        class2.seconds / class1.seconds
    );
    println!(
        "  the class's total: {:.1} s at --jobs 1, {:.1} s at --jobs 2",
        class1.seconds, class2.seconds
    );
}

/// The run of median wall time (its CPU time alongside).
fn median(runs: &[Run]) -> Run {
    let mut order: Vec<&Run> = runs.iter().collect();
    order.sort_by(|a, b| a.seconds.total_cmp(&b.seconds));
    let m = order[order.len() / 2];
    Run {
        label: m.label,
        seconds: m.seconds,
        cpu: m.cpu,
        scripts: m.scripts,
        verdicts: m.verdicts.clone(),
    }
}

/// CPU seconds (user + system) of this process's waited-for children and theirs, from
/// /proc/self/stat (Linux; 0 elsewhere).
fn children_cpu() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the command's closing parenthesis; cutime and cstime are the 16th and
    // 17th of the line, in clock ticks (100 a second on Linux).
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<f64> = rest
        .split_whitespace()
        .map(|f| f.parse().unwrap_or(0.0))
        .collect();
    (fields.get(13).unwrap_or(&0.0) + fields.get(14).unwrap_or(&0.0)) / 100.0
}
