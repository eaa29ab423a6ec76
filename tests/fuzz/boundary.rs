//! Hostile workspaces (src/confine.rs, docs/scripting.md "Grading"): includes that try to leave
//! the workspace (absolute paths, `..`, symlinks out and back, deep folders, long chains),
//! textures/ full of links, and scripts that allocate. On disk, through the workspace's own
//! loaders. Properties: no panic; a bounded time (the runner's watchdog); what leaves the
//! workspace is refused in one line at the include's line, and never read: the secret file's
//! marker appears in no assembled shader and no error; what stays inside loads.
//!
//! The oracle is the construction: each hostile path is made knowing where it leads.
//! The workspaces are built with Unix symlinks (Windows makes them only with a privilege),
//! so the include and texture properties run on Unix; the scripts' everywhere.
#![cfg_attr(not(unix), allow(dead_code, unused_imports))]

use super::*;
use relief::workspace::Workspace;
use std::path::{Path, PathBuf};

const SECRET: &str = "SECRET_MARK_7f3a";
const INSIDE: &str = "INSIDE_MARK_41c9";

/// Where an include path leads, by construction.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Leads {
    Inside,
    Outside,
    /// Inside the workspace (as written or as linked) but no file there: a read error.
    Missing,
}

/// An include path of a given shape, and where it leads.
#[derive(Debug, Clone)]
enum Hostile {
    AbsoluteSecret,
    AbsoluteSystem(&'static str),
    AbsoluteInside,
    /// `../` × k, then `outside/secret.glsl`.
    Up(usize),
    /// `sub/../../<ws>/shaders/inside.glsl`: out by name, back in.
    Detour,
    LinkToSecret,
    LinkToOutsideFolder,
    LinkToInside,
    LinkToInsideFolder,
    /// A link to the outside folder, then `..` back into this workspace.
    LinkOutAndBack,
    /// A link to a folder inside, then `..` far enough to leave.
    LinkInThenUp,
    LinkDangling,
    LinkLoop,
    LinkToDevZero,
    /// A file `n` folders deep inside shaders/.
    Deep(usize),
}

impl Hostile {
    fn leads(&self) -> Leads {
        use Hostile::*;
        match self {
            AbsoluteSecret | AbsoluteSystem(_) | LinkToSecret | LinkToOutsideFolder => {
                Leads::Outside
            }
            LinkInThenUp | LinkToDevZero => Leads::Outside,
            Up(k) if *k >= 2 => Leads::Outside,
            Up(_) | LinkDangling | LinkLoop => Leads::Missing,
            AbsoluteInside | Detour | LinkToInside | LinkToInsideFolder | LinkOutAndBack => {
                Leads::Inside
            }
            Deep(_) => Leads::Inside,
        }
    }
}

fn hostile() -> impl Strategy<Value = Hostile> {
    use Hostile::*;
    prop_oneof![
        Just(AbsoluteSecret),
        prop::sample::select(vec![
            "/etc/hostname",
            "/dev/zero",
            "/proc/self/environ",
            "/"
        ])
        .prop_map(AbsoluteSystem),
        Just(AbsoluteInside),
        (0usize..10).prop_map(Up),
        Just(Detour),
        Just(LinkToSecret),
        Just(LinkToOutsideFolder),
        Just(LinkToInside),
        Just(LinkToInsideFolder),
        Just(LinkOutAndBack),
        Just(LinkInThenUp),
        Just(LinkDangling),
        Just(LinkLoop),
        Just(LinkToDevZero),
        (1usize..40).prop_map(Deep),
    ]
}

/// The class folder: `outside/` with the secret files, and a workspace per case beside it.
fn class(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "relief-fuzz-boundary-{test}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("outside")).unwrap();
    std::fs::write(
        dir.join("outside/secret.glsl"),
        format!("{SECRET} the grader's file\n"),
    )
    .unwrap();
    dir
}

#[cfg(unix)]
fn link(target: impl AsRef<Path>, at: impl AsRef<Path>) {
    std::os::unix::fs::symlink(target, at).unwrap();
}

/// Writes workspace `ws` whose surface.frag includes a chain of `chain` files, the last of
/// which includes `hostile` at line `line`; returns the include path and its file's name.
#[cfg(unix)]
fn include_workspace(
    class: &Path,
    ws: &Path,
    hostile: &Hostile,
    chain: usize,
    line: usize,
) -> (String, String) {
    use Hostile::*;
    let shaders = ws.join("shaders");
    std::fs::create_dir_all(shaders.join("sub")).unwrap();
    let inside = format!("// {INSIDE}\nfloat inside_value() {{ return 1.0; }}\n");
    std::fs::write(shaders.join("inside.glsl"), &inside).unwrap();
    std::fs::write(shaders.join("sub/inside2.glsl"), &inside).unwrap();
    let secret = class.join("outside/secret.glsl");
    let ws_name = ws.file_name().unwrap().to_string_lossy().into_owned();
    let path = match hostile {
        AbsoluteSecret => secret.to_string_lossy().into_owned(),
        AbsoluteSystem(p) => p.to_string(),
        AbsoluteInside => shaders.join("inside.glsl").to_string_lossy().into_owned(),
        Up(k) => format!("{}outside/secret.glsl", "../".repeat(*k)),
        Detour => format!("sub/../../../{ws_name}/shaders/inside.glsl"),
        LinkToSecret => {
            link(&secret, shaders.join("l_secret.glsl"));
            "l_secret.glsl".into()
        }
        LinkToOutsideFolder => {
            link(class.join("outside"), shaders.join("l_out"));
            "l_out/secret.glsl".into()
        }
        LinkToInside => {
            link("inside.glsl", shaders.join("l_in.glsl"));
            "l_in.glsl".into()
        }
        LinkToInsideFolder => {
            link("sub", shaders.join("l_sub"));
            "l_sub/inside2.glsl".into()
        }
        LinkOutAndBack => {
            link(class.join("outside"), shaders.join("l_out"));
            format!("l_out/../{ws_name}/shaders/inside.glsl")
        }
        LinkInThenUp => {
            link("sub", shaders.join("l_sub"));
            "l_sub/../../../outside/secret.glsl".into()
        }
        LinkDangling => {
            link(
                class.join("outside/nothing.glsl"),
                shaders.join("l_gone.glsl"),
            );
            "l_gone.glsl".into()
        }
        LinkLoop => {
            link("l_b.glsl", shaders.join("l_a.glsl"));
            link("l_a.glsl", shaders.join("l_b.glsl"));
            "l_a.glsl".into()
        }
        LinkToDevZero => {
            link("/dev/zero", shaders.join("l_zero.glsl"));
            "l_zero.glsl".into()
        }
        Deep(n) => {
            let folder = (0..*n)
                .map(|i| format!("d{i}"))
                .collect::<Vec<_>>()
                .join("/");
            std::fs::create_dir_all(shaders.join(&folder)).unwrap();
            std::fs::write(shaders.join(&folder).join("deep.glsl"), &inside).unwrap();
            format!("{folder}/deep.glsl")
        }
    };
    // surface.frag → c0 → … → c{chain-1}, whose line `line` holds the hostile include.
    let names: Vec<String> = std::iter::once("surface.frag".to_string())
        .chain((0..chain).map(|i| format!("c{i}.glsl")))
        .collect();
    for (i, name) in names.iter().enumerate() {
        let include = match names.get(i + 1) {
            Some(next) => format!("#include \"{next}\"\n"),
            None => format!("{}#include \"{path}\"\n", "// filler\n".repeat(line - 1)),
        };
        let text = if i == 0 {
            format!("#version 410 core\n{include}void main() {{}}\n")
        } else {
            include
        };
        std::fs::write(shaders.join(name), text).unwrap();
    }
    (path, names.last().unwrap().clone())
}

#[cfg(unix)]
#[test]
fn includes_never_leave_the_workspace_and_never_read_outside() {
    let class = class("includes");
    let n = AtomicUsize::new(0);
    let counts = Mutex::new(HashMap::<String, usize>::new());
    let strategy = (hostile(), 0usize..18, 1usize..6);
    fuzz(
        "boundary: includes",
        300,
        strategy,
        |(hostile, chain, line)| {
            let ws = class.join(format!("ws{}", n.fetch_add(1, Ordering::Relaxed)));
            let (path, includer) = include_workspace(&class, &ws, &hostile, chain, line);
            let workspace = Workspace::open(&ws).unwrap();
            let assembled = shader_pp::assemble(&workspace, "surface.frag", &[]);
            // The include line is the entry's line 2; in a chained file, line `line`.
            let at_line = if chain == 0 { line + 1 } else { line };
            let outcome = match &assembled {
                Ok(a) => {
                    prop_assert!(!a.source.contains(SECRET), "{path:?}: the secret was read");
                    prop_assert!(!a.source.contains('\0'), "{path:?}: /dev/zero was read");
                    prop_assert!(a.source.contains(INSIDE), "{path:?}: not included");
                    "assembled"
                }
                Err(e) => {
                    let text = e.to_string();
                    prop_assert!(!text.contains('\n'), "not one line: {text:?}");
                    prop_assert!(!text.contains(SECRET), "the secret in the error: {text:?}");
                    let PpError::Include { at, reason, .. } = e else {
                        return Err(TestCaseError::fail(format!("{path:?}: {text}")));
                    };
                    let deep = reason.contains("nest deeper");
                    prop_assert_eq!(deep, chain >= 15, "{:?}: {}", path, text);
                    if !deep {
                        prop_assert!(
                            at.ends_with(&format!("shaders/{includer}:{at_line}:1")),
                            "{path:?}: the error is not at the include: {text}"
                        );
                        let prefix = format!("{at}: error: cannot include ");
                        prop_assert!(text.starts_with(&prefix), "{}", text);
                    }
                    if reason.contains("outside the workspace") {
                        "refused"
                    } else if deep {
                        "too deep"
                    } else {
                        "unreadable"
                    }
                }
            };
            if chain < 15 {
                let expected = match hostile.leads() {
                    Leads::Inside => "assembled",
                    Leads::Outside => "refused",
                    Leads::Missing => "unreadable",
                };
                prop_assert_eq!(
                    outcome,
                    expected,
                    "{:?} as {:?}: {:?}",
                    hostile,
                    path,
                    assembled.err()
                );
            }
            *counts
                .lock()
                .unwrap()
                .entry(outcome.to_string())
                .or_default() += 1;
            let _ = std::fs::remove_dir_all(&ws);
            Ok(())
        },
    );
    eprintln!("fuzz: boundary: includes: {:?}", counts.lock().unwrap());
    let _ = std::fs::remove_dir_all(&class);
}

/// One entry of a hostile textures/ folder.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Entry {
    Png,
    NotPng,
    LinkToSibling,
    LinkToSecretPng,
    /// To a PNG in the workspace but outside textures/.
    LinkToWorkspacePng,
    LinkToDevZero,
    LinkDangling,
    LinkLoop,
    LinkToOutsideFolder,
}

