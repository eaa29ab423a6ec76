//! The script properties: no panic, bounded work, one located error line, every loaded
//! script compiles on the GPU, valid scripts round-trip.

use super::*;

/// An error is one line, `file:line:col: error: message`, naming one of the loaded files
/// (`files`: name and source) at a line of that file (or just past its end, where Rhai
/// reports what the file lacks at its end).
fn check_error(files: &[(&str, &str)], e: &ScriptError) -> Result<(), TestCaseError> {
    let text = e.to_string();
    let one_line = !text.contains('\n') && !text.contains('\r');
    prop_assert!(one_line, "the error is not one line: {text:?}");
    let source = files
        .iter()
        .find(|(name, _)| *name == e.file)
        .map(|(_, s)| *s);
    let Some(source) = source else {
        return Err(TestCaseError::fail(format!("unknown file in {text:?}")));
    };
    let lines = source.lines().count().max(1);
    prop_assert!(
        (1..=lines + 1).contains(&e.line),
        "line {} of a {lines}-line file: {text:?}",
        e.line
    );
    let prefix = format!("{}:{}:{}: error: ", e.file, e.line, e.col);
    prop_assert!(text.starts_with(&prefix), "{text:?}");
    prop_assert!(!e.message.trim().is_empty(), "an empty message: {text:?}");
    Ok(())
}

/// Function `name`'s size in `glsl` with every call inlined, measured on the generated text
/// (its body plus, for each call, the callee's inlined size), so that a miscount in the
/// translator cannot hide a surface that would take a driver minutes to compile.
fn inlined_from_text(glsl: &str, name: &str, memo: &mut HashMap<String, u64>) -> u64 {
    if let Some(&n) = memo.get(name) {
        return n;
    }
    // `float NAME(args) {\n` BODY `}\n`
    let Some(start) = glsl.find(&format!("float {name}(")) else {
        return 0;
    };
    let Some(open) = glsl[start..].find(") {\n").map(|i| start + i + 4) else {
        return 0;
    };
    let close = glsl[open..]
        .find("\n}\n")
        .map_or(glsl.len(), |e| open + e + 1);
    let body = &glsl[open..close];
    memo.insert(name.to_string(), 0); // translated GLSL has no recursion; this guards anyway
    let mut total = body.len() as u64;
    let mut rest = body;
    while let Some(i) = rest.find("rf_") {
        let tail = &rest[i..];
        let len = tail
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(tail.len());
        if tail[len..].starts_with('(') {
            total = total.saturating_add(inlined_from_text(glsl, &tail[..len], memo));
        }
        rest = &tail[len..];
    }
    memo.insert(name.to_string(), total);
    total
}

/// A loaded script translated every surface within the GLSL size bound, evaluating them on
/// the CPU returns, and no call used more operations than the sandbox allows.
fn check_loaded(s: &Script, source: &str) -> Result<(), TestCaseError> {
    let mut memo = HashMap::new();
    for (i, surface) in s.surfaces.iter().enumerate() {
        prop_assert!(
            s.glsl.contains(&format!("float {}(float r_", surface.glsl)),
            "surface {} has no GLSL function in\n{}",
            surface.name,
            s.glsl
        );
        let measured = inlined_from_text(&s.glsl, &surface.glsl, &mut memo);
        prop_assert!(
            measured <= MAX_INLINED_BYTES,
            "surface {}: {measured} bytes of GLSL once inlined (at most {MAX_INLINED_BYTES})",
            surface.name
        );
        prop_assert_eq!(
            measured,
            surface.inlined_bytes,
            "surface {}: the text's inlined size against the translator's count",
            &surface.name
        );
        for (x, y) in [(0.3, -0.7), (2.0, 2.0)] {
            if let Err(e) = s.eval(i, x, y) {
                check_error(&[(s.file.as_str(), source)], &e)?;
            }
        }
    }
    let ops = s.peak_operations();
    prop_assert!(
        ops <= MAX_OPERATIONS,
        "a call used {ops} Rhai operations (the sandbox allows {MAX_OPERATIONS})"
    );
    Ok(())
}

