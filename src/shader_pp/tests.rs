//! Unit tests of the preprocessor (includes, limits, origins) and of the driver-log mapping.

use super::*;
use std::collections::HashMap;

struct Files(HashMap<&'static str, &'static str>);

impl Loader for Files {
    fn load(&self, name: &str) -> Result<(String, String), PpError> {
        self.0
            .get(name)
            .map(|t| (t.to_string(), format!("shaders/{name}")))
            .ok_or_else(|| PpError::Read {
                file: format!("shaders/{name}"),
                reason: "No such file or directory".to_string(),
            })
    }
}

fn files(list: &[(&'static str, &'static str)]) -> Files {
    Files(list.iter().copied().collect())
}

#[test]
fn includes_and_defines_keep_a_line_map() {
    let fs = files(&[
        (
            "main.frag",
            "#version 410 core\n#include \"lib.glsl\"\nvoid main() {}\n",
        ),
        ("lib.glsl", "float a;\nfloat b;\n"),
    ]);
    let defs = vec![("AOV".to_string(), "1".to_string())];
    let a = assemble(&fs, "main.frag", &defs).unwrap();
    let lines: Vec<&str> = a.source.lines().collect();
    assert_eq!(lines[0], "#version 410 core");
    assert_eq!(lines[1], "#define AOV 1");
    assert_eq!(lines[3], "float a;");
    assert_eq!(
        a.origin(4).unwrap(),
        &Origin {
            file: "shaders/lib.glsl".into(),
            line: 1
        }
    );
    assert_eq!(
        a.origin(6).unwrap(),
        &Origin {
            file: "shaders/main.frag".into(),
            line: 3
        }
    );
    assert_eq!(a.origins.len(), lines.len());
}

#[test]
fn driver_logs_map_through_includes() {
    let fs = files(&[
        (
            "s.tese",
            "#version 410 core\n#include \"f.glsl\"\nvoid main() {\n  x = 1;\n}\n",
        ),
        ("f.glsl", "float f(float x) {\n  return y;\n}\n"),
    ]);
    let a = assemble(&fs, "s.tese", &[]).unwrap();
    // Assembled: 1 version, 2 marker, 3-5 f.glsl, 6 main, 7 `x = 1;`.
    let mesa = "0:4(10): error: `y' undeclared\n0:7(3): error: `x' undeclared\n";
    let d = a.diagnostics(mesa, "shaders/s.tese", Columns::Exact);
    assert_eq!(
        d[0].to_string(),
        "shaders/f.glsl:2:10: error: `y' undeclared"
    );
    assert_eq!(
        d[1].to_string(),
        "shaders/s.tese:4:3: error: `x' undeclared"
    );
    let nv = "0(4) : error C1008: undefined variable \"y\"";
    assert_eq!(
        a.diagnostics(nv, "x", Columns::Exact)[0].to_string(),
        "shaders/f.glsl:2: error: undefined variable \"y\""
    );
    let amd = "ERROR: 0:7: 'x' : undeclared identifier";
    assert_eq!(
        a.diagnostics(amd, "x", Columns::Exact)[0].to_string(),
        "shaders/s.tese:4: error: 'x' : undeclared identifier"
    );
    // Through generated lines: the defines shift the user's lines and map to themselves.
    let defs = vec![
        ("A".to_string(), "1".to_string()),
        ("B".to_string(), "2 +".to_string()),
    ];
    let g = assemble(&fs, "s.tese", &defs).unwrap();
    let d = g.diagnostics(
        "0:9(3): error: `x' undeclared\n0:3(11): error: syntax error",
        "s",
        Columns::Exact,
    );
    assert_eq!(
        d[0].to_string(),
        "shaders/s.tese:4:3: error: `x' undeclared"
    );
    assert_eq!(d[1].to_string(), "<defines>:2:11: error: syntax error");
    let other = a.diagnostics("link failed somehow", "shaders/s.tese", Columns::Exact);
    assert_eq!(
        other[0].to_string(),
        "shaders/s.tese: error: link failed somehow"
    );
}

#[test]
fn collapsed_blank_columns_become_real_columns() {
    // Mesa 22 reports `nope` here at column 19 (each blank run counts once); it is at 22.
    assert_eq!(real_column("    fragColor = vec4(nope);", 19), 22);
    assert_eq!(real_column("fragColor  =   vec4(  nope);", 19), 23);
    assert_eq!(real_column("\tfragColor = vec4(nope);", 19), 19);
    assert_eq!(real_column("x", 1), 1);
    assert_eq!(real_column("", 4), 4, "past the end: left as is");
}

#[test]
fn a_diamond_chain_of_includes_stops_at_the_line_limit() {
    // Each file includes the next three times, sixteen deep: 3^15 copies of the last file,
    // which would take hours to assemble without the line limit.
    let names: Vec<String> = (0..16).map(|i| format!("l{i}.glsl")).collect();
    let texts: Vec<String> = (0..16)
        .map(|i| match names.get(i + 1) {
            Some(next) => format!(
                "// level {i}\n{}",
                format!("#include \"{next}\"\n").repeat(3)
            ),
            None => "float last;\n".to_string(),
        })
        .collect();
    let fs = Files(
        names
            .iter()
            .zip(&texts)
            .map(|(n, t)| (&*n.clone().leak(), &*t.clone().leak()))
            .collect(),
    );
    let started = std::time::Instant::now();
    let e = assemble(&fs, "l0.glsl", &[]).unwrap_err();
    assert!(started.elapsed() < std::time::Duration::from_secs(2));
    let text = e.to_string();
    assert!(
        text.starts_with("shaders/l") && text.contains("passes 100000 lines"),
        "{text}"
    );
    // The same files nested less deep still assemble, all of them.
    let a = assemble(&fs, "l9.glsl", &[]).unwrap();
    assert_eq!(a.source.matches("float last;").count(), 3usize.pow(6));
}

#[test]
fn include_errors_name_the_including_line() {
    let fs = files(&[("a.glsl", "x\n#include \"missing.glsl\"\n")]);
    let e = assemble(&fs, "a.glsl", &[]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "shaders/a.glsl:2:1: error: cannot include \"missing.glsl\": No such file or directory"
    );
    let fs = files(&[
        ("a.glsl", "#include \"b.glsl\"\n"),
        ("b.glsl", "#include \"a.glsl\"\n"),
    ]);
    let e = assemble(&fs, "a.glsl", &[]).unwrap_err();
    assert!(e.to_string().contains("include cycle"), "{e}");
    let fs = files(&[("a.glsl", "#include <b.glsl>\n")]);
    assert!(matches!(
        assemble(&fs, "a.glsl", &[]),
        Err(PpError::Syntax { .. })
    ));
}
