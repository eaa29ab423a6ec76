//! What the benches draw beside relief's renderer, to price it (docs/performance.md): the
//! same frame in bare glow calls (`baseline`, `cargo bench --bench render`), and the least a
//! tessellated screenshot takes (`prototype`, `cargo bench --bench shot`). Both upload their
//! vertices as the renderer does (`gpu::Mesh`), so only the draw loop differs.

pub mod baseline;
pub mod prototype;
