//! The property table: one row per property with its name, kind, range, reader and writer.

use crate::scene::compare::Compare;
use crate::scene::tess::{self, TessMode, View};
use crate::scene::{camera, Scene, Stereo, TESS_MAX, TESS_MIN, Z_SCALE_LIMIT};

/// How one property is typed, bounded, read and written.
#[derive(Clone, Copy)]
pub(super) enum Access {
    /// An integer in a range that may depend on the scene (the texture count).
    Int {
        range: fn(&Scene) -> (i64, i64),
        get: fn(&Scene) -> i64,
        set: fn(&mut Scene, i64),
    },
    /// A surface: an index up to the last of the scene's surfaces, or a surface name.
    Function {
        get: fn(&Scene) -> i64,
        set: fn(&mut Scene, i64),
    },
    Float {
        range: (f64, f64),
        get: fn(&Scene) -> f64,
        set: fn(&mut Scene, f64),
    },
    Bool {
        get: fn(&Scene) -> bool,
        set: fn(&mut Scene, bool),
    },
    /// One of a few names (case-insensitive), read and written as the name's index.
    Choice {
        names: &'static [&'static str],
        /// How the error message lists them.
        expected: &'static str,
        get: fn(&Scene) -> usize,
        set: fn(&mut Scene, usize),
    },
}

/// One row of [`PROPS`].
#[derive(Clone, Copy)]
pub(super) struct Prop {
    pub name: &'static str,
    pub access: Access,
}

const TESS: fn(&Scene) -> (i64, i64) = |_| (TESS_MIN as i64, TESS_MAX as i64);
const TEXTURE: fn(&Scene) -> (i64, i64) = |s| (0, s.texture_count as i64);

