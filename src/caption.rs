//! Captions (`caption(text, seconds)` in a timeline): drawn by egui at the bottom centre of
//! the frame; the difference view's legend (key r) is painted the same way, at the top. One
//! [`CaptionPainter`] per session paints them over every frame the session makes, the window's as well as F12's, `shot`'s, `record`'s and `test`'s, laid out in
//! logical points at the scene's scale, so a recording shows what the window showed
//! (ARCHITECTURE.md, "One session").
//!
//! They are painted directly on a layer (no egui window), which lays out in one pass: the
//! first frame that shows a caption already has it, and equal inputs give equal pixels.

use crate::gpu::Gpu;
use crate::scene::compare::{Differs, DIFFERENCE_COUNTED, DIFFERENCE_FULL};
use crate::scene::tess::heat_rgb8;
use egui::{Align2, Color32, FontId, LayerId, Order, Pos2, Rect, Vec2};

const FONT_SIZE: f32 = 22.0;
const MARGIN: f32 = 24.0;

/// The difference view's legend at the top centre of a `size` frame: the ramp with its
/// ends, and how much of the frame differs.
pub fn legend(ctx: &egui::Context, size: Vec2, differs: &Differs) {
    let painter = ctx.layer_painter(LayerId::new(
        Order::Foreground,
        egui::Id::unique("relief-legend"),
    ));
    let font = FontId::proportional(14.0);
    let text = |s: String| ctx.fonts_mut(|f| f.layout_no_wrap(s, font.clone(), Color32::WHITE));
    let title = text("difference from the reference (key r)".into());
    let figures = text(format!(
        "{:.1} % of pixels differ by more than {DIFFERENCE_COUNTED} levels; largest {}",
        differs.fraction * 100.0,
        differs.largest
    ));
    let low = text("0".into());
    let high = text(format!("≥ {DIFFERENCE_FULL} levels of 255"));
    let bar = Vec2::new(260.0, 12.0);
    let width = title.size().x.max(figures.size().x).max(bar.x);
    let line = title.size().y;
    let height = 3.0 * line + bar.y + 14.0;
    let rect = Rect::from_min_size(
        Pos2::new((size.x - width) / 2.0, 10.0),
        Vec2::new(width, height),
    );
    painter.rect_filled(
        rect.expand2(Vec2::new(12.0, 6.0)),
        6.0,
        Color32::from_black_alpha(200),
    );
    let mut y = rect.min.y;
    painter.galley(
        Pos2::new(rect.center().x - title.size().x / 2.0, y),
        title,
        Color32::WHITE,
    );
    y += line + 4.0;
    let left = rect.center().x - bar.x / 2.0;
    paint_ramp(&painter, Rect::from_min_size(Pos2::new(left, y), bar), 64);
    y += bar.y + 2.0;
    let high_x = left + bar.x - high.size().x;
    painter.galley(Pos2::new(left, y), low, Color32::WHITE);
    painter.galley(Pos2::new(high_x, y), high, Color32::WHITE);
    y += line + 4.0;
    painter.galley(
        Pos2::new(rect.center().x - figures.size().x / 2.0, y),
        figures,
        Color32::WHITE,
    );
}

/// The heat ramp, dark to bright from left to right, in `steps` cells across `rect` (the
/// heat view's legend in the HUD and the difference view's).
pub fn paint_ramp(painter: &egui::Painter, rect: Rect, steps: usize) {
    for i in 0..steps {
        let [r, g, b] = heat_rgb8((i as f32 + 0.5) / steps as f32);
        let x0 = rect.left() + rect.width() * i as f32 / steps as f32;
        let x1 = rect.left() + rect.width() * (i + 1) as f32 / steps as f32;
        let cell = Rect::from_x_y_ranges(x0..=x1 + 0.5, rect.y_range());
        painter.rect_filled(cell, 0.0, Color32::from_rgb(r, g, b));
    }
}

/// Draws `lines` (oldest first, newest at the bottom) over a `size` frame.
pub fn draw(ctx: &egui::Context, size: Vec2, lines: &[&str]) {
    if lines.is_empty() {
        return;
    }
    let painter = ctx.layer_painter(LayerId::new(
        Order::Foreground,
        egui::Id::unique("relief-captions"),
    ));
    let mut bottom = size.y - MARGIN;
    for text in lines.iter().rev() {
        let galley = ctx.fonts_mut(|f| {
            f.layout(
                text.to_string(),
                FontId::proportional(FONT_SIZE),
                Color32::WHITE,
                (size.x - 2.0 * MARGIN).max(FONT_SIZE),
            )
        });
        let text_size = galley.size();
        let rect = Align2::CENTER_BOTTOM.anchor_size(Pos2::new(size.x / 2.0, bottom), text_size);
        painter.rect_filled(
            rect.expand2(Vec2::new(12.0, 6.0)),
            6.0,
            Color32::from_black_alpha(170),
        );
        painter.galley(rect.min, galley, Color32::WHITE);
        bottom = rect.min.y - 18.0;
    }
}

/// egui's painter could not start on the context.
#[derive(Debug, thiserror::Error)]
#[error("captions: {0}")]
pub struct CaptionError(#[source] pub egui_glow::PainterError);

/// Paints captions into whatever framebuffer is bound (an off-screen target).
pub struct CaptionPainter {
    ctx: egui::Context,
    painter: egui_glow::Painter,
    /// Keeps the context alive until the painter is destroyed (in `Drop`).
    _gpu: Gpu,
}

impl CaptionPainter {
    pub fn new(gpu: &Gpu) -> Result<CaptionPainter, CaptionError> {
        let painter =
            egui_glow::Painter::new(gpu.shared_context(), "", None, false).map_err(CaptionError)?;
        Ok(CaptionPainter {
            ctx: egui::Context::default(),
            painter,
            _gpu: gpu.clone(),
        })
    }

    /// Draws `lines`, and the difference view's legend if given, over the bound
    /// `width`×`height` framebuffer of `scale` device pixels per logical pixel
    /// ([`crate::scene::Scene::scale`]): laid out in logical points as the window's overlay
    /// does, so a scale-2 frame has the scale-1 captions, sharper.
    pub fn paint(
        &mut self,
        width: u32,
        height: u32,
        scale: f32,
        lines: &[&str],
        differs: Option<&Differs>,
    ) {
        if lines.is_empty() && differs.is_none() {
            return;
        }
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let size = Vec2::new(width as f32, height as f32) / scale;
        let mut input = egui::RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, size)),
            // A fixed clock: nothing animates, so equal captions give equal pixels.
            time: Some(0.0),
            ..Default::default()
        };
        input
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(scale);
        let output = self.ctx.run_pass(input, |ctx| {
            if let Some(d) = differs {
                legend(ctx, size, d);
            }
            draw(ctx, size, lines)
        });
        let primitives = self.ctx.tessellate(output.shapes, output.pixels_per_point);
        let mut textures = output.textures_delta;
        self.painter.paint_and_update_textures(
            [width, height],
            output.pixels_per_point,
            &primitives,
            &mut textures,
        );
    }
}

impl Drop for CaptionPainter {
    fn drop(&mut self) {
        self.painter.destroy();
    }
}
