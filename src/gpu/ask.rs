//! What relief asks of every window system, in one place: an OpenGL 4.1 core context, and
//! of the configs offered, one without multisampling (the lab's images are aliased, and the
//! window must match headless shots).

use glutin::config::GlConfig;
use glutin::context::{
    ContextApi, ContextAttributes, ContextAttributesBuilder, GlProfile, Version,
};
use raw_window_handle::RawWindowHandle;

/// A 4.1 core context, for `window` when the window system needs one (WGL, the window).
pub fn core_41(window: Option<RawWindowHandle>) -> ContextAttributes {
    ContextAttributesBuilder::new()
        .with_profile(GlProfile::Core)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(4, 1))))
        .build(window)
}

/// [`core_41`] in `context`'s share group.
pub fn core_41_sharing(
    window: Option<RawWindowHandle>,
    context: &impl glutin::context::AsRawContext,
) -> ContextAttributes {
    ContextAttributesBuilder::new()
        .with_profile(GlProfile::Core)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(4, 1))))
        .with_sharing(context)
        .build(window)
}

/// `configs.fewest_samples()`: of the configs a display offers, the first with the fewest
/// samples.
pub trait FewestSamples<C> {
    fn fewest_samples(self) -> Option<C>;
}

impl<C: GlConfig, I: Iterator<Item = C>> FewestSamples<C> for I {
    fn fewest_samples(self) -> Option<C> {
        self.reduce(|a, b| {
            if b.num_samples() < a.num_samples() {
                b
            } else {
                a
            }
        })
    }
}
