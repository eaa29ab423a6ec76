//! `relief test --report DIR`: the run as one self-contained HTML page. DIR holds
//! `index.html` and copies of every image it shows, linked by relative paths, so the folder
//! still works when moved or zipped as a CI artefact. Plain HTML and CSS: no script, no
//! network, readable with JavaScript off.
//!
//! Failures come first, each failed screenshot as golden | actual | diff (full size on
//! click) with its score against the tolerance; assert and load errors as their
//! `file:line:col` lines; passing scripts folded away, with thumbnails of their goldens.

use super::grades::Grades;
use super::{Case, Report, Shot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A report's file or image that could not be written (all of them I/O).
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("--report {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("--report: cannot copy {}: {source}", from.display())]
    Copy {
        from: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Writes `report` into `dir` (created if needed; an earlier report's images are replaced).
pub fn write_report(dir: &Path, report: &Report) -> Result<(), ReportError> {
    let mut copier = Copier::start(dir)?;
    let mut html = String::new();
    head(&mut html, report, &report.summary(), report.failed() > 0);
    let (failed, passed): (Vec<&Case>, Vec<&Case>) =
        report.cases.iter().partition(|c| !c.failures.is_empty());
    if !failed.is_empty() {
        html.push_str("<h2>Failed</h2>\n");
    }
    for case in &failed {
        failed_case(&mut html, case, &mut copier)?;
    }
    if !passed.is_empty() {
        html.push_str("<h2>Passed</h2>\n");
    }
    for case in &passed {
        passed_case(&mut html, case, &mut copier)?;
    }
    html.push_str("</body>\n</html>\n");
    write_index(dir, &html)
}

/// Several workspaces against the same tests (grading): one row per workspace, each cell
/// linking to the details below, which are laid out as in [`write_report`]. When the
/// scripts declare requirements, a column per requirement (✓ or ✗ with its points, the
/// failure lines folded in the cell) and the total, the rows ordered by total, highest
/// first; otherwise a column per test script, pass or fail with its first error line.
pub fn write_grades(
    dir: &Path,
    graded: &[(String, Report)],
    grades: &Grades,
) -> Result<(), ReportError> {
    let mut copier = Copier::start(dir)?;
    let all = Report {
        cases: Vec::new(),
        renderer: graded
            .iter()
            .map(|(_, r)| r.renderer.clone())
            .find(|r| !r.is_empty())
            .unwrap_or_default(),
        shard: graded.first().and_then(|(_, r)| r.shard),
    };
    let (passed, failed) = graded
        .iter()
        .fold((0, 0), |(p, f), (_, r)| (p + r.passed(), f + r.failed()));
    let mut html = String::new();
    let summary = format!("{passed} passed, {failed} failed");
    head(&mut html, &all, &summary, failed > 0);
    if grades.requirements.is_empty() {
        grid_by_script(&mut html, graded);
    } else {
        grid_by_requirement(&mut html, grades);
    }
    for (w, (name, report)) in graded.iter().enumerate() {
        let _ = writeln!(
            html,
            "<h2 id=\"w{w}\">{}: {}</h2>",
            esc(name),
            esc(&report.summary())
        );
        for (i, case) in report.cases.iter().enumerate() {
            let _ = writeln!(html, "<div id=\"w{w}c{i}\"></div>");
            if case.failures.is_empty() {
                passed_case(&mut html, case, &mut copier)?;
            } else {
                failed_case(&mut html, case, &mut copier)?;
            }
        }
    }
    html.push_str("</body>\n</html>\n");
    write_index(dir, &html)
}

/// A row per workspace, ordered by total; a column per requirement and the total.
fn grid_by_requirement(html: &mut String, grades: &Grades) {
    html.push_str("<table class=\"grades\">\n<tr><th>workspace</th>");
    for r in &grades.requirements {
        let _ = write!(
            html,
            "<th title=\"{}\">{} <small>({})</small></th>",
            esc(&r.title),
            esc(&r.id),
            r.points
        );
    }
    let _ = writeln!(
        html,
        "<th>total <small>(of {})</small></th></tr>",
        grades.max
    );
    let mut order: Vec<usize> = (0..grades.rows.len()).collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (&grades.rows[a], &grades.rows[b]);
        b.total
            .total_cmp(&a.total)
            .then_with(|| a.workspace.cmp(&b.workspace))
    });
    for w in order {
        let row = &grades.rows[w];
        let _ = write!(
            html,
            "<tr><th><a href=\"#w{w}\">{}</a></th>",
            esc(&row.workspace)
        );
        for (earned, output) in row.earned.iter().zip(&row.outputs) {
            if output.is_empty() {
                let _ = write!(html, "<td class=\"pass\">✓ {earned}</td>");
            } else {
                let _ = write!(
                    html,
                    "<td class=\"fail\"><details><summary>✗ {earned}</summary><small>{}</small></details></td>",
                    esc(output).replace('\n', "<br>")
                );
            }
        }
        let _ = writeln!(html, "<td><b>{}</b></td></tr>", row.total);
    }
    html.push_str("</table>\n");
}

/// A row per workspace, a column per test script.
fn grid_by_script(html: &mut String, graded: &[(String, Report)]) {
    let columns: Vec<String> = graded
        .first()
        .map(|(_, r)| r.cases.iter().map(|c| stem(&c.file)).collect())
        .unwrap_or_default();
    html.push_str("<table class=\"grades\">\n<tr><th>workspace</th>");
    for c in &columns {
        let _ = write!(html, "<th>{}</th>", esc(c));
    }
    html.push_str("<th>passed</th></tr>\n");
    for (w, (name, report)) in graded.iter().enumerate() {
        let _ = write!(html, "<tr><th><a href=\"#w{w}\">{}</a></th>", esc(name));
        for (i, case) in report.cases.iter().enumerate() {
            match case.failures.first() {
                None => {
                    let _ = write!(
                        html,
                        "<td class=\"pass\"><a href=\"#w{w}c{i}\">pass</a></td>"
                    );
                }
                Some(first) => {
                    let _ = write!(
                        html,
                        "<td class=\"fail\"><a href=\"#w{w}c{i}\">FAIL</a><br><small>{}</small></td>",
                        esc(first)
                    );
                }
            }
        }
        let _ = writeln!(
            html,
            "<td>{} of {}</td></tr>",
            report.passed(),
            report.cases.len()
        );
    }
    html.push_str("</table>\n");
}

fn stem(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map_or(file.to_string(), |s| s.to_string_lossy().into_owned())
}

/// Copies images into `img/` under short unique names and returns their relative paths.
struct Copier {
    dir: PathBuf,
    n: usize,
}

fn io_error(p: &Path, source: std::io::Error) -> ReportError {
    ReportError::Write {
        path: p.to_path_buf(),
        source,
    }
}

fn write_index(dir: &Path, html: &str) -> Result<(), ReportError> {
    let index = dir.join("index.html");
    std::fs::write(&index, html).map_err(|e| io_error(&index, e))
}

impl Copier {
    /// An empty `dir/img/` (an earlier report's images go) to copy into.
    fn start(dir: &Path) -> Result<Copier, ReportError> {
        let images = dir.join("img");
        let _ = std::fs::remove_dir_all(&images);
        std::fs::create_dir_all(&images).map_err(|e| io_error(&images, e))?;
        Ok(Copier {
            dir: dir.to_path_buf(),
            n: 0,
        })
    }

    fn copy(&mut self, from: &Path) -> Result<String, ReportError> {
        self.n += 1;
        let stem = from
            .file_stem()
            .map(|s| {
                s.to_string_lossy()
                    .replace(|c: char| !c.is_ascii_alphanumeric() && c != '-', "_")
            })
            .unwrap_or_default();
        let rel = format!("img/{:03}-{stem}.png", self.n);
        std::fs::copy(from, self.dir.join(&rel)).map_err(|source| ReportError::Copy {
            from: from.to_path_buf(),
            source,
        })?;
        Ok(rel)
    }
}

fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c if c.is_control() && c != '\n' && c != '\t' => {
                let _ = write!(out, "\\u{{{:04x}}}", c as u32);
            }
            c => out.push(c),
        }
    }
    out
}

