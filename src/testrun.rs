//! `relief test [PATH...]`: runs test scripts headless on one off-screen context. Each
//! script plays its timeline; every `screenshot(name)` is compared with
//! `golden/<script-stem>/<name>.png` beside the script, and every `assert` that fails, every
//! event that cannot run and every script that does not load is a failure with its line.

use crate::caption::CaptionPainter;
use crate::capture::golden;
use crate::capture::host::RenderHost;
use crate::capture::record::MAX_UNTIL_END;
use crate::capture::{render_captioned, Offscreen};
use crate::scene::Effect;
use crate::script::player::{Cue, Player};
use crate::textures::TextureImage;
use crate::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The frame size when a test script does not call `size(w, h)`.
pub const DEFAULT_SIZE: (u32, u32) = (900, 600);

pub struct Options {
    /// The workspace whose shaders/, scripts/ and textures/ the tests use.
    pub root: PathBuf,
    /// Write missing or differing goldens instead of failing.
    pub bless: bool,
}

/// One test script's outcome.
#[derive(Debug, Default)]
pub struct Case {
    pub file: String,
    pub screenshots: usize,
    pub blessed: usize,
    pub failures: Vec<String>,
    pub seconds: f64,
}

#[derive(Debug, Default)]
pub struct Report {
    pub cases: Vec<Case>,
}

impl Report {
    pub fn passed(&self) -> usize {
        self.cases.iter().filter(|c| c.failures.is_empty()).count()
    }

    pub fn failed(&self) -> usize {
        self.cases.len() - self.passed()
    }

    /// The closing line.
    pub fn summary(&self) -> String {
        format!("{} passed, {} failed", self.passed(), self.failed())
    }
}

/// The test scripts that `paths` name: files as given, folders' `*.rhai` sorted by name.
pub fn collect(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut scripts = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| format!("{}: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "rhai") && f.is_file())
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(format!(
                    "{}: no test scripts (*.rhai) in this folder",
                    p.display()
                ));
            }
            scripts.extend(found);
        } else if p.is_file() {
            scripts.push(p.clone());
        } else {
            return Err(format!("{}: no such test script or folder", p.display()));
        }
    }
    Ok(scripts)
}

/// Where a script's goldens live: `golden/<stem>/` in its own folder.
pub fn golden_dir(script: &Path) -> PathBuf {
    let stem = script
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    script
        .parent()
        .unwrap_or(Path::new("."))
        .join("golden")
        .join(stem)
}

/// Runs every script; `progress` gets one line per finished script.
pub fn run(
    scripts: &[PathBuf],
    opts: &Options,
    progress: &mut dyn FnMut(&Case),
) -> Result<Report, String> {
    let workspace = Workspace::open(&opts.root).map_err(|e| e.to_string())?;
    let (images, bad) = workspace.load_textures();
    for e in bad {
        eprintln!("relief: {e} (skipped; the other textures stay)");
    }
    let mut offscreen: Option<(Offscreen, CaptionPainter)> = None;
    let mut report = Report::default();
    for script in scripts {
        let started = Instant::now();
        let mut case = Case {
            file: crate::paths::shown(script),
            ..Case::default()
        };
        if let Err(e) = run_one(&workspace, script, &images, &mut offscreen, opts, &mut case) {
            case.failures.push(e);
        }
        case.seconds = started.elapsed().as_secs_f64();
        progress(&case);
        report.cases.push(case);
    }
    Ok(report)
}

