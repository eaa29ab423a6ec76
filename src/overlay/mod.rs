//! The window's overlay (egui): the shader-error panel, shown whenever the live build has
//! errors, the F1 HUD with the scene state and reload figures, the F2 checklist
//! (`checklist`) and the F3 step list (`steps`). Shots and recordings never contain the panels. The timeline's captions are not the overlay's: they are part of the
//! frame the session draws ([`crate::caption`]), in the window as in every shot.

mod checklist;
mod steps;

use crate::gpu::Gpu;
use crate::panels::Status;
use crate::scene::{tess, Scene, TessMode, View};
use egui::{Align2, Color32, RichText};
use winit::event::WindowEvent;
use winit::window::Window;

/// What a painted overlay asks of the app.
#[derive(Default)]
pub struct Painted {
    /// egui wants another frame soon (a new panel is sized on its first pass).
    pub repaint: bool,
    /// Param sliders the user moved: (name, new value).
    pub changes: Vec<(String, f64)>,
}

pub struct Overlay {
    ctx: egui::Context,
    state: egui_winit::State,
    painter: egui_glow::Painter,
    /// Keeps the context alive until the painter is destroyed (in `Drop`).
    _gpu: Gpu,
    pub hud: bool,
    /// F2: the checklist panel is shown.
    pub checklist: bool,
    /// F3: the step list is shown.
    pub steps: bool,
}

/// Which of the panels the keys toggle are shown (F1, F2, F3): full screen hides them and
/// puts them back.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Shown {
    pub hud: bool,
    pub checklist: bool,
    pub steps: bool,
}

/// What the HUD shows besides the scene.
pub struct Figures<'a> {
    pub status: &'a Status,
    /// Swap to swap, smoothed (None before the second frame).
    pub frame_ms: Option<f64>,
    /// The frames a second the window's frames are held to (None: unpaced).
    pub pace_hz: Option<f64>,
    /// The CPU's part of the last frame, before the swap.
    pub cpu_ms: f64,
    /// The GPU's counters of a recent frame (None: not back yet, or no timer queries).
    pub gpu: Option<crate::gpu::query::FrameStats>,
    pub texture_names: &'a [String],
    pub workspace: &'a str,
    /// The live checklist, once F2 started it.
    pub checklist: Option<&'a crate::panels::State>,
    /// The timeline's steps, while F3 shows them.
    pub steps: Option<&'a crate::panels::Steps>,
}

/// egui's painter could not start on the window's context.
#[derive(Debug, thiserror::Error)]
#[error("overlay: {0}")]
pub struct OverlayError(#[source] pub egui_glow::PainterError);

impl Overlay {
    pub fn new(gpu: &Gpu, window: &Window) -> Result<Overlay, OverlayError> {
        let ctx = egui::Context::default();
        let state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let painter =
            egui_glow::Painter::new(gpu.shared_context(), "", None, false).map_err(OverlayError)?;
        Ok(Overlay {
            ctx,
            state,
            painter,
            _gpu: gpu.clone(),
            hud: false,
            checklist: false,
            steps: false,
        })
    }

    /// Hides the panels the keys toggle, and says which were shown.
    pub fn hide_panels(&mut self) -> Shown {
        let shown = Shown {
            hud: self.hud,
            checklist: self.checklist,
            steps: self.steps,
        };
        self.show_panels(Shown::default());
        shown
    }

    pub fn show_panels(&mut self, shown: Shown) {
        self.hud = shown.hud;
        self.checklist = shown.checklist;
        self.steps = shown.steps;
    }

    /// Feeds a window event to egui; true when egui used it (a slider being dragged), so the
    /// scene should not also see it (the window asks this of mouse events only).
    pub fn on_event(&mut self, window: &Window, event: &WindowEvent) -> bool {
        self.state.on_window_event(window, event).consumed
    }

    /// Draws the overlay over the current frame in the window's framebuffer.
    pub fn paint(
        &mut self,
        window: &Window,
        size: (u32, u32),
        scene: &Scene,
        figures: &Figures,
    ) -> Painted {
        let st = figures.status;
        let quiet = st.shader_errors.is_empty()
            && st.texture_errors.is_empty()
            && st.script_errors.is_empty()
            && st.step_error.is_none();
        let checks = figures.checklist.filter(|_| self.checklist);
        let steps = figures.steps.filter(|_| self.steps);
        if !self.hud && quiet && checks.is_none() && steps.is_none() {
            return Painted::default();
        }
        let input = self.state.take_egui_input(window);
        let hud = self.hud;
        let mut changes = Vec::new();
        let output = self.ctx.run_pass(input, |ctx| {
            if hud {
                hud_window(ctx, scene, figures, &mut changes);
            }
            if let Some(state) = checks {
                checklist::window(ctx, state);
            }
            if let Some(list) = steps {
                steps::window(ctx, list);
            }
            errors_window(ctx, figures.status);
        });
        self.state
            .handle_platform_output(window, output.platform_output);
        let ppp = output.pixels_per_point;
        let primitives = self.ctx.tessellate(output.shapes, ppp);
        let mut textures = output.textures_delta;
        self.painter
            .paint_and_update_textures([size.0, size.1], ppp, &primitives, &mut textures);
        let repaint = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .is_some_and(|v| v.repaint_delay.is_zero());
        Painted { repaint, changes }
    }
}

impl Drop for Overlay {
    fn drop(&mut self) {
        self.painter.destroy();
    }
}

fn hud_window(ctx: &egui::Context, scene: &Scene, f: &Figures, changes: &mut Vec<(String, f64)>) {
    egui::Area::new(egui::Id::unique("relief-hud"))
        .anchor(Align2::LEFT_TOP, [8.0, 8.0])
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                for line in scene_lines(scene, f).into_iter().chain(figure_lines(f)) {
                    ui.label(RichText::new(line).monospace());
                }
                if scene.view == View::Heat {
                    heat_legend(ui);
                }
                sliders(ui, scene, changes);
                ui.label(RichText::new("F1 hides this").small());
            });
        });
}