/// Every property, in the order `--print-state` prints them. The scripts' params come after
/// these, with their own ranges (a param named like a property is hidden by it).
pub(super) const PROPS: &[Prop] = &[
    Prop {
        name: "tess_inner",
        access: Access::Int {
            range: TESS,
            get: |s| s.tess_inner as i64,
            set: |s, v| s.tess_inner = v as u32,
        },
    },
    Prop {
        name: "tess_outer",
        access: Access::Int {
            range: TESS,
            get: |s| s.tess_outer as i64,
            set: |s, v| s.tess_outer = v as u32,
        },
    },
    Prop {
        name: "patches",
        access: Access::Int {
            range: |_| (1, tess::PATCHES_MAX as i64),
            get: |s| s.patches as i64,
            set: |s, v| s.patches = v as u32,
        },
    },
    Prop {
        name: "tess_mode",
        access: Access::Choice {
            names: TessMode::NAMES,
            expected: "fixed, adaptive or deviation",
            get: |s| s.tess_mode as usize,
            set: |s, i| s.tess_mode = TessMode::ALL[i],
        },
    },
    Prop {
        name: "tess_pixels",
        access: Access::Float {
            range: tess::TESS_PIXELS_RANGE,
            get: |s| s.tess_pixels as f64,
            set: |s, v| s.tess_pixels = v as f32,
        },
    },
    Prop {
        name: "tess_deviation",
        access: Access::Float {
            range: tess::TESS_DEVIATION_RANGE,
            get: |s| s.tess_deviation as f64,
            set: |s, v| s.tess_deviation = v as f32,
        },
    },
    Prop {
        name: "view",
        access: Access::Choice {
            names: View::NAMES,
            expected: "shaded or heat",
            get: |s| s.view as usize,
            set: |s, i| s.view = View::ALL[i],
        },
    },
    Prop {
        name: "compare",
        access: Access::Choice {
            names: Compare::NAMES,
            expected: "yours, reference or difference",
            get: |s| s.compare as usize,
            set: |s, i| s.compare = Compare::ALL[i],
        },
    },
    Prop {
        name: "z_scale",
        access: Access::Float {
            range: (-Z_SCALE_LIMIT as f64, Z_SCALE_LIMIT as f64),
            get: |s| s.z_scale as f64,
            set: |s, v| s.z_scale = v as f32,
        },
    },
    Prop {
        name: "function",
        access: Access::Function {
            get: |s| s.function as i64,
            // A function displaces instead of a texture.
            set: |s, v| {
                s.function = v as usize;
                s.displace_texture = 0;
            },
        },
    },
    Prop {
        name: "displace_texture",
        access: Access::Int {
            range: TEXTURE,
            get: |s| s.displace_texture as i64,
            // A texture displaces instead of a function.
            set: |s, v| {
                s.displace_texture = v as usize;
                if v != 0 {
                    s.function = 0;
                }
            },
        },
    },
    Prop {
        name: "color_texture",
        access: Access::Int {
            range: TEXTURE,
            get: |s| s.color_texture as i64,
            set: |s, v| s.color_texture = v as usize,
        },
    },
    Prop {
        name: "displace",
        access: Access::Bool {
            get: |s| s.displace,
            set: |s, b| s.displace = b,
        },
    },
    Prop {
        name: "show_normals",
        access: Access::Bool {
            get: |s| s.show_normals,
            set: |s, b| s.show_normals = b,
        },
    },
    Prop {
        name: "wireframe",
        access: Access::Bool {
            get: |s| s.wireframe,
            set: |s, b| s.wireframe = b,
        },
    },
    Prop {
        name: "axes",
        access: Access::Bool {
            get: |s| s.axes,
            set: |s, b| s.axes = b,
        },
    },
    Prop {
        name: "decorations",
        access: Access::Bool {
            get: |s| s.decorations,
            set: |s, b| s.decorations = b,
        },
    },
    Prop {
        name: "stereo",
        access: Access::Choice {
            names: &Stereo::NAMES,
            expected: "mono, anaglyph or double (or left, right)",
            get: |s| s.stereo as usize,
            set: |s, i| s.stereo = Stereo::ALL[i],
        },
    },
    Prop {
        name: "light",
        access: Access::Int {
            range: |_| (0, 1),
            get: |s| s.light as i64,
            set: |s, v| s.light = v as usize,
        },
    },
    Prop {
        name: "light_positional",
        access: Access::Bool {
            get: |s| s.light_positional,
            set: |s, b| s.light_positional = b,
        },
    },
    Prop {
        name: "local_viewer",
        access: Access::Bool {
            get: |s| s.local_viewer,
            set: |s, b| s.local_viewer = b,
        },
    },
    Prop {
        name: "camera_theta",
        access: Access::Float {
            range: (-1e6, 1e6),
            get: |s| s.camera.theta as f64,
            set: |s, v| s.camera.theta = v as f32,
        },
    },
    Prop {
        name: "camera_phi",
        access: Access::Float {
            range: (camera::PHI_MIN as f64, camera::PHI_MAX as f64),
            get: |s| s.camera.phi as f64,
            set: |s, v| s.camera.phi = v as f32,
        },
    },
    Prop {
        name: "camera_dist",
        access: Access::Float {
            range: (0.1, 1000.0),
            get: |s| s.camera.dist as f64,
            set: |s, v| s.camera.dist = v as f32,
        },
    },
    Prop {
        name: "paused",
        access: Access::Bool {
            get: |s| s.paused,
            set: |s, b| s.paused = b,
        },
    },
    Prop {
        name: "time",
        access: Access::Float {
            range: (0.0, 1e9),
            get: |s| s.time,
            // While the animation runs, moving the clock forward runs it; paused, the clock
            // is simply set (scripts read it).
            set: |s, v| {
                if !s.paused && v > s.time {
                    s.apply(crate::scene::Command::Advance(v - s.time));
                }
                s.time = v;
            },
        },
    },
];

/// The property names, in the order `--print-state` prints them.
pub const NAMES: &[&str] = &names();

const fn names() -> [&'static str; PROPS.len()] {
    let mut out = [""; PROPS.len()];
    let mut i = 0;
    while i < PROPS.len() {
        out[i] = PROPS[i].name;
        i += 1;
    }
    out
}
