//! Which relief this is: the release from Cargo.toml and the commit build.rs found.

/// As `relief --version` prints them (`0.1.0 (1a2b3c4d5e6f)`). The gradebooks name it too, so
/// that a course pinned to one release can see which relief graded.
pub const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("RELIEF_COMMIT"), ")");
