//! Files saved with CRLF line endings (Windows editors) keep their true line and column
//! numbers in diagnostics: a broken shader, a broken include and a missing one through
//! `relief check`, and broken scripts through `relief check`, `relief shot` and `relief test`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn relief(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(args)
        .current_dir(dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run relief")
}

/// A fresh folder holding `lab/`, a workspace from `relief init` with every text file CRLF.
fn crlf_lab(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relief-crlf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let o = relief(&dir, &["init", "lab"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for sub in ["shaders", "scripts"] {
        for entry in std::fs::read_dir(dir.join("lab").join(sub)).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            std::fs::write(&path, crlf(&text)).unwrap();
        }
    }
    dir
}

fn crlf(text: &str) -> String {
    text.replace("\r\n", "\n").replace('\n', "\r\n")
}

/// Replaces the line of `file` that contains `find` by `with` (CRLF kept); returns the
/// 1-based line number.
fn replace_line(file: &Path, find: &str, with: &str) -> usize {
    let text = std::fs::read_to_string(file).unwrap();
    assert!(text.contains("\r\n") && !text.replace("\r\n", "").contains('\n'));
    let mut lines: Vec<String> = text.split("\r\n").map(String::from).collect();
    let i = lines
        .iter()
        .position(|l| l.contains(find))
        .unwrap_or_else(|| panic!("{}: no line with {find:?}", file.display()));
    lines[i] = with.to_string();
    std::fs::write(file, lines.join("\r\n")).unwrap();
    i + 1
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The 1-based column of `word` in `line` (ASCII).
fn col(line: &str, word: &str) -> usize {
    line.find(word).unwrap() + 1
}

#[test]
fn crlf_shaders_and_includes_keep_true_lines_and_columns() {
    let dir = crlf_lab("shaders");
    let shaders = dir.join("lab/shaders");
    // Runs of blanks (Mesa counts each as one column) and a tab, in the entry file and in
    // an included one.
    let frag = "        fragColor = vec4(0.5  +   nope * n, 1.0);";
    let frag_line = replace_line(
        &shaders.join("surface.frag"),
        "fragColor = vec4(0.5 + 0.5 * n, 1.0);",
        frag,
    );
    let lib = "    return color +\tnope2;";
    let lib_line = replace_line(&shaders.join("lighting.glsl"), "return color;", lib);
    let o = relief(&dir, &["check", "--root", "lab"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    let lib_error = format!(
        "lab/shaders/lighting.glsl:{lib_line}:{}: error: `nope2' undeclared",
        col(lib, "nope2")
    );
    let frag_error = format!(
        "lab/shaders/surface.frag:{frag_line}:{}: error: `nope' undeclared",
        col(frag, "nope")
    );
    assert!(lines.contains(&lib_error.as_str()), "{lib_error}\n{out}");
    assert!(lines.contains(&frag_error.as_str()), "{frag_error}\n{out}");
    assert!(
        !out.contains('\r'),
        "no carriage return in a diagnostic: {out:?}"
    );

    // A missing include on the last line of a CRLF file names that line.
    let lighting = shaders.join("lighting.glsl");
    let text = std::fs::read_to_string(&lighting).unwrap();
    let text = format!("{}\r\n#include \"nope.glsl\"\r\n", text.trim_end());
    let include_line = text.trim_end().split("\r\n").count();
    std::fs::write(&lighting, text).unwrap();
    let o = relief(&dir, &["check", "--root", "lab"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let first = stdout(&o).lines().next().unwrap_or_default().to_string();
    assert!(
        first.starts_with(&format!(
            "lab/shaders/lighting.glsl:{include_line}:1: error: cannot include \"nope.glsl\": "
        )),
        "{first}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn crlf_scripts_keep_true_lines_and_columns() {
    let dir = crlf_lab("scripts");
    // A parse error after a tab, in a workspace script, through `relief check`.
    let zz = dir.join("lab/scripts/zz.rhai");
    std::fs::write(
        &zz,
        "// one\r\nsurface(\"s\", |x, y| {\r\n\tlet t = x;\r\n\tt +* y\r\n});\r\n",
    )
    .unwrap();
    let o = relief(&dir, &["check", "--root", "lab"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.lines()
            .any(|l| l == "lab/scripts/zz.rhai:4:5: error: Unexpected '*'"),
        "{out}"
    );
    std::fs::remove_file(&zz).unwrap();

    // A translation error and a runtime error, through `relief shot`.
    let cases = [
        (
            "/* a\r\n   b */\r\nsurface(\"s\", |x, y| {\r\n    let s = \"ab\";\r\n    s.len()\r\n});\r\n",
            "s.rhai:4:13: error: strings can't be translated to GLSL",
        ),
        (
            "let i = 0;\r\n\r\nloop { i += 1; }\r\n",
            "s.rhai:3:13: error: too many operations (more than 200000 in one call): an endless loop?",
        ),
    ];
    for (script, expected) in cases {
        std::fs::write(dir.join("s.rhai"), script).unwrap();
        let o = relief(&dir, &["shot", "s.rhai", "-o", "x.png"]);
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(stderr(&o).trim_end(), format!("relief: {expected}"));
    }

    // A timeline's failed assert, through `relief test`.
    std::fs::write(
        dir.join("t.rhai"),
        "wait(0.5);\r\nat(0, || {\r\n    assert(get(\"z_scale\") > 5, \"too flat\");\r\n});\r\n",
    )
    .unwrap();
    let o = relief(&dir, &["test", "t.rhai"]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    assert!(
        out.lines()
            .any(|l| l.trim() == "t.rhai:3:5: error: too flat"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