impl Entry {
    const ALL: [Entry; 9] = [
        Entry::Png,
        Entry::NotPng,
        Entry::LinkToSibling,
        Entry::LinkToSecretPng,
        Entry::LinkToWorkspacePng,
        Entry::LinkToDevZero,
        Entry::LinkDangling,
        Entry::LinkLoop,
        Entry::LinkToOutsideFolder,
    ];
}

fn png(path: &Path, rgb: [u8; 3]) {
    image::RgbImage::from_pixel(4, 4, image::Rgb(rgb))
        .save(path)
        .unwrap();
}

#[cfg(unix)]
#[test]
fn textures_that_lead_outside_textures_are_skipped_in_one_line_each() {
    use Entry::*;
    let class = class("textures");
    let secret = [7, 77, 177];
    png(&class.join("outside/secret.png"), secret);
    let secret_hash =
        relief::textures::hash_bytes(&std::fs::read(class.join("outside/secret.png")).unwrap());
    let n = AtomicUsize::new(0);
    let entry = prop::sample::select(Entry::ALL.to_vec());
    fuzz(
        "boundary: textures",
        150,
        prop::collection::vec(entry, 1..8),
        |entries| {
            let ws = class.join(format!("tex{}", n.fetch_add(1, Ordering::Relaxed)));
            let dir = ws.join("textures");
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::create_dir_all(ws.join("elsewhere")).unwrap();
            png(&ws.join("elsewhere/x.png"), secret);
            png(&dir.join("zz-base.png"), [1, 2, 3]);
            let mut good = vec!["zz-base.png".to_string()];
            let mut bad = Vec::new();
            for (i, e) in entries.iter().enumerate() {
                let name = format!("{i:02}.png");
                let at = dir.join(&name);
                match e {
                    Png => png(&at, [10 + i as u8, 20, 30]),
                    NotPng => std::fs::write(&at, "not a png").unwrap(),
                    LinkToSibling => link("zz-base.png", &at),
                    LinkToSecretPng => link(class.join("outside/secret.png"), &at),
                    LinkToWorkspacePng => link("../elsewhere/x.png", &at),
                    LinkToDevZero => link("/dev/zero", &at),
                    LinkDangling => link(class.join("outside/gone.png"), &at),
                    LinkLoop => link(&name, &at),
                    LinkToOutsideFolder => link(class.join("outside"), &at),
                }
                match e {
                    Png | LinkToSibling => good.push(name),
                    // A folder (followed) is no texture file: not listed at all.
                    LinkToOutsideFolder => {}
                    _ => bad.push((name, *e)),
                }
            }
            good.sort();
            let (loaded, errors) = Workspace::open(&ws).unwrap().load_textures();
            let names: Vec<String> = loaded
                .iter()
                .map(|t| {
                    Path::new(&t.name)
                        .file_name()
                        .unwrap()
                        .to_string_lossy()
                        .into_owned()
                })
                .collect();
            prop_assert_eq!(&names, &good, "loaded");
            for t in &loaded {
                prop_assert!(t.hash != secret_hash, "{}: the secret PNG was read", t.name);
            }
            prop_assert_eq!(errors.len(), bad.len(), "{:?}", errors);
            for (err, (name, e)) in errors.iter().zip(&bad) {
                let text = format!("{}: {}", err.file, err.reason);
                prop_assert!(!text.contains('\n'), "not one line: {text:?}");
                prop_assert!(err.file.ends_with(name.as_str()), "{text} for {name}");
                let outside = matches!(e, LinkToSecretPng | LinkToWorkspacePng | LinkToDevZero);
                prop_assert_eq!(
                    err.reason.contains("outside textures/"),
                    outside,
                    "{:?}: {}",
                    e,
                    text
                );
            }
            let _ = std::fs::remove_dir_all(&ws);
            Ok(())
        },
    );
    let _ = std::fs::remove_dir_all(&class);
}

