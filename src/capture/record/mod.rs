//! The recording pipeline: draw → pixel-pack ring (asynchronous readback) → a writer thread
//! (`writer`) that flips, encodes and writes each frame (numbered PNGs, or raw frames piped
//! to ffmpeg). Drawing frame N, reading back frame N-1 and encoding frame N-2 overlap. What is
//! drawn comes from the caller (a [`crate::session::Session`]: the scene with its captions).

pub mod chapters;
mod writer;

pub use writer::{clear_frames, encode_png, frame_path, Sink, Writer};

use crate::gpu::readback::PackRing;
use crate::gpu::{Framebuffer, Gpu, GpuError, PixelFormat, Target};
use std::path::PathBuf;
use std::process::ExitStatus;

/// The longest a timeline may play when `record` (or `test`) runs it to its end.
pub const MAX_UNTIL_END: f64 = 3600.0;

/// The number of frames for `duration` seconds at `fps`: both ends included.
pub fn frame_count(duration: f64, fps: f64) -> usize {
    (duration * fps + 1e-6).floor() as usize + 1
}

/// Why a recording could not start, or stopped.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// A frame file that could not be made or removed.
    #[error("{}: {source}", path.display())]
    File {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: cannot create the folder: {source}", path.display())]
    Folder {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    Encode {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },
    #[error("-o {}: a video needs ffmpeg, which is not installed (apt-get install ffmpeg); or give -o DIR for numbered PNGs", path.display())]
    NoFfmpeg { path: PathBuf },
    #[error("-o {}: cannot start ffmpeg: {source}", path.display())]
    FfmpegStart {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("ffmpeg: no stdin")]
    NoStdin,
    #[error("ffmpeg: {0}")]
    FfmpegWait(#[source] std::io::Error),
    /// ffmpeg's exit status and the first line it wrote on stderr ("" if none).
    #[error("{}: ffmpeg failed ({status}){}{said}", path.display(), if said.is_empty() { "" } else { ": " })]
    Ffmpeg {
        path: PathBuf,
        status: ExitStatus,
        said: String,
    },
    #[error("the frame writer stopped")]
    Stopped,
    #[error("the frame writer failed")]
    Panicked,
    #[error("the frame writer already stopped")]
    AlreadyStopped,
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

impl RecordError {
    /// Whether a file or folder could not be written (rather than ffmpeg or the GPU failing).
    pub fn is_io(&self) -> bool {
        matches!(
            self,
            RecordError::File { .. } | RecordError::Folder { .. } | RecordError::Encode { .. }
        )
    }
}

/// Streams the frames drawn into one off-screen target to a [`Writer`].
pub struct Recorder {
    ring: PackRing,
    fb: Framebuffer,
    writer: Writer,
    pub frames: usize,
}

impl Recorder {
    pub fn new(
        gpu: &Gpu,
        width: u32,
        height: u32,
        writer: Writer,
    ) -> Result<Recorder, RecordError> {
        Ok(Recorder {
            ring: PackRing::new(gpu, width, height, 2)?,
            fb: Framebuffer::new(gpu, width, height, PixelFormat::Rgba8)?,
            writer,
            frames: 0,
        })
    }

    /// Queues the frame that `draw` puts into the recorder's target (of [`Recorder::size`]).
    pub fn frame<E: From<RecordError>>(
        &mut self,
        draw: impl FnOnce(&Target) -> Result<(), E>,
    ) -> Result<(), E> {
        draw(&Target::Offscreen(&self.fb))?;
        self.frames += 1;
        match self.ring.read(&self.fb).map_err(RecordError::from)? {
            Some(done) => Ok(self.writer.push(done)?),
            None => Ok(()),
        }
    }

    pub fn size(&self) -> (u32, u32) {
        self.fb.size()
    }

    /// Drains the ring and the writer; returns how many frames were written.
    pub fn finish(mut self) -> Result<usize, RecordError> {
        while let Some(done) = self.ring.take()? {
            self.writer.push(done)?;
        }
        self.writer.finish()
    }
}
