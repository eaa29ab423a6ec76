//! The renderer's shader programs as files: assemble, hash, link, and rebuild only when the
//! assembled source changed. A failed rebuild leaves the live program in place.

use super::RenderError;
use crate::gpu::program::StageSource;
use crate::gpu::{Gpu, Program, Stage};
use crate::scene;
use crate::shader_pp::{self, Assembled, Loader};
use std::cell::OnceCell;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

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

/// The heat view: the surface's vertex and tessellation stages, then a geometry stage that
/// measures each triangle on screen and a fragment stage that colours it by that area.
pub const HEAT_STAGES: [(Stage, &str); 5] = [
    (Stage::Vertex, "surface.vert"),
    (Stage::TessControl, "surface.tesc"),
    (Stage::TessEval, "surface.tese"),
    (Stage::Geometry, "heat.geom"),
    (Stage::Fragment, "heat.frag"),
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
    /// The heat view's surface (`view=heat`).
    SurfaceHeat,
}

impl Kind {
    pub const ALL: [Kind; 5] = [
        Kind::Surface,
        Kind::SurfaceAov,
        Kind::Deco,
        Kind::DecoWide,
        Kind::SurfaceHeat,
    ];

    /// What the window's frames draw with: linked at its start-up and before a save goes
    /// live. The numeric outputs' variant, which only a timeline's probes use, links when one
    /// first asks (`Linked`).
    pub const WINDOW: [Kind; 4] = [Kind::Surface, Kind::Deco, Kind::DecoWide, Kind::SurfaceHeat];

    pub fn stages(self) -> &'static [(Stage, &'static str)] {
        match self {
            Kind::Surface | Kind::SurfaceAov => &SURFACE_STAGES,
            Kind::Deco => &DECO_STAGES,
            Kind::DecoWide => &DECO_WIDE_STAGES,
            Kind::SurfaceHeat => &HEAT_STAGES,
        }
    }

    /// Lines the preprocessor adds after `#version` (their origin is `<defines>`).
    pub fn defines(self) -> Vec<(String, String)> {
        let aov = if self == Kind::SurfaceAov { "1" } else { "0" };
        let mut defines = vec![
            ("RELIEF".to_string(), "1".to_string()),
            // The finite-difference step of the normals, in world units (the course's 0.01).
            ("RELIEF_EPSILON".to_string(), "0.01".to_string()),
            ("RELIEF_AOV".to_string(), aov.to_string()),
        ];
        defines.extend(BakedFlags::lines(None));
        defines
    }
}

/// Scene state a baked variant of the colour surface program has built in as constants
/// instead of reading uniforms (the define `RELIEF_FIXED 1`, a name that the shaders of every
/// workspace already made test, and their given code with it, docs/instructors.md): the fragment stage's flags, and what the evaluation and
/// control stages evaluate (which function, or a texture, displaces the square, and the
/// tessellation mode); the lights' and material's colours, constants of relief, come with
/// them (see `lines`). llvmpipe runs both sides of a branch on a uniform, so the general
/// program evaluates every function of the f cycle at each of a vertex's five samples, and
/// lights every pixel both ways; a program without the branches the frame does not take is
/// cheaper and draws the same pixels (docs/performance.md, tests/it/baked.rs). The window uses
/// one once a state has held (`build`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BakedFlags {
    pub show_normals: bool,
    pub color_map: bool,
    pub local_viewer: bool,
    /// `uFunction`: the index into the f cycle (0 while a texture displaces).
    pub function: usize,
    /// `uDisplace` (key z), built in only when on: the flat square's z = 0 as a constant is
    /// folded into its eye-space position, which moves its lighting by a level on a few
    /// pixels, so off it stays a uniform (tests/it/baked.rs).
    pub displace: bool,
    /// `uUseDisplaceMap` (key t).
    pub displace_map: bool,
    /// `uTessMode`, as `scene::TessMode`'s index.
    pub tess_mode: u32,
}

impl BakedFlags {
    /// The define lines; every program has all of them (`RELIEF_FIXED 0` for the general
    /// one), so that a baked variant has the same line numbers.
    fn lines(baked: Option<BakedFlags>) -> Vec<(String, String)> {
        let f = baked.unwrap_or(BakedFlags {
            show_normals: false,
            color_map: false,
            local_viewer: false,
            function: 0,
            displace: false,
            displace_map: false,
            tess_mode: 0,
        });
        let bit = |b: bool| if b { "1" } else { "0" }.to_string();
        let mut lines = vec![
            ("RELIEF_FIXED".to_string(), bit(baked.is_some())),
            ("RELIEF_SHOW_NORMALS".to_string(), bit(f.show_normals)),
            ("RELIEF_COLOR_MAP".to_string(), bit(f.color_map)),
            ("RELIEF_LOCAL_VIEWER".to_string(), bit(f.local_viewer)),
            ("RELIEF_FUNCTION".to_string(), f.function.to_string()),
            ("RELIEF_DISPLACE".to_string(), bit(f.displace)),
            ("RELIEF_DISPLACE_MAP".to_string(), bit(f.displace_map)),
            ("RELIEF_TESS_MODE".to_string(), f.tess_mode.to_string()),
        ];
        // The colours surface.rs sets as uniforms, as GLSL floats.
        let colours = [
            ("RELIEF_GLOBAL_AMBIENT", scene::GLOBAL_AMBIENT),
            ("RELIEF_LIGHT_AMBIENT", scene::LIGHT_AMBIENT),
            ("RELIEF_LIGHT_DIFFUSE", scene::LIGHT_DIFFUSE),
            ("RELIEF_LIGHT_SPECULAR", scene::LIGHT_SPECULAR),
            ("RELIEF_MAT_AMBIENT", scene::MATERIAL_AMBIENT),
            ("RELIEF_MAT_DIFFUSE", scene::MATERIAL_DIFFUSE),
            ("RELIEF_MAT_SPECULAR", scene::MATERIAL_SPECULAR),
            ("RELIEF_MAT_SHININESS", scene::MATERIAL_SHININESS),
        ];
        lines.extend(colours.map(|(name, v)| (name.to_string(), glsl_float(v))));
        lines
    }