/// The HUD's lines of the scene: what is drawn and how.
fn scene_lines(scene: &Scene, f: &Figures) -> Vec<String> {
    let texture = |i: usize| match i {
        0 => "none".to_string(),
        i => f
            .texture_names
            .get(i - 1)
            .map(|n| format!("{i} {}", n.rsplit('/').next().unwrap_or(n)))
            .unwrap_or_else(|| i.to_string()),
    };
    let function = scene
        .function_names
        .get(scene.function)
        .map_or("?", String::as_str);
    vec![
        format!("function    {} {function}", scene.function),
        format!(
            "displace    {}{}",
            texture(scene.displace_texture),
            if scene.displace { "" } else { " (z off)" }
        ),
        format!("colour      {}", texture(scene.color_texture)),
        tessellation_line(scene),
        format!("facteurZ    {:.2}", scene.z_scale),
        format!(
            "lights      {}, light {} selected, local viewer {}",
            if scene.light_positional {
                "positional"
            } else {
                "directional"
            },
            scene.light,
            if scene.local_viewer { "on" } else { "off" }
        ),
        format!("stereo      {}", scene.stereo.name()),
        format!("view        {}", View::NAMES[scene.view as usize]),
        format!(
            "compare     {} (r: yours, reference, difference)",
            scene.compare.name()
        ),
    ]
}

/// The HUD's lines of the figures: frame and GPU times, triangles, the builds.
fn figure_lines(f: &Figures) -> Vec<String> {
    vec![
        format!(
            "frame       {} swap to swap{}, cpu {:.1} ms",
            f.frame_ms.map_or("-".into(), |ms| format!("{ms:.1} ms")),
            f.pace_hz
                .map_or(String::new(), |hz| format!(" (paced to {hz:.0} Hz)")),
            f.cpu_ms
        ),
        match f.gpu {
            Some(g) => format!(
                "gpu         surface {:.2} ms, deco {:.2} ms, overlay {:.2} ms",
                g.surface_ms, g.deco_ms, g.overlay_ms
            ),
            None => "gpu         n/a".to_string(),
        },
        match f.gpu {
            Some(g) => format!("triangles   {}", g.primitives),
            None => "triangles   n/a".to_string(),
        },
        compile_line(f.status),
        format!(
            "reload      {} ({} builds, watching {})",
            if f.status.shader_errors.is_empty() {
                "ok"
            } else {
                "ERROR"
            },
            f.status.compiles,
            f.workspace
        ),
    ]
}

/// A slider per script param; a moved one goes into `changes`.
fn sliders(ui: &mut egui::Ui, scene: &Scene, changes: &mut Vec<(String, f64)>) {
    for p in &scene.params {
        let mut v = p.value;
        if ui
            .add(egui::Slider::new(&mut v, p.min..=p.max).text(&p.name))
            .changed()
        {
            changes.push((p.name.clone(), v));
        }
    }
}