fn head(html: &mut String, report: &Report, summary: &str, bad: bool) {
    let shard = report
        .shard
        .map(|s| format!(", shard {s}"))
        .unwrap_or_default();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>relief test: {summary}{shard}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n\
         <h1>relief test</h1>\n<p class=\"summary {class}\">{summary}{shard}</p>\n\
         <p class=\"meta\">Rendered with {renderer}, on {date}.</p>\n",
        summary = esc(summary),
        class = if bad { "bad" } else { "good" },
        renderer = esc(if report.renderer.is_empty() {
            "no renderer (nothing was drawn)"
        } else {
            &report.renderer
        }),
        date = today(),
    );
}

const CSS: &str = "body { font: 15px/1.4 system-ui, sans-serif; margin: 2em; color: #222; }
h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
.summary { font-size: 1.3em; font-weight: bold; }
.summary.bad { color: #b00; } .summary.good { color: #070; }
.meta { color: #666; }
.case { margin: 1.5em 0; }
pre { background: #f5f5f5; padding: .6em; white-space: pre-wrap; }
.triple { display: flex; gap: 1em; flex-wrap: wrap; }
figure { margin: 0; } figcaption { color: #555; font-size: .9em; }
.triple img { max-width: 300px; border: 1px solid #999; }
.grades { border-collapse: collapse; margin: 1em 0; }
.grades th, .grades td { border: 1px solid #ccc; padding: .3em .6em; text-align: left; vertical-align: top; }
.grades td.pass { background: #e6f4e6; } .grades td.fail { background: #fbe3e3; }
.thumbs img { width: 150px; border: 1px solid #ccc; margin: .2em; }
details { margin: .4em 0; } summary { cursor: pointer; }
";

fn failed_case(html: &mut String, case: &Case, copier: &mut Copier) -> Result<(), ReportError> {
    let _ = write!(
        html,
        "<section class=\"case failed\">\n<h3>FAIL {}</h3>\n<pre>{}</pre>\n",
        esc(&case.file),
        esc(&super::shown(&case.failures).join("\n"))
    );
    for shot in case.shots.iter().filter(|s| !s.passed) {
        failed_shot(html, shot, copier)?;
    }
    html.push_str("</section>\n");
    Ok(())
}

fn failed_shot(html: &mut String, shot: &Shot, copier: &mut Copier) -> Result<(), ReportError> {
    let _ = writeln!(html, "<h4>screenshot \"{}\"</h4>", esc(&shot.name));
    let tol = &shot.tolerance;
    match &shot.comparison {
        Some(c) => {
            let _ = writeln!(
                html,
                "<p>score {:.5} (at least {} to pass); {} of {} pixels off by more than {} \
                 ({:.3}%, at most {:.3}% to pass)</p>",
                c.score,
                tol.min_score,
                c.bad_pixels,
                c.total_pixels,
                tol.pixel_threshold,
                100.0 * c.bad_pixels as f64 / c.total_pixels.max(1) as f64,
                100.0 * tol.max_bad_fraction
            );
        }
        None => html.push_str("<p>nothing to compare with (see the lines above)</p>\n"),
    }
    html.push_str("<div class=\"triple\">\n");
    let panes = [
        ("golden", Some(&shot.golden).filter(|p| p.exists())),
        ("actual", shot.actual.as_ref()),
        ("diff", shot.diff.as_ref()),
    ];
    for (label, path) in panes {
        if let Some(path) = path {
            let rel = copier.copy(path)?;
            let _ = writeln!(
                html,
                "<figure><a href=\"{rel}\"><img src=\"{rel}\" alt=\"{label}\"></a>\
                 <figcaption>{label}</figcaption></figure>"
            );
        }
    }
    html.push_str("</div>\n");
    Ok(())
}

fn passed_case(html: &mut String, case: &Case, copier: &mut Copier) -> Result<(), ReportError> {
    let _ = write!(
        html,
        "<details class=\"case passed\">\n<summary>ok {} ({} screenshot(s), {:.2} s)</summary>\n\
         <div class=\"thumbs\">\n",
        esc(&case.file),
        case.screenshots,
        case.seconds
    );
    for shot in case.shots.iter().filter(|s| s.golden.exists()) {
        let rel = copier.copy(&shot.golden)?;
        let _ = writeln!(
            html,
            "<a href=\"{rel}\"><img src=\"{rel}\" alt=\"{}\" title=\"{}\"></a>",
            esc(&shot.name),
            esc(&shot.name)
        );
    }
    html.push_str("</div>\n</details>\n");
    Ok(())
}

/// Today's date (UTC), as YYYY-MM-DD.
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (y, m, d) = civil(secs as i64 / 86_400);
    format!("{y:04}-{m:02}-{d:02}")
}

/// Days since 1970-01-01 to (year, month, day) in the proleptic Gregorian calendar.
fn civil(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    #[test]
    fn civil_dates() {
        assert_eq!(super::civil(0), (1970, 1, 1));
        assert_eq!(super::civil(19_723), (2024, 1, 1));
        assert_eq!(super::civil(20_802), (2026, 12, 15));
        assert_eq!(super::civil(-1), (1969, 12, 31));
    }
}