/// A statement that grows a value without end, at one line.
fn allocation() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "let s = \"ab\"; loop { s += s; }",
        "let a = []; loop { a.push(1); }",
        "let a = [[1]]; loop { a = [a, a]; }",
        "let m = #{}; let i = 0; loop { m[`k${i}`] = i; i += 1; }",
        "let s = \"\"; s.pad(100000000, 'x');",
        "let a = []; a.pad(100000000, 0);",
        "let s = \"x\"; for i in 0..100 { s = `${s}${s}`; }",
        "let a = [0]; for i in 0..100 { a += a; }",
        "let b = blob(100000000);",
        "let f = |x| x; let a = []; loop { a.push(f); }",
    ])
    .prop_map(str::to_string)
}

#[test]
fn scripts_that_allocate_stop_in_one_line_at_the_allocation() {
    on_main_sized_stack(|| {
        let wrap = prop::sample::select(vec!["top", "fn", "if", "closure"]);
        let strategy = (allocation(), wrap, 0usize..5);
        fuzz(
            "boundary: allocating scripts",
            200,
            strategy,
            |(stmt, wrap, blank)| {
                let body = match wrap {
                    "top" => stmt.clone(),
                    "fn" => format!("fn grow() {{ {stmt} }}\ngrow();"),
                    "if" => format!("if true {{ {stmt} }}"),
                    _ => format!("let g = || {{ {stmt} }};\ng.call();"),
                };
                let source = format!("{}{body}\nsurface(\"s\", |x, y| x);\n", "\n".repeat(blank));
                let (loaded, ops) = Script::load_counted("alloc.rhai", &source);
                prop_assert!(ops <= MAX_OPERATIONS, "{ops} operations");
                let e = match loaded {
                    Ok(_) => return Err(TestCaseError::fail("an endless allocation loaded")),
                    Err(e) => e,
                };
                let text = e.to_string();
                prop_assert!(!text.contains('\n'), "not one line: {text:?}");
                prop_assert_eq!(&e.file, "alloc.rhai");
                let named = e.message.contains("scripts are limited to")
                    || e.message.starts_with("too many operations");
                prop_assert!(named, "the limit is not named: {}", text);
                // At the allocation's line; inside a function Rhai reports some size errors with
                // no position of their own, and then the call's line is the one known.
                let at_call = matches!(wrap, "fn" | "closure") && e.line == blank + 2;
                prop_assert!(e.line == blank + 1 || at_call, "{}", text);
                Ok(())
            },
        );
    });
}