fn run_one(
    base: &Workspace,
    script: &Path,
    images: &[TextureImage],
    offscreen: &mut Option<(Offscreen, CaptionPainter)>,
    opts: &Options,
    case: &mut Case,
) -> Result<(), String> {
    let mut workspace = base.clone().with_script(Some(script.to_path_buf()));
    let set = workspace.load_scripts().map_err(|e| e.to_string())?;
    // One context for the whole run: each script only rebuilds what its surfaces change.
    match offscreen {
        Some((o, _)) => {
            o.renderer
                .refresh_shaders(&o.headless.gpu, &workspace, false)
                .map_err(|e| e.to_string())?;
        }
        None => {
            let (o, refused) = Offscreen::new(&workspace, images).map_err(|e| e.to_string())?;
            for e in refused {
                eprintln!("relief: {e} (skipped)");
            }
            let captions = CaptionPainter::new(o.gpu())?;
            *offscreen = Some((o, captions));
        }
    }
    let Some((o, captions)) = offscreen.as_mut() else {
        return Err("no off-screen context".into());
    };
    let (w, h) = set.size().unwrap_or(DEFAULT_SIZE);
    let mut scene = set.scene(w, h, o.renderer.texture_count());
    let mut player = Player::new(&set);
    if !player.has_checks() {
        return Err(format!(
            "{}: nothing to check: a test script calls screenshot(name) or assert(cond, message)",
            script.display()
        ));
    }
    let gpu = o.gpu();
    let renderer = &o.renderer;
    let mut host = RenderHost::new(gpu, renderer, &set, images);
    let goldens = golden_dir(script);
    let stem = script
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let mut taken: Vec<String> = Vec::new();
    let mut failed: Option<String> = None;
    // Until the timeline ends, as it plays: closures may schedule past the first end.
    while !player.finished() {
        if player.now() > MAX_UNTIL_END {
            return Err(format!(
                "{}: the timeline is still going after {MAX_UNTIL_END} s (does a closure keep scheduling itself?)",
                script.display()
            ));
        }
        let end = player.end();
        let going = player.advance_each(&set, &mut scene, end, Some(&mut host), &mut |now, lines, cue| {
            match cue {
                Cue::Screenshot { name, tolerance, .. } => {
                    if taken.contains(&name) {
                        case.failures.push(format!(
                            "{}: screenshot({name:?}) is taken twice in one run; give each a name of its own",
                            script.display()
                        ));
                        return true;
                    }
                    taken.push(name.clone());
                    case.screenshots += 1;
                    let img = match render_captioned(gpu, renderer, now, captions, lines) {
                        Ok(img) => img,
                        Err(e) => {
                            failed = Some(e.to_string());
                            return false;
                        }
                    };
                    let golden = goldens.join(format!("{name}.png"));
                    let existed = golden.exists();
                    match golden::check(&img, &golden, &format!("{stem}/{name}"), &tolerance, opts.bless) {
                        Ok(_) if opts.bless && !existed => case.blessed += 1,
                        Ok(_) => {}
                        Err(e) => case.failures.push(format!("{e} [{}]", gpu.info())),
                    }
                    true
                }
                Cue::Failure(e) | Cue::Error(e) => {
                    case.failures.push(e.to_string());
                    true
                }
                // q stops the timeline: nothing after it runs.
                Cue::Effect(Effect::Quit) => false,
                Cue::Effect(_) => true,
            }
        });
        if let Some(e) = failed {
            return Err(e);
        }
        if !going {
            break;
        }
    }
    Ok(())
}

fn xml_escape(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '&' => "&amp;".to_string(),
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '"' => "&quot;".to_string(),
            '\'' => "&apos;".to_string(),
            c if (c as u32) < 0x20 && !matches!(c, '\n' | '\t' | '\r') => {
                format!("&#{};", c as u32)
            }
            c => c.to_string(),
        })
        .collect()
}

/// The report as JUnit XML: one test case per script, its failures in one element.
pub fn junit(report: &Report) -> String {
    let total: f64 = report.cases.iter().map(|c| c.seconds).sum();
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str(&format!(
        "<testsuites tests=\"{n}\" failures=\"{f}\" time=\"{total:.3}\">\n  <testsuite name=\"relief test\" tests=\"{n}\" failures=\"{f}\" errors=\"0\" time=\"{total:.3}\">\n",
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
    fn goldens_live_beside_the_script() {
        assert_eq!(
            golden_dir(Path::new("tests/scenes/e1_tess.rhai")),
            PathBuf::from("tests/scenes/golden/e1_tess")
        );
        assert!(collect(&[PathBuf::from("/nonexistent/x.rhai")])
            .unwrap_err()
            .contains("no such test script"));
    }
}
