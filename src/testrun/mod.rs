//! `relief test [PATH...]`: runs test scripts headless on one off-screen context. Each
//! script plays its timeline; every `screenshot(name)` is compared with
//! `golden/<script-stem>/<name>.png` beside the script, and every `assert` that fails, every
//! event that cannot run and every script that does not load is a failure with its line. A
//! script checks something only if a screenshot was compared or an assert ran. The keys
//! that ask the program act as in the window: `v` re-reads the workspace, F12 saves the frame.

mod junit;
pub use junit::junit;

use crate::caption::CaptionPainter;
use crate::capture::golden;
use crate::capture::host::RenderHost;
use crate::capture::record::MAX_UNTIL_END;
use crate::capture::{render_captioned, render_frame, Offscreen};
use crate::live::Live;
use crate::render::Output;
use crate::scene::{Command, Effect, Scene};
use crate::script::player::{Cue, Player};
use crate::textures::TextureImage;
use crate::workspace::Workspace;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The frame size when a test script does not call `size(w, h)`.
pub const DEFAULT_SIZE: (u32, u32) = (900, 600);

#[derive(Clone, Debug)]
pub struct Options {
    /// The workspace whose shaders/, scripts/ and textures/ the tests use.
    pub root: PathBuf,
    /// Write missing or differing goldens instead of failing.
    pub bless: bool,
    /// Where the runner writes, under `<script-stem>/`: a failing comparison's
    /// `<name>.actual.png` and `<name>.diff.png`, and the frames F12 saves (`relief-NNN.png`).
    pub out_dir: PathBuf,
}

impl Options {
    /// The workspace `root`, no blessing, writing into `target/relief-test/`.
    pub fn new(root: impl Into<PathBuf>) -> Options {
        Options {
            root: root.into(),
            bless: false,
            out_dir: golden::failure_dir(),
        }
    }
}

/// One test script's outcome.
#[derive(Debug, Default)]
pub struct Case {
    pub file: String,
    pub screenshots: usize,
    pub blessed: usize,
    pub failures: Vec<String>,
    pub seconds: f64,
    /// The frames F12 saved.
    pub saved: Vec<PathBuf>,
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

/// Runs every script on one [`Runner`]; `progress` gets each case as it finishes.
pub fn run(
    scripts: &[PathBuf],
    opts: &Options,
    progress: &mut dyn FnMut(&Case),
) -> Result<Report, String> {
    let mut runner = Runner::new(opts.clone())?;
    let mut report = Report::default();
    for script in scripts {
        let case = runner.run_one(script);
        progress(&case);
        report.cases.push(case);
    }
    Ok(report)
}

/// Runs test scripts one at a time on one off-screen context, made for the first script.
/// Before each script the workspace's shaders are read again and what changed is rebuilt, so
/// a caller may edit the workspace between scripts (the mutation tests do).
pub struct Runner {
    opts: Options,
    workspace: Workspace,
    images: Vec<TextureImage>,
    offscreen: Option<(Offscreen, CaptionPainter)>,
}

impl Runner {
    pub fn new(opts: Options) -> Result<Runner, String> {
        let workspace = Workspace::open(&opts.root).map_err(|e| e.to_string())?;
        let (images, bad) = workspace.load_textures();
        for e in bad {
            eprintln!("relief: {e} (skipped; the other textures stay)");
        }
        Ok(Runner {
            opts,
            workspace,
            images,
            offscreen: None,
        })
    }

    /// Plays one script and says how it went.
    pub fn run_one(&mut self, script: &Path) -> Case {
        self.run_observed(script, &mut |_| {})
    }

    /// [`Runner::run_one`], handing `observe` each effect a key asks for (v, F1, F9, F12, q)
    /// just before the runner acts on it: a test can change the workspace on disk there.
    pub fn run_observed(&mut self, script: &Path, observe: &mut dyn FnMut(Effect)) -> Case {
        let started = Instant::now();
        let mut case = Case {
            file: crate::paths::shown(script),
            ..Case::default()
        };
        if let Err(e) = self.play(script, &mut case, observe) {
            case.failures.push(e);
        }
        case.seconds = started.elapsed().as_secs_f64();
        case
    }

