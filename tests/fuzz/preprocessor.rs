//! The preprocessor's properties: include graphs, defines and driver logs; no panic, no
//! hang, every assembled line maps back, every driver line maps to one source line.

use super::*;

const POOL: &[&str] = &["main.glsl", "a.glsl", "b.glsl", "c.glsl", "d.glsl"];

/// Files by name; a name that is not there is a missing file.
#[derive(Clone, Debug)]
struct Files(Vec<(String, String)>);

impl Files {
    fn text(&self, display: &str) -> Option<&str> {
        let name = display.strip_prefix("shaders/")?;
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.as_str())
    }
}

impl Loader for Files {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        let display = format!("shaders/{name}");
        self.text(&display)
            .map(|t| (t.to_string(), display.clone()))
            .ok_or(PpError::Read {
                file: display,
                reason: "No such file or directory".into(),
            })
    }
}

fn include_line() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        4 => prop::sample::select(POOL).prop_map(str::to_string),
        1 => prop::sample::select(vec!["missing.glsl", "", "a.glsl\"", "../a.glsl", "sub/a.glsl", "é.glsl"])
            .prop_map(str::to_string),
    ];
    (name, 0..12usize).prop_map(|(n, form)| match form {
        0..=5 => format!("#include \"{n}\""),
        6 => format!("  #include \"{n}\" // why"),
        7 => format!("#include <{n}>"),
        8 => format!("#include \"{n}"),
        9 => format!("#include\"{n}\"x"),
        10 => format!("#include \"{n}\" // \"{n}\""),
        _ => format!("#include {n}"),
    })
}

fn shader_line() -> impl Strategy<Value = String> {
    prop_oneof![
        2 => include_line(),
        1 => "[A-Z_]{1,6} [ -~]{0,8}".prop_map(|d| format!("#define {d}")),
        1 => Just("#version 410 core".to_string()),
        1 => Just("#version".to_string()),
        3 => "[ -~\t]{0,40}",
        1 => ".{0,20}",
        1 => Just(String::new()),
    ]
}

fn shader_file() -> impl Strategy<Value = String> {
    (prop::collection::vec(shader_line(), 0..12), 0..3usize).prop_map(|(lines, ending)| {
        let sep = if ending == 1 { "\r\n" } else { "\n" };
        let mut text = lines.join(sep);
        if ending != 2 {
            text.push_str(sep);
        }
        text
    })
}

/// Most of the pool, each file present or (one time in six) missing.
fn random_files() -> impl Strategy<Value = Files> {
    prop::collection::vec(prop::option::weighted(0.85, shader_file()), POOL.len()).prop_map(|f| {
        Files(
            POOL.iter()
                .zip(f)
                .filter_map(|(n, t)| Some((n.to_string(), t?)))
                .collect(),
        )
    })
}

/// Files of the pool that include only files after them: no cycle, so most assemble.
fn acyclic_files() -> impl Strategy<Value = Files> {
    random_files().prop_map(|Files(files)| {
        let rank = |name: &str| POOL.iter().position(|p| *p == name);
        let files = files
            .iter()
            .map(|(name, text)| {
                let me = rank(name).unwrap();
                let mut text = text.clone();
                let later = POOL.len() - me - 1;
                if later == 0 {
                    // The last file can only point back: it loses its includes.
                    text = text.replace("#include", "// (include)");
                }
                for (j, earlier) in POOL.iter().enumerate().take(me + 1).filter(|_| later > 0) {
                    let to = POOL[me + 1 + j % later];
                    text = text.replace(&format!("\"{earlier}"), &format!("\"{to}"));
                }
                (name.clone(), text)
            })
            .collect();
        Files(files)
    })
}

