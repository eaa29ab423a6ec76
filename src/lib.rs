//! relief: a live playground for tessellated, displaced surfaces.
//!
//! The flow (ARCHITECTURE.md, "Flow" and "Layers"): input → [`scene::Command`] →
//! [`scene::Scene`] (plain data) →
//! [`render::Renderer::draw`] into a window or an off-screen target → readback
//! ([`capture`]). GL lives in [`gpu`] only.

pub mod app;
pub mod caption;
pub mod capture;
pub mod checklist;
pub mod confine;
pub mod gpu;
pub mod lab;
pub mod live;
pub mod overlay;
pub mod panels;
pub mod paths;
pub mod render;
pub mod scene;
pub mod script;
pub mod session;
pub mod shader_check;
pub mod shader_pp;
pub mod testrun;
pub mod texgen;
pub mod textures;
pub mod tolerance;
pub mod uniforms;
pub mod verbs;
pub mod version;
pub mod watch;
pub mod workspace;
