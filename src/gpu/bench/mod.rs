//! What the benches draw beside relief's renderer, to price it (docs/performance.md): the
//! same frame in bare glow calls (`baseline`, `cargo bench --bench render`), and the least a
//! tessellated screenshot takes (`prototype`, `cargo bench --bench shot`). Both upload their
//! vertices as the renderer does (`gpu::Mesh`), so only the draw loop differs.

pub mod baseline;
pub mod prototype;

use super::texture::UploadError;
use super::GpuError;

/// Why a bench renderer could not be made or draw.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The driver refused a program: its compile or link log (or glow's word for an object
    /// it could not make).
    #[error("{0}")]
    Program(String),
    #[error(transparent)]
    Upload(#[from] UploadError),
    #[error(transparent)]
    Gpu(#[from] GpuError),
}
