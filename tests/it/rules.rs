//! The rules ARCHITECTURE.md states for the code of `src/`, held by reading it: no function
//! over 80 lines, `unsafe` only in src/gpu (and the binary's process policy), no `RefCell`
//! in src/render, and no public function returning `Result<_, String>`. Comments are not
//! code; each checker is held to a case it must see and one it must not
//! (`the_rule_checkers_see_what_they_must`).

use super::layers::files;
use std::path::Path;

/// A source file's lines with comments blanked (line comments and `/* */` blocks; string
/// literals are kept, so a `//` inside one is not taken for a comment).
fn code_lines(source: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_block = false;
    for line in source.lines() {
        let mut code = String::new();
        let mut chars = line.chars().peekable();
        let mut in_string = false;
        while let Some(c) = chars.next() {
            if in_block {
                if c == '*' && chars.peek() == Some(&'/') {
                    chars.next();
                    in_block = false;
                }
                continue;
            }
            if in_string {
                code.push(c);
                if c == '\\' {
                    code.extend(chars.next());
                } else if c == '"' {
                    in_string = false;
                }
                continue;
            }
            match (c, chars.peek()) {
                ('/', Some('/')) => break,
                ('/', Some('*')) => {
                    chars.next();
                    in_block = true;
                }
                ('"', _) => {
                    in_string = true;
                    code.push(c);
                }
                _ => code.push(c),
            }
        }
        out.push(code);
    }
    out
}

/// The words of a line of code (identifiers and keywords).
fn words(code: &str) -> impl Iterator<Item = &str> {
    code.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
}