fn load_checked(file: &str, source: &str) -> Result<Option<Script>, TestCaseError> {
    let (loaded, ops) = Script::load_counted(file, source);
    prop_assert!(
        ops <= MAX_OPERATIONS,
        "loading used {ops} Rhai operations in one call (the sandbox allows {MAX_OPERATIONS})"
    );
    match loaded {
        Ok(s) => {
            check_loaded(&s, source)?;
            Ok(Some(s))
        }
        Err(e) => {
            check_error(&[(file, source)], &e)?;
            Ok(None)
        }
    }
}

#[test]
fn scripts_never_panic_or_hang_and_errors_are_one_located_line() {
    on_main_sized_stack(|| {
        let loaded = AtomicUsize::new(0);
        fuzz("script: any input", 1500, any_script(), |source| {
            if load_checked("fuzz.rhai", &source)?.is_some() {
                loaded.fetch_add(1, Ordering::Relaxed);
            }
            Ok(())
        });
        eprintln!("fuzz: script: {} loaded", loaded.load(Ordering::Relaxed));
    });
}

#[test]
fn mutated_scripts_never_panic_and_name_their_file() {
    on_main_sized_stack(|| {
        fuzz(
            "script: mutations of the valid scripts",
            400,
            mutated_script(),
            |(file, source)| {
                load_checked(file, &source)?;
                Ok(())
            },
        );
    });
}

#[test]
fn script_sets_report_the_file_at_fault() {
    on_main_sized_stack(|| {
        let files = prop::collection::vec(
            prop_oneof![
                token_soup(),
                grammar_script(),
                Just(SURFACES.to_string()),
                mutated_script().prop_map(|(_, s)| s),
            ],
            1..4,
        );
        fuzz("script set: several files", 200, files, |sources| {
            let named: Vec<(String, String)> = sources
                .iter()
                .enumerate()
                .map(|(i, s)| (format!("scripts/{i}.rhai"), s.clone()))
                .collect();
            match ScriptSet::load(&named) {
                Ok(set) => {
                    prop_assert_eq!(
                        set.names.len(),
                        1 + set.scripts.iter().map(|s| s.surfaces.len()).sum::<usize>()
                    );
                    prop_assert!(set.glsl.contains("float Fct(int index, vec2 p)"));
                }
                Err(e) => {
                    let files: Vec<(&str, &str)> = named
                        .iter()
                        .map(|(n, s)| (n.as_str(), s.as_str()))
                        .collect();
                    check_error(&files, &e)?;
                    let names: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
                    // The first file that fails on its own is the one named (the others load).
                    let at = names.iter().position(|n| *n == e.file).unwrap();
                    prop_assert!(ScriptSet::load(&named[..at]).is_ok());
                }
            }
            Ok(())
        });
    });
}

