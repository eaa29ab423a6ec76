//! The step list (F3): the timeline's steps in the order of the play, each with its moment,
//! the one the play is in marked, the holds named, and whether the play waits at the
//! current one (the window fills in [`Steps`] from its session).

use crate::panels::Steps;
use egui::{Align2, Color32, RichText};

const CURRENT: Color32 = Color32::from_rgb(255, 210, 90);
/// Logical points: one width, so the panel's place at the right edge holds as the marks move.
const WIDTH: f32 = 300.0;

pub(super) fn window(ctx: &egui::Context, steps: &Steps) {
    egui::Area::new(egui::Id::unique("relief-steps"))
        .anchor(Align2::RIGHT_BOTTOM, [-8.0, -8.0])
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .fill(Color32::from_black_alpha(225))
                .show(ui, |ui| {
                    ui.set_width(WIDTH);
                    ui.label(RichText::new(heading(steps)).strong().monospace());
                    for line in lines(steps) {
                        let text = RichText::new(line.text).monospace();
                        let text = if line.current {
                            text.color(CURRENT).strong()
                        } else {
                            text
                        };
                        ui.add(egui::Label::new(text).truncate());
                    }
                    ui.label(RichText::new("] next  [ back  \\ first  F3 hides this").small());
                });
        });
}

fn heading(steps: &Steps) -> String {
    let n = steps.steps.len();
    match steps.steps.iter().position(|s| s.current) {
        Some(i) if steps.held => format!("steps   {} of {n}, held: ] goes on", i + 1),
        Some(i) => format!("steps   {} of {n}", i + 1),
        None => format!("steps   {n}, none begun yet"),
    }
}

struct Line {
    text: String,
    current: bool,
}

/// A line per step: the mark of the current one, its number, its moment, its title, and
/// "hold" where the play waits.
fn lines(steps: &Steps) -> Vec<Line> {
    steps
        .steps
        .iter()
        .enumerate()
        .map(|(i, s)| Line {
            text: format!(
                "{} {:>2} {:>7.2} s  {}{}",
                if s.current { ">" } else { " " },
                i + 1,
                s.t,
                s.title,
                if s.hold { "  (hold)" } else { "" }
            ),
            current: s.current,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::panels::Step;

    #[test]
    fn the_list_marks_the_current_step_and_says_it_holds() {
        let step = |title: &str, t, hold, current| Step {
            title: title.into(),
            t,
            hold,
            current,
        };
        let mut steps = Steps {
            steps: vec![
                step("Flat", 0.0, true, false),
                step("Wire", 2.5, true, true),
            ],
            held: true,
        };
        assert_eq!(heading(&steps), "steps   2 of 2, held: ] goes on");
        let text: Vec<String> = lines(&steps).into_iter().map(|l| l.text).collect();
        assert_eq!(
            text,
            [
                "   1    0.00 s  Flat  (hold)",
                ">  2    2.50 s  Wire  (hold)"
            ]
        );
        steps.held = false;
        assert_eq!(heading(&steps), "steps   2 of 2");
        steps.steps[1].current = false;
        assert_eq!(heading(&steps), "steps   2, none begun yet");
    }
}
