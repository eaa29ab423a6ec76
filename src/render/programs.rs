//! The renderer's shader programs as files: assemble, hash, link, and rebuild only when the
//! assembled source changed. A failed rebuild leaves the live program in place.

use super::RenderError;
use crate::gpu::program::StageSource;
use crate::gpu::{Gpu, Program, Stage};
use crate::shader_pp::{self, Assembled, Loader};
use std::hash::{Hash, Hasher};

pub const SURFACE_STAGES: [(Stage, &str); 4] = [
    (Stage::Vertex, "surface.vert"),
    (Stage::TessControl, "surface.tesc"),
    (Stage::TessEval, "surface.tese"),
    (Stage::Fragment, "surface.frag"),
];
pub const DECO_STAGES: [(Stage, &str); 2] =
    [(Stage::Vertex, "deco.vert"), (Stage::Fragment, "deco.frag")];
/// The decorations drawn as wide lines (the axes): a geometry stage turns each segment into
/// a quad, because a forward-compatible core context has no glLineWidth above 1.
pub const DECO_WIDE_STAGES: [(Stage, &str); 3] = [
    (Stage::Vertex, "deco.vert"),
    (Stage::Geometry, "deco_wide.geom"),
    (Stage::Fragment, "deco.frag"),
];

/// The renderer's programs. The numeric outputs are a variant of the surface program
/// (`RELIEF_AOV 1`), so the colour program carries none of their per-pixel evaluation.
/// The wide-line decorations are the decoration program with a geometry stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Surface,
    SurfaceAov,
    Deco,
    DecoWide,
}

impl Kind {
    pub const ALL: [Kind; 4] = [Kind::Surface, Kind::SurfaceAov, Kind::Deco, Kind::DecoWide];

    pub fn stages(self) -> &'static [(Stage, &'static str)] {
        match self {
            Kind::Surface | Kind::SurfaceAov => &SURFACE_STAGES,
            Kind::Deco => &DECO_STAGES,
            Kind::DecoWide => &DECO_WIDE_STAGES,
        }
    }

    /// Lines the preprocessor adds after `#version` (their origin is `<defines>`).
    pub fn defines(self) -> Vec<(String, String)> {
        let aov = if self == Kind::SurfaceAov { "1" } else { "0" };
        vec![
            ("RELIEF".to_string(), "1".to_string()),
            // The finite-difference step of the normals, in world units (the course's 0.01).
            ("RELIEF_EPSILON".to_string(), "0.01".to_string()),
            ("RELIEF_AOV".to_string(), aov.to_string()),
        ]
    }
}

/// A program's assembled stages, with a hash of all their text.
pub struct Sources {
    pub stages: Vec<(Stage, Assembled, String)>,
    pub hash: u64,
}

impl Sources {
    pub fn assemble(loader: &dyn Loader, kind: Kind) -> Result<Sources, RenderError> {
        let defines = kind.defines();
        let stages = kind.stages();
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        let mut out = Vec::new();
        for (stage, file) in stages {
            let source = shader_pp::assemble(loader, file, &defines)?;
            let shown = source
                .origin(1)
                .map_or_else(|| file.to_string(), |o| o.file.clone());
            source.source.hash(&mut hasher);
            out.push((*stage, source, shown));
        }
        Ok(Sources {
            stages: out,
            hash: hasher.finish(),
        })
    }

    /// Every file that went into these sources (includes too), for the watcher.
    pub fn files(&self) -> Vec<String> {
        let mut files: Vec<String> = self
            .stages
            .iter()
            .flat_map(|(_, a, _)| a.origins.iter().map(|o| o.file.clone()))
            .filter(|f| !f.starts_with('<'))
            .collect();
        files.sort();
        files.dedup();
        files
    }

    pub fn link(&self, gpu: &Gpu) -> Result<Program, RenderError> {
        let sources: Vec<StageSource> = self
            .stages
            .iter()
            .map(|(stage, source, file)| StageSource {
                stage: *stage,
                source,
                file,
            })
            .collect();
        Ok(Program::new(gpu, &sources)?)
    }
}

/// A linked program and the hash of the source it was linked from.
pub struct LiveProgram {
    pub program: Program,
    pub hash: u64,
    pub files: Vec<String>,
}

impl LiveProgram {
    pub fn build(gpu: &Gpu, loader: &dyn Loader, kind: Kind) -> Result<LiveProgram, RenderError> {
        let sources = Sources::assemble(loader, kind)?;
        Ok(LiveProgram {
            program: sources.link(gpu)?,
            hash: sources.hash,
            files: sources.files(),
        })
    }
}