/// Every `.rs` file under `src/`, with its path relative to the repository.
fn sources() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    files(&root.join("src"), &mut all);
    all.sort();
    all.into_iter()
        .map(|p| {
            let rel = p.strip_prefix(root).unwrap().display().to_string();
            (rel.replace('\\', "/"), std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// The functions of a file longer than `max` lines, from the line of `fn` to the brace that
/// closes it (at the same indentation, as rustfmt writes it): (name, first line, lines).
fn long_functions(source: &str, max: usize) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = source.lines().collect();
    let mut long = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = line.split("//").next().unwrap();
        let indent = &line[..line.len() - line.trim_start().len()];
        let mut w = words(code).peekable();
        let mut name = None;
        while let Some(word) = w.next() {
            if word == "fn" {
                name = w.peek().map(|n| n.to_string());
                break;
            }
            if !matches!(
                word,
                "pub"
                    | "crate"
                    | "super"
                    | "in"
                    | "self"
                    | "const"
                    | "async"
                    | "unsafe"
                    | "extern"
                    | "C"
            ) {
                break;
            }
        }
        let Some(name) = name else { continue };
        // A declaration without a body (a trait's, an extern block's) ends on its own line.
        if code.trim_end().ends_with(';') {
            continue;
        }
        let closing = format!("{indent}}}");
        if let Some(end) = (i + 1..lines.len()).find(|&j| lines[j] == closing) {
            let n = end - i + 1;
            if n > max {
                long.push((name, i + 1, n));
            }
        }
    }
    long
}

#[test]
fn no_function_in_src_is_over_80_lines() {
    let wrong: Vec<String> = sources()
        .iter()
        .flat_map(|(path, source)| {
            long_functions(source, 80)
                .into_iter()
                .map(move |(name, line, n)| format!("{path}:{line}: fn {name} is {n} lines"))
        })
        .collect();
    assert!(
        wrong.is_empty(),
        "{} function(s) over 80 lines (split them into their phases):\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// The lines of code (not comments) of the files under `src/` that `which` picks, where the
/// word `word` appears: `path:line: code`.
fn lines_naming(which: impl Fn(&str) -> bool, word: &str) -> Vec<String> {
    sources()
        .iter()
        .filter(|(path, _)| which(path))
        .flat_map(|(path, source)| {
            code_lines(source)
                .into_iter()
                .enumerate()
                .filter(|(_, code)| words(code).any(|w| w == word))
                .map(move |(i, code)| format!("{path}:{}: {}", i + 1, code.trim()))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// ARCHITECTURE.md, "Layers": all `unsafe` lives in src/gpu (the crate root denies it
/// elsewhere; this also covers code the compiler does not see on this platform, and the
/// binary, which is a crate of its own). The binary's process policy (`src/process.rs`) is
/// the one exception the table names.
#[test]
fn unsafe_code_lives_in_gpu_only() {
    let wrong = lines_naming(
        |path| !path.starts_with("src/gpu/") && path != "src/process.rs",
        "unsafe",
    );
    assert!(
        wrong.is_empty(),
        "unsafe outside src/gpu:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_renderer_holds_no_refcell() {
    let wrong = lines_naming(|path| path.starts_with("src/render/"), "RefCell");
    assert!(
        wrong.is_empty(),
        "RefCell in src/render (the renderer only draws; state that changes belongs to \
         build::Builder):\n{}",
        wrong.join("\n")
    );
}

/// The error type of a `Result<T, E>` that starts at `text` (just after `Result<`), as
/// written, if its angle brackets close.
fn result_error(text: &str) -> Option<String> {
    let mut depth = 0;
    let mut comma = None;
    for (i, c) in text.char_indices() {
        match c {
            '<' | '(' | '[' => depth += 1,
            '>' | ')' | ']' if depth > 0 => depth -= 1,
            '>' => return comma.map(|at: usize| text[at + 1..i].trim().to_string()),
            ',' if depth == 0 => comma = Some(i),
            _ => {}
        }
    }
    None
}

/// The signatures of a file's public API: `pub` and `pub(crate)` functions, and the methods
/// of a `pub trait` (whose implementations follow them), each joined onto one line.
fn public_signatures(source: &str) -> Vec<(usize, String)> {
    let lines = code_lines(source);
    let mut out = Vec::new();
    let mut trait_indent: Option<String> = None;
    // The closing line of a `#[cfg(test)] mod` being skipped: tests are not the API.
    let mut skip_to: Option<String> = None;
    for (i, code) in lines.iter().enumerate() {
        let trimmed = code.trim_start();
        let indent = &code[..code.len() - trimmed.len()];
        if let Some(end) = &skip_to {
            if code.trim_end() == end {
                skip_to = None;
            }
            continue;
        }
        if trimmed.starts_with("#[cfg(test)]") {
            let next = lines.get(i + 1).map_or("", |l| l.trim());
            if next.starts_with("mod ") && next.ends_with('{') {
                skip_to = Some(format!("{indent}}}"));
            }
            continue;
        }
        if let Some(t) = &trait_indent {
            if code.trim_end() == format!("{t}}}") {
                trait_indent = None;
            }
        }
        if trimmed.starts_with("pub trait ") || trimmed.starts_with("pub(crate) trait ") {
            trait_indent = Some(indent.to_string());
            continue;
        }
        let public = trimmed.starts_with("pub fn ")
            || trimmed.starts_with("pub(crate) fn ")
            || (trait_indent.is_some() && trimmed.starts_with("fn "));
        if !public {
            continue;
        }
        let mut signature = String::new();
        for more in &lines[i..] {
            signature.push_str(more.trim());
            signature.push(' ');
            if more.contains('{') || more.trim_end().ends_with(';') {
                break;
            }
        }
        out.push((i + 1, signature));
    }
    out
}

/// ARCHITECTURE.md, "Layers": each layer has its error type; a string is made only where a
/// message reaches a person, so no public function returns `Result<_, String>`.
#[test]
fn no_public_function_returns_a_string_error() {
    let mut wrong = Vec::new();
    for (path, source) in sources() {
        for (line, signature) in public_signatures(&source) {
            let Some(ret) = signature.split("->").nth(1) else {
                continue;
            };
            let ret = ret.split(" where ").next().unwrap();
            let strings = ret
                .match_indices("Result<")
                .filter_map(|(at, _)| result_error(&ret[at + "Result<".len()..]))
                .any(|e| e == "String" || e == "std::string::String");
            if strings {
                let shown = signature.split('{').next().unwrap().trim();
                wrong.push(format!("{path}:{line}: {shown}"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} public function(s) return Result<_, String> (give the layer's error type):\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn the_rule_checkers_see_what_they_must() {
    let source = "pub fn a() -> Result<u8, String> {\n}\n\
                  fn private() -> Result<(), String> {}\n\
                  pub(crate) fn b(\n    x: u8,\n) -> Result<Vec<(u8, u8)>, String> {\n}\n\
                  pub fn ok() -> Result<HashMap<String, u8>, MyError> {}\n\
                  pub trait Host {\n    fn probe(&mut self) -> Result<u8, String>;\n}\n\
                  // let x = unsafe { y };\n\
                  #[cfg(test)]\nmod tests {\n    pub fn t() -> Result<(), String> {}\n}\n\
                  pub fn after() -> Result<(), String> {}\n";
    let found: Vec<usize> = public_signatures(source)
        .into_iter()
        .filter(|(_, s)| {
            let ret = s.split("->").nth(1).unwrap_or("");
            ret.match_indices("Result<")
                .filter_map(|(at, _)| result_error(&ret[at + 7..]))
                .any(|e| e == "String")
        })
        .map(|(l, _)| l)
        .collect();
    assert_eq!(found, [1, 4, 10, 17]);
    assert!(!code_lines(source)
        .iter()
        .any(|c| words(c).any(|w| w == "unsafe")));
    assert!(words("let x = unsafe { y };").any(|w| w == "unsafe"));
    assert!(!words("#![deny(unsafe_code)]").any(|w| w == "unsafe"));
    let body = (0..81).map(|_| "    x();\n").collect::<String>();
    let long = format!("pub fn long() {{\n{body}}}\nfn short() {{\n}}\n");
    assert_eq!(long_functions(&long, 80), [("long".to_string(), 1, 83)]);
    assert_eq!(long_functions(&long, 83), []);
}