/// A chain of files each including the next `fan` times (a "diamond" nest of includes).
fn include_chain() -> impl Strategy<Value = Files> {
    (2usize..16, 1usize..5).prop_map(|(depth, fan)| {
        Files(
            (0..depth)
                .map(|i| {
                    let mut text = format!("// level {i}\n");
                    if i + 1 < depth {
                        for _ in 0..fan {
                            text.push_str(&format!("#include \"l{}.glsl\"\n", i + 1));
                        }
                    }
                    (format!("l{i}.glsl"), text)
                })
                .collect(),
        )
    })
}

fn defines() -> impl Strategy<Value = Vec<(String, String)>> {
    prop::collection::vec(("[A-Z_]{1,8}", "[ -~]{0,10}"), 0..4)
}

/// `shaders/a.glsl:3` → (its text's line 3), when it is one.
/// The text at `file:line:col`, from the column on.
fn line_at<'f>(files: &'f Files, at: &str) -> Option<&'f str> {
    let (at, col) = at.rsplit_once(':')?;
    let (file, line) = at.rsplit_once(':')?;
    let (line, col): (usize, usize) = (line.parse().ok()?, col.parse().ok()?);
    let text = files.text(file)?.lines().nth(line.checked_sub(1)?)?;
    text.char_indices()
        .nth(col.checked_sub(1)?)
        .map(|(i, _)| &text[i..])
}

fn check_assembled(
    files: &Files,
    defs: &[(String, String)],
    a: &Assembled,
) -> Result<(), TestCaseError> {
    let lines: Vec<&str> = a.source.split_terminator('\n').collect();
    prop_assert_eq!(lines.len(), a.origins.len(), "one origin per line");
    prop_assert!(
        lines.len() <= shader_pp::MAX_LINES,
        "{} assembled lines (at most {})",
        lines.len(),
        shader_pp::MAX_LINES
    );
    prop_assert_eq!(a.source.matches('\n').count(), a.origins.len());
    for (i, (line, o)) in lines.iter().zip(&a.origins).enumerate() {
        if o.file == "<defines>" {
            let (k, v) = &defs[o.line as usize - 1];
            prop_assert_eq!(*line, format!("#define {k} {v}"));
            continue;
        }
        let text = files.text(&o.file);
        prop_assert!(
            text.is_some(),
            "line {} maps to unknown {:?}",
            i + 1,
            o.file
        );
        let original = text
            .unwrap()
            .lines()
            .nth(o.line as usize - 1)
            .unwrap_or_else(|| panic!("{}:{} is past the end", o.file, o.line));
        if original.trim_start().starts_with("#include") {
            prop_assert_eq!(*line, format!("// {original}"));
        } else {
            prop_assert_eq!(*line, original, "line {} of the assembly", i + 1);
        }
    }
    Ok(())
}

fn check_pp_error(files: &Files, entry: &str, e: &PpError) -> Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert!(!text.contains('\n'), "the error is not one line: {text:?}");
    match e {
        PpError::Read { file, .. } => {
            prop_assert_eq!(file, &format!("shaders/{entry}"));
            prop_assert!(text.starts_with(&format!("{file}: ")), "{text:?}");
        }
        PpError::Include { at, .. } | PpError::Syntax { at } => {
            prop_assert!(text.starts_with(&format!("{at}: ")), "{text:?}");
            let line = line_at(files, at);
            prop_assert!(
                line.is_some_and(|l| l.starts_with("#include")),
                "{at} is not an #include line: {line:?}"
            );
        }
    }
    Ok(())
}