/// A tiny program that calls surface `index`: the translated GLSL must compile and link.
fn compiles(h: &Headless, script: &Script, index: usize) -> Result<(), String> {
    struct Files(HashMap<&'static str, String>);
    impl Loader for Files {
        fn load(&self, name: &str) -> Result<(String, String), PpError> {
            self.0
                .get(name)
                .map(|t| (t.clone(), format!("<fuzz>/{name}")))
                .ok_or_else(|| PpError::Read {
                    file: name.into(),
                    reason: "missing".into(),
                })
        }
    }
    let frag = format!(
        "#version 410 core\nuniform float uTime;\n#include \"gen.glsl\"\nout vec4 o;\nvoid main() {{\n    o = vec4({}(gl_FragCoord.x, gl_FragCoord.y));\n}}\n",
        script.surfaces[index].glsl
    );
    let files = Files(HashMap::from([
        (
            "f.vert",
            "#version 410 core\nvoid main() { gl_Position = vec4(0.0); }\n".to_string(),
        ),
        ("f.frag", frag),
        ("gen.glsl", script.glsl.clone()),
    ]));
    let vs = shader_pp::assemble(&files, "f.vert", &[]).map_err(|e| e.to_string())?;
    let fs = shader_pp::assemble(&files, "f.frag", &[]).map_err(|e| e.to_string())?;
    Program::new(
        &h.gpu,
        &[
            StageSource {
                stage: Stage::Vertex,
                source: &vs,
                file: "f.vert",
            },
            StageSource {
                stage: Stage::Fragment,
                source: &fs,
                file: "f.frag",
            },
        ],
    )
    .map(drop)
    .map_err(|e| e.to_string())
}

/// Translations that do not compile for a known reason (none left: literals beyond f32 and
/// loop bounds beyond 32 bits are translation errors now).
const KNOWN: &[&str] = &[];

#[test]
fn every_script_that_loads_compiles_on_the_gpu() {
    on_main_sized_stack(|| {
        let h = Headless::new().unwrap_or_else(|e| panic!("no headless GL: {e}"));
        let (compiled, known) = (AtomicUsize::new(0), AtomicUsize::new(0));
        fuzz(
            "script: translated GLSL compiles",
            300,
            prop_oneof![6 => typed_script(), 1 => grammar_script(), 1 => deep_script()],
            |source| {
                if let Some(script) = load_checked("fuzz.rhai", &source)? {
                    for i in 0..script.surfaces.len() {
                        if let Err(e) = compiles(&h, &script, i) {
                            if KNOWN.iter().any(|k| e.contains(k)) {
                                known.fetch_add(1, Ordering::Relaxed);
                                continue;
                            }
                            return Err(TestCaseError::fail(format!(
                                "the translation does not compile:\n{e}\n{}",
                                script.glsl
                            )));
                        }
                        compiled.fetch_add(1, Ordering::Relaxed);
                    }
                }
                Ok(())
            },
        );
        eprintln!(
            "fuzz: script: {} translated surfaces compiled, {} hit a known issue",
            compiled.load(Ordering::Relaxed),
            known.load(Ordering::Relaxed)
        );
    });
}

/// Generated function names hold a hash of the closure (`rf_anon_…_2`): set them aside.
fn without_closure_hashes(glsl: &str) -> String {
    let mut out = String::new();
    let mut rest = glsl;
    while let Some(i) = rest.find("anon_") {
        out.push_str(&rest[..i + 5]);
        rest = rest[i + 5..].trim_start_matches(|c: char| c.is_ascii_alphanumeric());
    }
    out.push_str(rest);
    out
}

/// Blanks and comments to put where a script has one space.
fn padding() -> impl Strategy<Value = String> {
    prop::collection::vec(
        // A comment opens after a blank: `x / y` must not become `x //**/y`.
        prop::sample::select(vec![" ", "  ", "\t", " /* pad */ ", " /**/ ", " \t "]),
        1..3,
    )
    .prop_map(|p| p.concat())
}

#[test]
fn valid_scripts_round_trip() {
    on_main_sized_stack(|| {
        let originals: Vec<(&str, Script)> = [
            ("scripts/surfaces.rhai", SURFACES),
            ("tests/scripts/corpus.rhai", CORPUS),
        ]
        .iter()
        .map(|(f, s)| (*f, Script::load(f, s).unwrap_or_else(|e| panic!("{e}"))))
        .collect();
        for ((_, s), source) in originals.iter().zip([SURFACES, CORPUS]) {
            assert!(!s.surfaces.is_empty());
            check_loaded(s, source).unwrap();
        }
        let sources = [SURFACES, CORPUS];
        fuzz(
            "script: valid scripts, reformatted",
            60,
            (0..2usize, prop::collection::vec(padding(), 64)),
            |(which, pads)| {
                let (file, original) = &originals[which];
                // Every single space outside strings becomes some other run of blanks/comments.
                let mut source = String::new();
                let (mut k, mut in_string) = (0, false);
                for c in sources[which].chars() {
                    if c == '"' {
                        in_string = !in_string;
                    }
                    if c == ' ' && !in_string {
                        source.push_str(&pads[k % pads.len()]);
                        k += 1;
                    } else {
                        source.push(c);
                    }
                }
                let s =
                    Script::load(file, &source).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let names = |s: &Script| {
                    s.surfaces
                        .iter()
                        .map(|s| s.name.clone())
                        .collect::<Vec<_>>()
                };
                prop_assert_eq!(names(&s), names(original));
                prop_assert_eq!(
                    without_closure_hashes(&s.glsl),
                    without_closure_hashes(&original.glsl)
                );
                for i in 0..s.surfaces.len() {
                    for (x, y) in [(0.3, -0.7), (-1.5, 1.1)] {
                        prop_assert_eq!(s.eval(i, x, y).ok(), original.eval(i, x, y).ok());
                    }
                }
                Ok(())
            },
        );
    });
}
