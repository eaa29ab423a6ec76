//! The GLSL uniforms that two layers must spell alike: the script translator declares and
//! reads them, the renderer sets them. Neither layer imports the other for this (ARCHITECTURE.md,
//! Layers).

/// The scene clock in seconds, as scripts read `time`.
pub const TIME: &str = "uTime";

/// The uniform of script param `name` (`param(name, default, min, max)`).
pub fn param_uniform(name: &str) -> String {
    format!("rp_{name}")
}