#[test]
fn the_preprocessor_never_panics_or_hangs_and_maps_every_line() {
    on_main_sized_stack(|| {
        let entry = || {
            prop_oneof![
                6 => prop::sample::select(POOL).prop_map(str::to_string),
                1 => Just("missing.glsl".to_string()),
            ]
        };
        let strategy = prop_oneof![
            6 => (random_files(), entry(), defines()),
            6 => (acyclic_files(), entry(), defines()),
            1 => (include_chain(), Just("l0.glsl".to_string()), defines()),
        ];
        let (ok, failed) = (AtomicUsize::new(0), AtomicUsize::new(0));
        fuzz(
            "preprocessor: includes and defines",
            1000,
            strategy,
            |(files, entry, defs)| {
                match shader_pp::assemble(&files, &entry, &defs) {
                    Ok(a) => {
                        ok.fetch_add(1, Ordering::Relaxed);
                        check_assembled(&files, &defs, &a)?;
                    }
                    Err(e) => {
                        failed.fetch_add(1, Ordering::Relaxed);
                        check_pp_error(&files, &entry, &e)?;
                    }
                }
                Ok(())
            },
        );
        eprintln!(
            "fuzz: preprocessor: {} assembled, {} errors",
            ok.load(Ordering::Relaxed),
            failed.load(Ordering::Relaxed)
        );
    });
}

/// Driver log lines: Mesa, NVIDIA and AMD shapes with numbers at the edges, and garbage.
fn log_line() -> impl Strategy<Value = String> {
    let n = prop_oneof![
        4 => (0u64..40).prop_map(|v| v.to_string()),
        1 => any::<u64>().prop_map(|v| v.to_string()),
        1 => prop::sample::select(vec!["4294967295", "4294967296", "-1", "", " 3", "99999999999999999999", "x"])
            .prop_map(str::to_string),
    ];
    let msg = "[ -~]{0,30}";
    prop_oneof![
        (
            n.clone(),
            n.clone(),
            prop::sample::select(vec!["error", "warning", "ERROR", ""]),
            msg
        )
            .prop_map(|(l, c, s, m)| format!("0:{l}({c}): {s}: {m}")),
        (n.clone(), msg).prop_map(|(l, m)| format!("0({l}) : error C0000: {m}")),
        (
            n,
            prop::sample::select(vec!["ERROR", "WARNING", "INFO"]),
            msg
        )
            .prop_map(|(l, s, m)| format!("{s}: 0:{l}: {m}")),
        "[ -~]{0,40}",
        ".{0,20}",
        Just(String::new()),
    ]
}

#[test]
fn driver_logs_never_panic_and_map_to_one_line_each() {
    on_main_sized_stack(|| {
        let strategy = (
            random_files(),
            prop::collection::vec(log_line(), 0..8),
            any::<bool>(),
            "[ -~]{0,40}",
            0u32..80,
        );
        fuzz(
            "preprocessor: driver logs",
            1000,
            strategy,
            |(files, log, collapsed, text, col)| {
                let a = shader_pp::assemble(&files, "main.glsl", &[]).unwrap_or_default();
                let columns = if collapsed {
                    Columns::CollapsedBlanks
                } else {
                    Columns::Exact
                };
                let log = log.join("\n");
                let d = a.diagnostics(&log, "shaders/main.glsl", columns);
                prop_assert_eq!(
                    d.len(),
                    log.lines().filter(|l| !l.trim().is_empty()).count()
                );
                for diag in &d {
                    let shown = diag.to_string();
                    prop_assert!(!shown.contains('\n'), "{shown:?}");
                    prop_assert!(shown.starts_with(&diag.file), "{shown:?}");
                    let located = match (diag.line, diag.col) {
                        (Some(l), Some(c)) => format!("{}:{l}:{c}: ", diag.file),
                        (Some(l), None) => format!("{}:{l}: ", diag.file),
                        _ => format!("{}: ", diag.file),
                    };
                    prop_assert!(shown.starts_with(&located), "{shown:?}");
                    prop_assert!(
                        diag.file == "shaders/main.glsl"
                            || diag.file == "<defines>"
                            || files.text(&diag.file).is_some(),
                        "{shown:?}"
                    );
                }
                let real = shader_pp::real_column(&text, col);
                prop_assert!(real >= 1);
                prop_assert!(real >= col.min(text.chars().count() as u32));
                Ok(())
            },
        );
    });
}
