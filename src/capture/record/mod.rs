//! The recording pipeline: draw → pixel-pack ring (asynchronous readback) → a writer thread
//! (`writer`) that flips, encodes and writes each frame (numbered PNGs, or raw frames piped
//! to ffmpeg). Drawing frame N, reading back frame N-1 and encoding frame N-2 overlap. What is
//! drawn comes from the caller (a [`crate::session::Session`]: the scene with its captions).

mod writer;

pub use writer::{clear_frames, encode_png, frame_path, Sink, Writer};

use crate::gpu::readback::PackRing;
use crate::gpu::{Framebuffer, Gpu, PixelFormat, Target};

/// The longest a timeline may play when `record` (or `test`) runs it to its end.
pub const MAX_UNTIL_END: f64 = 3600.0;

/// The number of frames for `duration` seconds at `fps`: both ends included.
pub fn frame_count(duration: f64, fps: f64) -> usize {
    (duration * fps + 1e-6).floor() as usize + 1
}

/// Streams the frames drawn into one off-screen target to a [`Writer`].
pub struct Recorder {
    ring: PackRing,
    fb: Framebuffer,
    writer: Writer,
    pub frames: usize,
}

impl Recorder {
    pub fn new(gpu: &Gpu, width: u32, height: u32, writer: Writer) -> Result<Recorder, String> {
        Ok(Recorder {
            ring: PackRing::new(gpu, width, height, 2).map_err(|e| e.to_string())?,
            fb: Framebuffer::new(gpu, width, height, PixelFormat::Rgba8)
                .map_err(|e| e.to_string())?,
            writer,
            frames: 0,
        })
    }

    /// Queues the frame that `draw` puts into the recorder's target (of [`Recorder::size`]).
    pub fn frame(
        &mut self,
        draw: impl FnOnce(&Target) -> Result<(), String>,
    ) -> Result<(), String> {
        draw(&Target::Offscreen(&self.fb))?;
        self.frames += 1;
        match self.ring.read(&self.fb).map_err(|e| e.to_string())? {
            Some(done) => self.writer.push(done),
            None => Ok(()),
        }
    }

    pub fn size(&self) -> (u32, u32) {
        self.fb.size()
    }

    /// Drains the ring and the writer; returns how many frames were written.
    pub fn finish(mut self) -> Result<usize, String> {
        while let Some(done) = self.ring.take().map_err(|e| e.to_string())? {
            self.writer.push(done)?;
        }
        self.writer.finish()
    }
}
