//! How the square is cut and shown (docs/tessellation.md): N×N patches, fixed or
//! adaptive levels, and the heat view of the triangles' screen-space areas.

/// The most patches per side (`patches`, key m); 64 × 64 patches at level 64 is the finest.
pub const PATCHES_MAX: u32 = 64;
/// `tess_pixels`: the adaptive target edge length in pixels, its default and range.
pub const TESS_PIXELS_DEFAULT: f32 = 8.0;
pub const TESS_PIXELS_RANGE: (f64, f64) = (1.0, 64.0);
/// `tess_deviation`: the most a deviation-mode chord may leave the displaced curve, in
/// logical pixels on screen; its default and range.
pub const TESS_DEVIATION_DEFAULT: f32 = 0.25;
pub const TESS_DEVIATION_RANGE: (f64, f64) = (0.01, 16.0);

/// How the tessellation levels are chosen (`tess_mode`, key a).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TessMode {
    /// Every patch uses `tess_inner` / `tess_outer` (the lab's keys).
    #[default]
    Fixed,
    /// Each patch edge's outer level is its projected length in pixels divided by
    /// `tess_pixels`, in 1..64; the inner levels are the largest of the patch's edges.
    Adaptive,
    /// Each patch edge's outer level is the fewest segments whose chords stay within
    /// `tess_deviation` pixels of the displaced curve on screen, in 1..64; each inner level
    /// is the largest of the two edges and the patch's middle line that run its way. Levels
    /// follow curvature, not length.
    Deviation,
}

impl TessMode {
    pub const NAMES: &'static [&'static str] = &["fixed", "adaptive", "deviation"];
    pub const ALL: [TessMode; 3] = [TessMode::Fixed, TessMode::Adaptive, TessMode::Deviation];

    /// The key a's cycle: fixed → adaptive → deviation → fixed.
    pub fn next(self) -> TessMode {
        TessMode::ALL[(self as usize + 1) % TessMode::ALL.len()]
    }
}

/// What the colour image shows (`view`, key h).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum View {
    /// Blinn-Phong, textures, normals as colour: the lab's picture.
    #[default]
    Shaded,
    /// Each triangle coloured by its screen-space area (see [`HEAT_RANGE_LOG2`]).
    Heat,
}

impl View {
    pub const NAMES: &'static [&'static str] = &["shaded", "heat"];
    pub const ALL: [View; 2] = [View::Shaded, View::Heat];
}

/// The heat ramp's ends, as log2 of a triangle's area in logical pixels²: 2^-2 = ¼ px² (and
/// smaller) is the ramp's bright yellow end, 2^10 = 1024 px² (and larger) its dark end. The
/// shader (heat.frag) and the HUD's legend both read these numbers.
pub const HEAT_RANGE_LOG2: (f32, f32) = (-2.0, 10.0);

/// The heat ramp, matplotlib's viridis at 0, ¼, ½, ¾, 1 (a perceptually uniform colour map),
/// from large triangles (0) to small ones (1). heat.frag interpolates the same five stops.
pub const HEAT_STOPS: [[f32; 3]; 5] = [
    [0.267, 0.005, 0.329],
    [0.231, 0.322, 0.545],
    [0.129, 0.569, 0.549],
    [0.369, 0.788, 0.384],
    [0.992, 0.906, 0.145],
];

/// The ramp position of a triangle of `area` px²: 0 for the largest, 1 for the smallest.
pub fn heat_t(area: f32) -> f32 {
    let (lo, hi) = HEAT_RANGE_LOG2;
    let l = area.max(f32::MIN_POSITIVE).log2();
    ((hi - l) / (hi - lo)).clamp(0.0, 1.0)
}

/// The ramp colour at `t` in [0, 1], linear between [`HEAT_STOPS`].
pub fn heat_color(t: f32) -> [f32; 3] {
    let x = t.clamp(0.0, 1.0) * (HEAT_STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(HEAT_STOPS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (HEAT_STOPS[i], HEAT_STOPS[i + 1]);
    [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * f)
}

/// [`heat_color`] in 8-bit channels.
pub fn heat_rgb8(t: f32) -> [u8; 3] {
    heat_color(t).map(|c| (c * 255.0).round() as u8)
}

/// The key m's cycle of patches per side: 1 → 2 → 4 → … → 64 → 1.
pub fn next_patches(n: u32) -> u32 {
    if n >= PATCHES_MAX {
        1
    } else {
        (n * 2).min(PATCHES_MAX)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_ramp_runs_from_large_to_small() {
        assert_eq!(heat_t(1024.0), 0.0);
        assert_eq!(heat_t(1e9), 0.0);
        assert_eq!(heat_t(0.25), 1.0);
        assert_eq!(heat_t(0.0), 1.0);
        assert!((heat_t(16.0) - 0.5).abs() < 1e-6);
        assert_eq!(heat_color(0.0), HEAT_STOPS[0]);
        assert_eq!(heat_color(1.0), HEAT_STOPS[4]);
        let mid = heat_color(0.125);
        for k in 0..3 {
            assert!((mid[k] - (HEAT_STOPS[0][k] + HEAT_STOPS[1][k]) / 2.0).abs() < 1e-6);
        }
    }

    #[test]
    fn patches_cycle_by_doubling() {
        let mut n = 1;
        let mut seen = vec![n];
        for _ in 0..7 {
            n = next_patches(n);
            seen.push(n);
        }
        assert_eq!(seen, [1, 2, 4, 8, 16, 32, 64, 1]);
        assert_eq!(next_patches(5), 10);
    }
}
