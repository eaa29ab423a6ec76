//! Why a session could not make a frame, or could not record (ARCHITECTURE.md, "Layers": the
//! lower layers' errors are kept as sources; the text is made where a person reads it).

use crate::caption::CaptionError;
use crate::capture::record::{RecordError, MAX_UNTIL_END};
use crate::gpu::GpuError;
use crate::render::RenderError;

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// Key r's reference renderer (the embedded shaders) could not be made.
    #[error("the reference view: {0}")]
    Reference(#[source] RenderError),
    #[error(transparent)]
    Captions(#[from] CaptionError),
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error("a colour frame came back as floats")]
    NotColor,
    /// A frame asked for before the session has a canvas; says what asked for it.
    #[error("{0}")]
    NoRenderer(&'static str),
    #[error(transparent)]
    Record(#[from] RecordError),
    #[error("the timeline is still going after {MAX_UNTIL_END} s (does a closure keep scheduling itself?); give --duration SECONDS")]
    Endless,
    /// A frame that could not go where the mode puts it ([`super::Played::Stopped`]).
    #[error(transparent)]
    Stopped(super::FrameError),
}