/// The levels as the key table sets them: fixed inner/outer, adaptive with its target edge
/// length, or deviation with its chord tolerance; and the patch grid.
fn tessellation_line(scene: &Scene) -> String {
    let n = scene.patches;
    let grid = if n == 1 {
        "1 patch".to_string()
    } else {
        format!("{n}×{n} patches")
    };
    match scene.tess_mode {
        TessMode::Fixed => format!(
            "tessellation fixed, inner {} outer {}, {grid}",
            scene.tess_inner, scene.tess_outer
        ),
        TessMode::Adaptive => format!(
            "tessellation adaptive, {} px per edge, {grid}",
            scene.tess_pixels
        ),
        TessMode::Deviation => format!(
            "tessellation deviation, chords within {} px, {grid}",
            scene.tess_deviation
        ),
    }
}

/// The heat view's legend: the ramp that heat.frag paints, with the areas at its ends and
/// middle (the same numbers, from scene::tess).
fn heat_legend(ui: &mut egui::Ui) {
    let (lo, hi) = tess::HEAT_RANGE_LOG2;
    ui.label(RichText::new("heat        triangle area on screen").monospace());
    let (rect, _) = ui.allocate_exact_size(egui::vec2(240.0, 14.0), egui::Sense::hover());
    crate::caption::paint_ramp(ui.painter(), rect, 48);
    let px2 = |l: f32| {
        let a = 2f32.powf(l);
        if a < 1.0 {
            format!("{a}")
        } else {
            format!("{a:.0}")
        }
    };
    let (labels, _) = ui.allocate_exact_size(egui::vec2(240.0, 14.0), egui::Sense::hover());
    let font = egui::FontId::monospace(11.0);
    let color = ui.visuals().text_color();
    for (x, align, text) in [
        (labels.left(), Align2::LEFT_TOP, format!("≥{} px²", px2(hi))),
        (labels.center().x, Align2::CENTER_TOP, px2((lo + hi) / 2.0)),
        (
            labels.right(),
            Align2::RIGHT_TOP,
            format!("≤{} px²", px2(lo)),
        ),
    ] {
        ui.painter().text(
            egui::pos2(x, labels.top()),
            align,
            text,
            font.clone(),
            color,
        );
    }
}

/// The HUD's compile line: the save building in the background and for how long, else the
/// last build's time.
fn compile_line(status: &Status) -> String {
    match &status.compiling {
        Some((what, time)) => format!("compiling {what}… {:.1} s", time.as_secs_f64()),
        None => format!(
            "compile     {}",
            status
                .last_compile_ms
                .map_or("-".into(), |ms| format!("{ms:.1} ms"))
        ),
    }
}

fn errors_window(ctx: &egui::Context, status: &Status) {
    if status.shader_errors.is_empty()
        && status.texture_errors.is_empty()
        && status.script_errors.is_empty()
        && status.step_error.is_none()
    {
        return;
    }
    egui::Area::new(egui::Id::unique("relief-errors"))
        .anchor(Align2::LEFT_BOTTOM, [8.0, -8.0])
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .fill(Color32::from_black_alpha(220))
                .show(ui, |ui| {
                    if !status.shader_errors.is_empty() {
                        ui.label(
                            RichText::new("shader error: the last good program stays on screen")
                                .strong(),
                        );
                    }
                    if !status.script_errors.is_empty() {
                        ui.label(
                            RichText::new("script error: the last good scripts stay").strong(),
                        );
                    }
                    for line in status
                        .script_errors
                        .iter()
                        .chain(&status.shader_errors)
                        .chain(&status.texture_errors)
                        .chain(&status.step_error)
                    {
                        ui.label(
                            RichText::new(line)
                                .monospace()
                                .color(Color32::from_rgb(255, 120, 110)),
                        );
                    }
                });
        });
}

#[cfg(test)]
mod tests {
    use super::{compile_line, Status};
    use std::time::Duration;

    #[test]
    fn the_hud_says_what_is_compiling_and_for_how_long() {
        let mut status = Status {
            last_compile_ms: Some(57.94),
            ..Status::default()
        };
        assert_eq!(compile_line(&status), "compile     57.9 ms");
        status.compiling = Some(("surface.frag".into(), Duration::from_millis(2449)));
        assert_eq!(compile_line(&status), "compiling surface.frag… 2.4 s");
    }
}
