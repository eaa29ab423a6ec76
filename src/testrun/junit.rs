//! `relief test --junit FILE`: the report as JUnit XML, one test case per script.

use super::Report;
use std::path::Path;

fn xml_escape(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '&' => "&amp;".to_string(),
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '"' => "&quot;".to_string(),
            '\'' => "&apos;".to_string(),
            // XML 1.0 allows no other control characters, not even as character references
            // (`&#1;` makes parsers reject the file): they are spelled out instead.
            c if ((c as u32) < 0x20 && !matches!(c, '\n' | '\t' | '\r'))
                || matches!(c, '\u{fffe}' | '\u{ffff}') =>
            {
                format!("\\u{{{:04x}}}", c as u32)
            }
            c => c.to_string(),
        })
        .collect()
}

/// The report as JUnit XML: one test case per script, its failures in one element.
pub fn junit(report: &Report) -> String {
    let total: f64 = report.cases.iter().map(|c| c.seconds).sum();
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let suite = match report.shard {
        Some(shard) => format!("relief test (shard {shard})"),
        None => "relief test".to_string(),
    };
    out.push_str(&format!(
        "<testsuites tests=\"{n}\" failures=\"{f}\" time=\"{total:.3}\">\n  <testsuite name=\"{suite}\" tests=\"{n}\" failures=\"{f}\" errors=\"0\" time=\"{total:.3}\">\n",
        n = report.cases.len(),
        f = report.failed()
    ));
    for c in &report.cases {
        let path = Path::new(&c.file);
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let class = path
            .parent()
            .map(|p| p.display().to_string().replace(['/', '\\'], "."))
            .unwrap_or_default();
        out.push_str(&format!(
            "    <testcase classname=\"{}\" name=\"{}\" file=\"{}\" time=\"{:.3}\"",
            xml_escape(&class),
            xml_escape(&name),
            xml_escape(&c.file),
            c.seconds
        ));
        if c.failures.is_empty() {
            out.push_str("/>\n");
        } else {
            out.push_str(&format!(
                ">\n      <failure message=\"{}\" type=\"relief\">{}</failure>\n    </testcase>\n",
                xml_escape(&c.failures[0]),
                xml_escape(&c.failures.join("\n"))
            ));
        }
    }
    out.push_str("  </testsuite>\n</testsuites>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::super::Case;
    use super::*;

    #[test]
    fn junit_counts_and_escapes() {
        let report = Report {
            cases: vec![
                Case {
                    file: "tests/scenes/a.rhai".into(),
                    screenshots: 1,
                    ..Case::default()
                },
                Case {
                    file: "tests/scenes/b.rhai".into(),
                    failures: vec!["b.rhai:3:1: error: \"x\" < 1 & more".into()],
                    ..Case::default()
                },
            ],
            shard: None,
            renderer: String::new(),
        };
        assert_eq!(report.summary(), "1 passed, 1 failed");
        let xml = junit(&report);
        assert!(xml.contains("tests=\"2\" failures=\"1\""), "{xml}");
        assert!(
            xml.contains("<testcase classname=\"tests.scenes\" name=\"a\""),
            "{xml}"
        );
        assert!(
            xml.contains("message=\"b.rhai:3:1: error: &quot;x&quot; &lt; 1 &amp; more\""),
            "{xml}"
        );
        assert_eq!(xml.matches("<testcase").count(), 2);
        assert_eq!(xml.matches("<failure").count(), 1);
    }

    #[test]
    fn junit_is_xml_a_parser_accepts_whatever_a_message_holds() {
        let nasty = "bad \u{1}\u{8}\u{1b}[31m\u{fffe} <&> \"'\tend\r\nnext";
        let report = Report {
            cases: vec![Case {
                file: "t.rhai".into(),
                failures: vec![format!("t.rhai:1:10: error: {nasty}")],
                ..Case::default()
            }],
            shard: Some(super::super::Shard { index: 2, count: 3 }),
            renderer: String::new(),
        };
        let xml = junit(&report);
        assert!(
            xml.contains("<testsuite name=\"relief test (shard 2/3)\""),
            "{xml}"
        );
        let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{e}: {xml}"));
        let failure = doc
            .descendants()
            .find(|n| n.has_tag_name("failure"))
            .expect("a failure element");
        let message = failure.attribute("message").unwrap();
        assert!(
            message.starts_with(
                "t.rhai:1:10: error: bad \\u{0001}\\u{0008}\\u{001b}[31m\\u{fffe} <&> \"'"
            ),
            "{message}"
        );
    }
}