    fn play(
        &mut self,
        script: &Path,
        case: &mut Case,
        observe: &mut dyn FnMut(Effect),
    ) -> Result<(), String> {
        let mut workspace = self
            .workspace
            .clone()
            .with_script(Some(script.to_path_buf()));
        let set = workspace.load_scripts().map_err(|e| e.to_string())?;
        // One context for the whole run: each script only rebuilds what its surfaces change.
        match &mut self.offscreen {
            Some((o, _)) => {
                o.renderer
                    .refresh_shaders(&o.headless.gpu, &workspace, false)
                    .map_err(|e| e.to_string())?;
            }
            None => {
                let (o, refused) =
                    Offscreen::new(&workspace, &self.images).map_err(|e| e.to_string())?;
                for e in refused {
                    eprintln!("relief: {e} (skipped)");
                }
                let captions = CaptionPainter::new(o.gpu())?;
                self.offscreen = Some((o, captions));
            }
        }
        let Some((o, captions)) = self.offscreen.as_mut() else {
            return Err("no off-screen context".into());
        };
        let mut live = Live::new(&workspace, &o.renderer);
        let (w, h) = set.size().unwrap_or(DEFAULT_SIZE);
        let mut scene = set.scene(w, h, o.renderer.texture_count());
        let mut player = Player::new(&set);
        let goldens = golden_dir(script);
        let stem = script
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let out = self.opts.out_dir.join(&stem);
        let mut taken: Vec<String> = Vec::new();
        let mut quit = false;
        // Until the timeline ends, as it plays: closures may schedule past the first end.
        while !player.finished() && !quit {
            if player.now() > MAX_UNTIL_END {
                return Err(format!(
                    "{}: the timeline is still going after {MAX_UNTIL_END} s (does a closure keep scheduling itself?)",
                    script.display()
                ));
            }
            let end = player.end();
            // Each cue with the scene and captions of its moment. Playing stops after a reload
            // (what follows must see the re-read workspace) and a quit (nothing follows).
            let mut cues: Vec<(Scene, Vec<String>, Cue)> = Vec::new();
            {
                let mut host = RenderHost::new(o.gpu(), &o.renderer, &set, &self.images);
                player.advance_each(
                    &set,
                    &mut scene,
                    end,
                    Some(&mut host),
                    &mut |now, lines, cue| {
                        let stop = matches!(cue, Cue::Effect(Effect::Reload | Effect::Quit));
                        cues.push((
                            now.clone(),
                            lines.iter().map(|l| l.to_string()).collect(),
                            cue,
                        ));
                        !stop
                    },
                );
            }
            for (now, lines, cue) in cues {
                match cue {
                    Cue::Screenshot {
                        name, tolerance, ..
                    } => {
                        if taken.contains(&name) {
                            case.failures.push(format!(
                                "{}: screenshot({name:?}) is taken twice in one run; give each a name of its own",
                                script.display()
                            ));
                            continue;
                        }
                        taken.push(name.clone());
                        case.screenshots += 1;
                        let lines: Vec<&str> = lines.iter().map(String::as_str).collect();
                        let img = render_captioned(o.gpu(), &o.renderer, &now, captions, &lines)
                            .map_err(|e| e.to_string())?;
                        let golden = goldens.join(format!("{name}.png"));
                        let existed = golden.exists();
                        let named = format!("{stem}/{name}");
                        let bless = self.opts.bless;
                        match golden::check(
                            &img,
                            &golden,
                            &named,
                            &tolerance,
                            bless,
                            &self.opts.out_dir,
                        ) {
                            Ok(_) if bless && !existed => case.blessed += 1,
                            Ok(_) => {}
                            Err(e) => case.failures.push(format!("{e} [{}]", o.gpu().info())),
                        }
                    }
                    Cue::Failure(e) | Cue::Error(e) => case.failures.push(e.to_string()),
                    Cue::Effect(effect) => {
                        observe(effect);
                        match effect {
                            // q stops the timeline: nothing after it runs.
                            Effect::Quit => quit = true,
                            Effect::Reload => {
                                let outcome =
                                    live.force(&o.headless.gpu, &mut o.renderer, &mut workspace);
                                if outcome.textures_changed {
                                    // The CPU copies that height() samples follow the GPU's.
                                    self.images = workspace.load_textures().0;
                                }
                                apply_reload(&mut scene, outcome, o.renderer.texture_count());
                                let status = &live.status;
                                let errors = status.script_errors.iter();
                                let errors = errors.chain(&status.shader_errors);
                                let errors = errors.chain(&status.texture_errors);
                                case.failures.extend(errors.map(|e| format!("v: {e}")));
                            }
                            Effect::Screenshot => {
                                let path =
                                    out.join(format!("relief-{:03}.png", case.saved.len() + 1));
                                let saved = std::fs::create_dir_all(&out)
                                    .map_err(|e| format!("{}: {e}", out.display()))
                                    .and_then(|()| {
                                        render_frame(o.gpu(), &o.renderer, &now, Output::Color)
                                            .map_err(|e| e.to_string())
                                    })
                                    .and_then(|frame| frame.save(&path).map_err(|e| e.to_string()));
                                match saved {
                                    Ok(()) => case.saved.push(path),
                                    Err(e) => case.failures.push(format!("F12: {e}")),
                                }
                            }
                            // The HUD and recording are the window's.
                            Effect::ToggleHud | Effect::Record | Effect::None => {}
                        }
                    }
                }
            }
        }
        if case.screenshots == 0 && player.asserts_run() == 0 {
            return Err(format!(
                "{}: nothing to check: a test script calls screenshot(name) or assert(cond, message)",
                script.display()
            ));
        }
        Ok(())
    }
}

/// What a good reload changes in the scene, as in the window: the texture count, the `f`
/// cycle, the params and the bound keys.
fn apply_reload(scene: &mut Scene, outcome: crate::live::Outcome, textures: usize) {
    if outcome.textures_changed {
        scene.apply(Command::TextureCount(textures));
    }
    if let Some(names) = outcome.surfaces {
        scene.apply(Command::Surfaces(names));
    }
    if let Some(params) = outcome.params {
        scene.apply(Command::Params(params));
    }
    if let Some(keys) = outcome.bindings {
        scene.apply(Command::Bindings(keys));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
