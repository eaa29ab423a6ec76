//! Key r: what the frame shows of the lab's reference. The same scene is drawn with the
//! workspace's shaders (yours), with the built-in reference solution (the embedded shaders
//! `relief init` writes), or as the difference of the two, a heat image with its legend
//! (README, "Keys and mouse").

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Compare {
    /// The workspace's own shaders: the usual picture.
    #[default]
    Yours,
    /// The built-in reference solution, drawn from the very same scene.
    Reference,
    /// Per pixel, how far yours is from the reference (see [`DIFFERENCE_FULL`]).
    Difference,
}

impl Compare {
    pub const NAMES: &'static [&'static str] = &["yours", "reference", "difference"];
    pub const ALL: [Compare; 3] = [Compare::Yours, Compare::Reference, Compare::Difference];

    /// Key r's cycle: yours → reference → difference → yours.
    pub fn next(self) -> Compare {
        Compare::ALL[(self as usize + 1) % Compare::ALL.len()]
    }

    pub fn name(self) -> &'static str {
        Compare::NAMES[self as usize]
    }
}

/// The difference view's scale: a pixel whose largest channel difference is this many of
/// 255 levels, or more, is at the bright end of the ramp; 0 is its dark end.
pub const DIFFERENCE_FULL: u8 = 64;

/// A difference of more than this many levels counts as "differs" in the legend (the
/// golden comparisons' pixel threshold of 0.1 is about 25 levels; this one also shows the
/// small differences that the tolerance lets pass).
pub const DIFFERENCE_COUNTED: u8 = 8;

/// What the legend says of a difference image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Differs {
    /// The share of pixels that differ by more than [`DIFFERENCE_COUNTED`] levels.
    pub fraction: f64,
    /// The largest channel difference anywhere, in levels of 255.
    pub largest: u8,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn r_cycles_through_the_three_views() {
        let mut c = Compare::default();
        let mut seen = Vec::new();
        for _ in 0..4 {
            seen.push(c.name());
            c = c.next();
        }
        assert_eq!(seen, ["yours", "reference", "difference", "yours"]);
    }
}
