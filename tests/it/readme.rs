//! The bad-inputs table (docs/errors.md, linked from the README) is true: every row with a
//! command runs in an empty folder (with this build's `relief` first on PATH), and its output and exit code must be
//! exactly what the table says.

use std::process::Command;

fn cells(row: &str) -> Vec<String> {
    // Split on | that is not escaped as \|.
    let mut out = vec![String::new()];
    let mut chars = row.trim().trim_matches('|').chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                out.last_mut().unwrap().push('|');
                chars.next();
            }
            '|' => out.push(String::new()),
            c => out.last_mut().unwrap().push(c),
        }
    }
    out.into_iter().map(|c| c.trim().to_string()).collect()
}

fn unquote(cell: &str) -> &str {
    cell.trim().trim_start_matches('`').trim_end_matches('`')
}

#[test]
fn every_bad_input_in_the_docs_says_what_the_docs_say() {
    let page =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/errors.md")).unwrap();
    let section = page
        .split("# Bad inputs")
        .nth(1)
        // The window's table below has no commands to run.
        .and_then(|s| s.split("\nIn the window").next())
        .expect("a Bad inputs section");
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_relief"))
        .parent()
        .unwrap()
        .to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut checked = 0;
    let mut wrong = Vec::new();
    for row in section
        .lines()
        .filter(|l| l.starts_with("| `relief") || l.starts_with("| `printf"))
    {
        let c = cells(row);
        assert_eq!(c.len(), 3, "three cells: {row}");
        let cmd = unquote(&c[0]);
        let want: Vec<&str> = c[1].split("<br>").map(unquote).collect();
        let code: i32 = c[2]
            .parse()
            .unwrap_or_else(|_| panic!("exit code in {row}"));
        let dir =
            std::env::temp_dir().join(format!("relief-readme-{}-{checked}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let out = Command::new("sh")
            .arg("-c")
            .arg(format!("{cmd} 2>&1"))
            .current_dir(&dir)
            .env("PATH", &path)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        let got: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
        if got != want || out.status.code() != Some(code) {
            wrong.push(format!(
                "{cmd}\n  docs/errors.md: {want:?} (exit {code})\n  actual: {got:?} (exit {:?})",
                out.status.code()
            ));
        }
        let _ = std::fs::remove_dir_all(&dir);
        checked += 1;
    }
    assert!(checked >= 30, "only {checked} rows with commands");
    assert!(
        wrong.is_empty(),
        "{} of {checked} rows differ:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
