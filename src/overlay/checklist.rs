//! The checklist panel (F2): each requirement of the workspace's checks with ✓ or ✗, its
//! points and the lines of its failure (wrapped to the panel's width), the total, and the
//! run in progress ([`crate::checklist`] runs them).

use crate::panels::State;
use egui::{Align2, Color32, RichText};

const PASS: Color32 = Color32::from_rgb(120, 220, 130);
const FAIL: Color32 = Color32::from_rgb(255, 120, 110);
/// Logical points: the panel keeps one width, so its place at the right edge holds while
/// its lines change.
const WIDTH: f32 = 420.0;
/// Logical points: a failure's lines start under the requirement's title.
const INDENT: f32 = 18.0;
/// Logical points of the window's height that the list leaves to the panel's other lines
/// and margins.
const RESERVED: f32 = 100.0;

pub(super) fn window(ctx: &egui::Context, state: &State) {
    egui::Area::new(egui::Id::unique("relief-checklist"))
        .anchor(Align2::RIGHT_TOP, [-8.0, 8.0])
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .fill(Color32::from_black_alpha(225))
                .show(ui, |ui| {
                    ui.set_width(WIDTH);
                    header(ui, state);
                    // The lines scroll (the mouse wheel over the panel) rather than run
                    // off the window's bottom.
                    let tall = ctx.content_rect().height() - RESERVED;
                    egui::ScrollArea::vertical()
                        .max_height(tall.max(RESERVED))
                        .min_scrolled_height(tall.max(RESERVED))
                        .auto_shrink([false, true])
                        .show(ui, |ui| list(ui, state));
                    ui.label(RichText::new("F2 hides this").small());
                });
        });
}

/// The total, the run's state and the note.
fn header(ui: &mut egui::Ui, state: &State) {
    let heading = match (&state.results, state.broken) {
        (Some(r), None) => format!("checks   {} of {} points", r.earned, r.max),
        (Some(r), Some(_)) => format!(
            "checks   {} of {} points at the last good save",
            r.earned, r.max
        ),
        (None, _) => "checks".to_string(),
    };
    ui.label(RichText::new(heading).strong().monospace());
    if let Some(broken) = state.broken {
        ui.add(egui::Label::new(RichText::new(broken.status()).monospace().color(FAIL)).wrap());
        return note(ui, state);
    }
    match state.running {
        Some((done, total)) => ui.label(
            RichText::new(format!("checking… {done} of {total} scripts"))
                .monospace()
                .weak(),
        ),
        None => match &state.results {
            Some(r) => ui.label(
                RichText::new(format!("up to date ({:.1} s after the save)", r.seconds))
                    .monospace()
                    .weak(),
            ),
            None => ui.label(RichText::new("not run yet").monospace().weak()),
        },
    };
    note(ui, state);
}

fn note(ui: &mut egui::Ui, state: &State) {
    if let Some(note) = &state.note {
        ui.label(RichText::new(note).monospace());
    }
}

/// Each requirement and its failure's lines.
fn list(ui: &mut egui::Ui, state: &State) {
    let Some(results) = &state.results else {
        return;
    };
    for item in &results.items {
        let points = if item.passed {
            format!("{}/{}", item.points, item.points)
        } else {
            format!("0/{}", item.points)
        };
        let text = format!("{:<4}{points:>6}  {}", item.id, item.title);
        row(ui, item.passed, &text);
        failures(ui, &item.failures);
    }
    for (file, lines) in &results.unlisted {
        row(ui, lines.is_empty(), &format!("{file} (no requirement)"));
        failures(ui, lines);
    }
}

/// A failing requirement's lines under its row, indented, each wrapped to the panel's width
/// (a line is a sentence to read whole: a hint at its end must not be cut off).
fn failures(ui: &mut egui::Ui, lines: &[String]) {
    if lines.is_empty() {
        return;
    }
    ui.horizontal_top(|ui| {
        ui.add_space(INDENT);
        ui.vertical(|ui| {
            for line in lines {
                let text = RichText::new(line).small().color(FAIL);
                ui.add(egui::Label::new(text).wrap());
            }
        });
    });
}

/// ✓ or ✗ (drawn: egui's built-in fonts have neither glyph) and `text`, cut to the panel.
fn row(ui: &mut egui::Ui, passed: bool, text: &str) {
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
        let r = rect.shrink(2.0);
        let at = |x: f32, y: f32| r.min + egui::vec2(x * r.width(), y * r.height());
        let painter = ui.painter();
        if passed {
            let stroke = egui::Stroke::new(2.0, PASS);
            painter.line_segment([at(0.0, 0.55), at(0.35, 0.9)], stroke);
            painter.line_segment([at(0.35, 0.9), at(1.0, 0.1)], stroke);
        } else {
            let stroke = egui::Stroke::new(2.0, FAIL);
            painter.line_segment([at(0.1, 0.1), at(0.9, 0.9)], stroke);
            painter.line_segment([at(0.9, 0.1), at(0.1, 0.9)], stroke);
        }
        ui.add(egui::Label::new(RichText::new(text).monospace()).truncate());
    });
}
