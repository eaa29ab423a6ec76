//! Captions (`caption(text, seconds)` in a timeline): drawn by egui at the bottom centre of
//! the frame. One [`CaptionPainter`] per session paints them over every frame the session
//! makes, the window's as well as F12's, `shot`'s, `record`'s and `test`'s, laid out in
//! logical points at the scene's scale, so a recording shows what the window showed
//! (ARCHITECTURE.md, "One session").
//!
//! They are painted directly on a layer (no egui window), which lays out in one pass: the
//! first frame that shows a caption already has it, and equal inputs give equal pixels.

use crate::gpu::Gpu;
use egui::{Align2, Color32, FontId, LayerId, Order, Pos2, Rect, Vec2};

const FONT_SIZE: f32 = 22.0;
const MARGIN: f32 = 24.0;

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

/// Paints captions into whatever framebuffer is bound (an off-screen target).
pub struct CaptionPainter {
    ctx: egui::Context,
    painter: egui_glow::Painter,
    /// Keeps the context alive until the painter is destroyed (in `Drop`).
    _gpu: Gpu,
}

impl CaptionPainter {
    pub fn new(gpu: &Gpu) -> Result<CaptionPainter, String> {
        let painter = egui_glow::Painter::new(gpu.shared_context(), "", None, false)
            .map_err(|e| format!("captions: {e}"))?;
        Ok(CaptionPainter {
            ctx: egui::Context::default(),
            painter,
            _gpu: gpu.clone(),
        })
    }

    /// Draws `lines` over the bound `width`×`height` framebuffer of `scale` device pixels per
    /// logical pixel ([`crate::scene::Scene::scale`]): laid out in logical points as the
    /// window's overlay does, so a scale-2 frame has the scale-1 captions, sharper.
    pub fn paint(&mut self, width: u32, height: u32, scale: f32, lines: &[&str]) {
        if lines.is_empty() {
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
        let output = self.ctx.run_pass(input, |ctx| draw(ctx, size, lines));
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