    /// `sources` (the general colour surface program's) with these flags built in.
    pub fn apply(self, sources: &Sources) -> Sources {
        let general = BakedFlags::lines(None);
        let baked = BakedFlags::lines(Some(self));
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        let stages = sources
            .stages
            .iter()
            .map(|(stage, assembled, file)| {
                let mut text = assembled.source.clone();
                for ((name, from), (_, to)) in general.iter().zip(&baked) {
                    text = text.replacen(
                        &format!("#define {name} {from}\n"),
                        &format!("#define {name} {to}\n"),
                        1,
                    );
                }
                text.hash(&mut hasher);
                let assembled = Assembled {
                    source: text,
                    origins: assembled.origins.clone(),
                };
                (*stage, assembled, file.clone())
            })
            .collect();
        Sources {
            stages,
            hash: hasher.finish(),
        }
    }
}

/// `v` as a GLSL float literal (always with a point or an exponent): `{:?}` writes the
/// shortest text that reads back as the same f32, so a constant equals its uniform.
fn glsl_float(v: f32) -> String {
    let text = format!("{v:?}");
    if text.contains(['.', 'e', 'E']) {
        text
    } else {
        format!("{text}.0")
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

/// A program linked when it was made, or on the first frame that draws with it (the
/// programs a renderer was not asked to link up front, see `Renderer::new_for`): a shot
/// links only the programs it draws with (docs/performance.md). [`Linked::get`] links on
/// first use; a link that fails then is logged once, and its pass draws nothing.
pub struct Linked {
    program: OnceCell<Result<Program, String>>,
    later: Option<(Gpu, Arc<Sources>)>,
}

impl Linked {
    pub fn now(program: Program) -> Linked {
        Linked {
            program: OnceCell::from(Ok(program)),
            later: None,
        }
    }

    /// Linked from `sources` on first use.
    pub fn later(gpu: &Gpu, sources: Arc<Sources>) -> Linked {
        Linked {
            program: OnceCell::new(),
            later: Some((gpu.clone(), sources)),
        }
    }

    /// The program, linked now if this is its first use; the link's error (the same on
    /// every call) if it failed.
    pub fn get(&self) -> Result<&Program, &str> {
        let linked = self.program.get_or_init(|| match &self.later {
            Some((gpu, sources)) => sources.link(gpu).map_err(|e| {
                log::error!("{e}");
                e.to_string()
            }),
            None => Err("a program with neither a link nor sources".to_string()),
        });
        linked.as_ref().map_err(String::as_str)
    }
}

/// A linked program and the hash of the source it was linked from.
pub struct LiveProgram {
    pub program: Linked,
    pub hash: u64,
    pub files: Vec<String>,
    /// What it was linked from (baked variants are made from it).
    pub sources: Arc<Sources>,
}

impl LiveProgram {
    /// Assembles `kind`'s sources and links them now (`now`), or on first use.
    pub fn build(
        gpu: &Gpu,
        loader: &dyn Loader,
        kind: Kind,
        now: bool,
    ) -> Result<LiveProgram, RenderError> {
        let sources = Arc::new(Sources::assemble(loader, kind)?);
        let program = if now {
            Linked::now(sources.link(gpu)?)
        } else {
            Linked::later(gpu, sources.clone())
        };
        Ok(LiveProgram {
            program,
            hash: sources.hash,
            files: sources.files(),
            sources,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{BakedFlags, Kind, Sources};

    #[test]
    fn a_baked_variant_changes_only_its_define_lines() {
        let mut ws = crate::workspace::Workspace::open(env!("CARGO_MANIFEST_DIR")).unwrap();
        ws.load_scripts().unwrap();
        let general = Sources::assemble(&ws, Kind::Surface).unwrap();
        let baked = BakedFlags {
            show_normals: true,
            color_map: false,
            local_viewer: true,
            function: 3,
            displace: true,
            displace_map: false,
            tess_mode: 2,
        }
        .apply(&general);
        assert_ne!(baked.hash, general.hash);
        for ((_, g, _), (_, f, _)) in general.stages.iter().zip(&baked.stages) {
            let (g, f): (Vec<&str>, Vec<&str>) =
                (g.source.lines().collect(), f.source.lines().collect());
            // Same line numbers, so diagnostics map the same way.
            assert_eq!(g.len(), f.len());
            let changed: Vec<&str> = g
                .iter()
                .zip(&f)
                .filter(|(a, b)| a != b)
                .map(|(_, b)| *b)
                .collect();
            assert_eq!(
                changed,
                [
                    "#define RELIEF_FIXED 1",
                    "#define RELIEF_SHOW_NORMALS 1",
                    "#define RELIEF_LOCAL_VIEWER 1",
                    "#define RELIEF_FUNCTION 3",
                    "#define RELIEF_DISPLACE 1",
                    "#define RELIEF_TESS_MODE 2"
                ]
            );
        }
    }
}
