//! The one renderer: draws a [`Scene`] into any [`Target`] (window or off-screen), in colour
//! or as numeric outputs. The window, `relief shot` and the tests all call [`Renderer::draw`].
//! It draws with the programs it is given: `build` makes them (here and now or on a worker)
//! and installs them ([`Renderer::install`], [`Renderer::set_baked`]).

mod deco;
pub mod geometry;
pub mod programs;
mod surface;
mod texture_cycle;
mod warm;

use crate::gpu::query::{FrameQueries, FrameStats, Pass};
use crate::gpu::texture::Texture;
use crate::gpu::{Gpu, Mesh, Primitive, Program, ProgramError, Target, UploadError};
use crate::scene::camera::{self, Eye};
use crate::scene::{self, Scene, Stereo, View};
use crate::shader_pp::{Loader, PpError};

pub use programs::{
    BakedFlags, Kind, Linked, LiveProgram, Sources, DECO_STAGES, DECO_WIDE_STAGES, SURFACE_STAGES,
};
use std::cell::OnceCell;
use std::rc::Rc;
use std::time::Instant;
pub use texture_cycle::fitting;
use texture_cycle::LiveTexture;
pub use warm::warm_up;

/// What a frame writes into its target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Output {
    /// The lit image with decorations.
    #[default]
    Color,
    /// World position per pixel as drawn: the evaluation stage's displaced position,
    /// interpolated over the rasterised triangles and clipped (alpha 0 on the background);
    /// needs a float target.
    Position,
    /// World normal per pixel as drawn: the evaluation stage's numerical normal (z < 0, see
    /// docs/cli.md, `--aov`), interpolated and renormalised; needs a float target.
    Normal,
    /// The exact surface's position at each pixel's (x, y), evaluated per pixel (for tests of
    /// the translator); |z| > 2 is left empty like the clip planes would.
    SurfacePosition,
    /// The exact surface's numerical normal at each pixel's (x, y).
    SurfaceNormal,
    /// The texture coordinates the shaders' `textureCoord` gives the drawn point's (x, y),
    /// in red and green (the lab's E7, read as it was drawn); needs a float target.
    TexCoord,
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Source(#[from] PpError),
    #[error(transparent)]
    Program(#[from] ProgramError),
    #[error("cannot upload geometry: {0}")]
    Mesh(#[source] UploadError),
    #[error("cannot create a texture: {0}")]
    Texture(#[source] UploadError),
}

pub struct Renderer {
    /// Indexed by [`Kind`]: colour surface, numeric-output surface, decorations.
    programs: Vec<LiveProgram>,
    /// How long the first build of all programs took.
    pub compile_ms: f64,
    patch: Mesh,
    cube: Mesh,
    axes: Mesh,
    sphere: Mesh,
    ray: Mesh,
    textures: Vec<LiveTexture>,
    /// Bound to the texture units a frame does not sample (see [`Texture::placeholder`]).
    placeholder: Texture,
    /// GPU counters per frame, once [`Renderer::enable_stats`] asked for them.
    queries: OnceCell<FrameQueries>,
    /// The colour surface program with a scene's state built in, for the frames of that
    /// state ([`Renderer::set_baked`]), and which targets draw with it.
    baked: Option<(BakedFlags, Rc<Program>)>,
    baking: Baking,
}

/// Which colour frames draw with a surface program that has the scene's state built in
/// ([`BakedFlags`]): the same pixels as the general program, sooner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Baking {
    /// Window frames (`build` bakes a state once it has held for a few frames); off-screen
    /// frames (shot, record, test) use the general program, which needs no second compile.
    #[default]
    Window,
    /// Every colour frame, off-screen too: what tests/it/baked.rs compares with the general
    /// program, pixel for pixel.
    Always,
}

/// The axes' width in logical pixels (twice as many device pixels on a scale-2 screen).
pub const AXES_WIDTH: f32 = 2.0;

/// A GL error after a pass is a relief bug: debug builds (every test run) stop on it with
/// the pass and the error names, like `debug_assert!`; release builds do not ask the driver.
fn check_pass(gpu: &Gpu, pass: std::fmt::Arguments) {
    if cfg!(debug_assertions) {
        let errors = gpu.errors();
        assert!(
            errors.is_empty(),
            "relief bug: {pass} raised {}",
            errors.join(", ")
        );
    }
}

impl Renderer {
    pub fn new(gpu: &Gpu, loader: &dyn Loader) -> Result<Renderer, RenderError> {
        Renderer::new_for(gpu, loader, &Kind::ALL)
    }

    /// [`Renderer::new`] linking only the programs of `kinds` now (their errors come back
    /// here); the others are linked on the first frame that draws with them.
    pub fn new_for(
        gpu: &Gpu,
        loader: &dyn Loader,
        kinds: &[Kind],
    ) -> Result<Renderer, RenderError> {
        let started = Instant::now();
        let programs = Kind::ALL
            .iter()
            .map(|&kind| LiveProgram::build(gpu, loader, kind, kinds.contains(&kind)))
            .collect::<Result<Vec<_>, _>>()?;
        let compile_ms = started.elapsed().as_secs_f64() * 1e3;
        let (sphere_v, sphere_i) = geometry::sphere(12, 24);
        let mesh = |p, v: &[f32], layout: &[i32], i: Option<&[u32]>| {
            Mesh::new(gpu, p, v, layout, i).map_err(RenderError::Mesh)
        };
        Ok(Renderer {
            programs,
            compile_ms,
            patch: mesh(Primitive::Patches4, &geometry::PATCH, &[2], None)?,
            cube: mesh(Primitive::Lines, &geometry::box_lines(), &[3, 3], None)?,
            axes: mesh(Primitive::Lines, &geometry::axes_lines(), &[3, 3], None)?,
            sphere: mesh(Primitive::Triangles, &sphere_v, &[3, 3], Some(&sphere_i))?,
            ray: mesh(Primitive::Lines, &geometry::unit_ray(), &[3, 3], None)?,
            textures: Vec::new(),
            placeholder: Texture::placeholder(gpu).map_err(RenderError::Texture)?,
            queries: OnceCell::new(),
            baked: None,
            baking: Baking::default(),
        })
    }

    /// The shader files the live programs were built from (includes too).
    pub fn shader_files(&self) -> Vec<String> {
        let mut files: Vec<String> = self
            .programs
            .iter()
            .flat_map(|p| p.files.iter().cloned())
            .collect();
        files.sort();
        files.dedup();
        files
    }

    /// Identifies the live program of `kind` by its source (changes exactly when a rebuild
    /// of it went live).
    pub fn program_hash(&self, kind: Kind) -> u64 {
        self.programs[kind as usize].hash
    }

    /// The live program of `kind`: what frames draw with, and its sources.
    pub fn live(&self, kind: Kind) -> &LiveProgram {
        &self.programs[kind as usize]
    }

    /// `live` becomes the program of `kind` that frames draw with; the one it replaces comes
    /// back. A new colour surface program drops the baked variant of the old one.
    pub fn install(&mut self, kind: Kind, live: LiveProgram) -> LiveProgram {
        if kind == Kind::Surface {
            self.baked = None;
        }
        std::mem::replace(&mut self.programs[kind as usize], live)
    }

    /// The baked variant that the colour frames of its state draw with (see [`Baking`]);
    /// a frame of another state draws with the general program.
    pub fn set_baked(&mut self, baked: Option<(BakedFlags, Rc<Program>)>) {
        self.baked = baked;
    }

    /// The state of `scene` that a baked variant would have built in.
    pub fn baked_flags(&self, scene: &Scene) -> BakedFlags {
        BakedFlags {
            show_normals: scene.show_normals,
            color_map: self.texture(scene.color_texture).is_some(),
            local_viewer: scene.local_viewer,
            function: scene.active_function(),
            displace: scene.displace,
            displace_map: self.texture(scene.displace_texture).is_some(),
            tess_mode: scene.tess_mode as u32,
        }
    }

    /// Whether a colour frame into `target` draws with the baked variant of its state, when
    /// there is one ([`Baking`]).
    pub fn bakes(&self, target: &Target) -> bool {
        match self.baking {
            Baking::Window => matches!(target, Target::Window { .. }),
            Baking::Always => true,
        }
    }

    /// Whether every colour frame bakes ([`Baking::Always`]): a variant is linked on the
    /// first frame of its state.
    pub fn bakes_everything(&self) -> bool {
        self.baking == Baking::Always
    }

    /// The baked variant a colour frame of `scene` into `target` draws with, if any. The heat
    /// view has a program of its own, with no baked variants.
    pub fn baked_for(&self, scene: &Scene, target: &Target) -> Option<&Program> {
        let (flags, program) = self.baked.as_ref()?;
        let drawn = scene.view == View::Shaded && self.bakes(target);
        (drawn && *flags == self.baked_flags(scene)).then_some(program.as_ref())
    }

    /// From now on, every frame counts its primitives and times its passes on the GPU
    /// (non-blocking timer queries, read a frame or two late).
    pub fn enable_stats(&self, gpu: &Gpu) {
        self.queries.get_or_init(|| FrameQueries::new(gpu));
    }

    /// The newest frame whose counters have come back (None before any, or when disabled).
    pub fn stats(&self) -> Option<FrameStats> {
        self.queries.get().and_then(FrameQueries::latest)
    }

    /// Waits for the counters of the last frame drawn (for one-off frames such as a shot).
    pub fn wait_stats(&self) -> Option<FrameStats> {
        self.queries.get().and_then(FrameQueries::wait)
    }

    /// Marks the end of a pass drawn by someone else after [`Renderer::draw`] in the same
    /// frame (the window's overlay).
    pub fn stamp_overlay(&self) {
        self.stamp(Some(Pass::Overlay));
    }

    fn stamp(&self, pass: Option<Pass>) {
        if let Some(q) = self.queries.get() {
            q.stamp(pass);
        }
    }

    /// Draws one frame of `scene` into `target`.
    pub fn draw(&self, gpu: &Gpu, scene: &Scene, target: &Target, output: Output) {
        if let Some(q) = self.queries.get() {
            q.begin_frame();
        }
        let (w, h) = target.size();
        gpu.bind_target(target);
        gpu.frame_state();
        gpu.clear(match output {
            Output::Color => scene::CLEAR_COLOR,
            _ => [0.0; 4],
        });
        check_pass(gpu, format_args!("a GL call before Renderer::draw"));
        let view = scene.view();
        let baked = match output {
            Output::Color => self.baked_for(scene, target),
            _ => None,
        };
        for (index, &eye) in scene.stereo.eyes().iter().enumerate() {
            let viewport = eye_viewport(gpu, scene, index, eye, (w, h));
            // Each eye keeps the full-target frustum (half side-by-side squeezes the image),
            // in logical pixels: a HiDPI target shows the scale-1 picture, sharper.
            let (lw, lh) = scene.logical_size(w, h);
            let proj = camera::projection(lw, lh, eye);
            let frame = surface::EyeFrame {
                view,
                proj,
                viewport,
                target: (w, h),
            };
            self.draw_eye(gpu, scene, eye, &frame, output, baked);
        }
        gpu.color_mask(true, true, true);
    }

    /// One eye's passes: the surface, then (in colour) the decorations.
    fn draw_eye(
        &self,
        gpu: &Gpu,
        scene: &Scene,
        eye: Eye,
        frame: &surface::EyeFrame,
        output: Output,
        baked: Option<&Program>,
    ) {
        if let Some(q) = self.queries.get() {
            q.begin_primitives();
        }
        self.draw_surface(gpu, scene, frame, output, baked);
        if let Some(q) = self.queries.get() {
            q.end_primitives();
            q.stamp(Some(Pass::Surface));
        }
        check_pass(
            gpu,
            format_args!("the surface pass ({eye:?} eye, {output:?})"),
        );
        if output == Output::Color {
            // Stereo: the raster threads draw this eye's surface while this thread goes
            // on. A mono frame has nothing to overlap but its decorations, and they then
            // compete with the raster threads for the cores: its swap is its only flush.
            if scene.stereo.eyes().len() > 1 {
                gpu.flush();
            }
            self.draw_decorations(scene, frame.view, frame.proj, frame.viewport);
            self.stamp(Some(Pass::Deco));
            check_pass(gpu, format_args!("the decoration pass ({eye:?} eye)"));
        }
    }

    /// Which colour frames draw with the scene's state built in (the default: [`Baking::Window`]).
    pub fn set_baking(&mut self, baking: Baking) {
        self.baking = baking;
    }
}

/// The `index`-th eye's viewport size in pixels within a `(w, h)` target, its viewport and
/// colour mask set for the stereo mode.
fn eye_viewport(
    gpu: &Gpu,
    scene: &Scene,
    index: usize,
    eye: Eye,
    (w, h): (u32, u32),
) -> (u32, u32) {
    match scene.stereo {
        Stereo::Mono | Stereo::Left | Stereo::Right => (w, h),
        Stereo::Anaglyph => {
            if index == 1 {
                gpu.clear_depth();
            }
            let left = eye == Eye::Left;
            gpu.color_mask(left, !left, !left);
            (w, h)
        }
        Stereo::Double => {
            let half = w / 2;
            let x = if eye == Eye::Left { 0 } else { half };
            let width = if eye == Eye::Left { half } else { w - half };
            gpu.viewport(x, 0, width, h);
            (width, h)
        }
    }
}
