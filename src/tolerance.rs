//! How far a screenshot may drift from its golden and still pass. Plain data: scripts set it
//! (`tolerance(#{..})`, `screenshot(name, #{..})`) and [`crate::capture::golden`] applies it,
//! so the script layer needs nothing of the GPU side (ARCHITECTURE.md, Layers).

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    /// Minimum image-compare RMS score (1.0 is identical).
    pub min_score: f64,
    /// A pixel differs when a channel differs by more than this (0..1).
    pub pixel_threshold: f32,
    /// Largest fraction of differing pixels allowed.
    pub max_bad_fraction: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            min_score: 0.99,
            pixel_threshold: 0.1,
            max_bad_fraction: 0.002,
        }
    }
}
