//! The scene: plain data plus `apply(Command)`, holding all the behaviour of the key table.
//!
//! Nothing here touches GL. The window, `relief shot --keys`, and scripts all turn their input
//! into [`Command`]s and feed them to [`Scene::apply`], so each behaviour exists once and is
//! unit-tested without a context.

pub mod camera;
pub mod compare;
mod effect;
pub mod functions;
pub mod keys;
pub mod props;
mod screen;
mod setup;
pub mod shading;
pub mod tess;

use camera::{Camera, Eye};
pub use compare::Compare;
use effect::effect_of;
pub use effect::Effect;
use glam::Vec3;
pub use keys::Key;
pub use setup::{BindingError, SetupError};
pub use tess::{TessMode, View};

pub const TESS_MIN: u32 = 1;
pub const TESS_MAX: u32 = 64;
pub const TESS_DEFAULT: u32 = 40;
/// facteurZ step for PLUS/MINUS and one wheel notch.
pub const Z_SCALE_STEP: f32 = 0.1;
/// facteurZ stays within ±this.
pub const Z_SCALE_LIMIT: f32 = 10.0;
/// A light moves by this much per arrow/page key.
pub const LIGHT_STEP: f32 = 0.1;
/// Middle drag: world units of depth per pixel of vertical motion.
pub const LIGHT_DEPTH_PER_PX: f32 = 0.01;

/// Animation rates, per second of scene time (the course's 0.01, 0.4° and 0.7° per frame at 60 Hz).
pub const ANIM_Z_RATE: f32 = 0.6;
pub const ANIM_THETA_RATE: f32 = 24.0;
pub const ANIM_PHI_RATE: f32 = 42.0;
pub const ANIM_PHI_RANGE: (f32, f32) = (5.0, 175.0);

/// The light positions at start and after key `0`, in world space.
pub const LIGHT_DEFAULTS: [Vec3; 2] = [Vec3::new(-0.7, -1.0, 1.5), Vec3::new(0.7, -1.0, 1.5)];
pub const LIGHT_AMBIENT: f32 = 0.2;
/// The light model's ambient term (the lab's: none).
pub const GLOBAL_AMBIENT: f32 = 0.0;
pub const LIGHT_DIFFUSE: f32 = 0.4;
pub const LIGHT_SPECULAR: f32 = 0.6;
pub const MATERIAL_AMBIENT: f32 = 0.2;
pub const MATERIAL_DIFFUSE: f32 = 1.0;
pub const MATERIAL_SPECULAR: f32 = 1.0;
pub const MATERIAL_SHININESS: f32 = 500.0;
pub const CLEAR_COLOR: [f32; 4] = [0.2, 0.2, 0.2, 1.0];

/// Stereo display modes, cycled by `s`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Stereo {
    #[default]
    Mono,
    Anaglyph,
    Double,
    /// Only the left eye, full frame (not in the `s` cycle; for stereo pairs and tests).
    Left,
    /// Only the right eye, full frame.
    Right,
}

impl Stereo {
    pub const ALL: [Stereo; 5] = [
        Stereo::Mono,
        Stereo::Anaglyph,
        Stereo::Double,
        Stereo::Left,
        Stereo::Right,
    ];
    pub const NAMES: [&'static str; 5] = ["mono", "anaglyph", "double", "left", "right"];

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The `s` key: mono → anaglyph → double → mono (a single eye goes back to mono).
    pub fn next(self) -> Stereo {
        match self {
            Stereo::Mono => Stereo::Anaglyph,
            Stereo::Anaglyph => Stereo::Double,
            Stereo::Double | Stereo::Left | Stereo::Right => Stereo::Mono,
        }
    }

    /// The eyes drawn in this mode, in drawing order.
    pub fn eyes(self) -> &'static [Eye] {
        match self {
            Stereo::Mono => &[Eye::Mono],
            Stereo::Left => &[Eye::Left],
            Stereo::Right => &[Eye::Right],
            Stereo::Anaglyph | Stereo::Double => &[Eye::Left, Eye::Right],
        }
    }
}

/// A script param's current value and range (`param(name, default, min, max)`).
#[derive(Clone, Debug, PartialEq)]
pub struct ParamValue {
    pub name: String,
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

/// Everything an input can ask of the scene.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// A key of the key table; see [`Scene::apply`] for what each does.
    Key(Key),
    /// Left drag by (dx, dy) logical pixels (mouse positions are all in logical pixels:
    /// device pixels divided by [`Scene::scale`]).
    Orbit { dx: f32, dy: f32 },
    /// Mouse wheel, in notches (positive away from the user).
    Wheel(f32),
    /// Middle or right press at a window pixel: selects the nearest light on screen.
    PickLight { x: f32, y: f32 },
    /// Middle drag: moves the selected light in depth by dy logical pixels.
    LightDepth { dy: f32 },
    /// Right button: moves the selected light under the cursor, keeping its depth.
    LightToCursor { x: f32, y: f32 },
    /// The window (or off-screen target) is now this many device pixels.
    Resize { width: u32, height: u32 },
    /// Device pixels per logical pixel (the window's scale factor: 2 on a Retina screen,
    /// 1.5 at 150 % Windows scaling). Non-finite or non-positive values are ignored.
    Scale(f32),
    /// Scene time passes; the animation moves only when it is not paused.
    Advance(f64),
    /// How many textures are loaded (the t/c/e cycles are 0..=count).
    TextureCount(usize),
    /// The scripts' surfaces (index 0 is flat), after a (re)load.
    Surfaces(Vec<String>),
    /// The scripts' params after a (re)load; a param that stays keeps its value.
    Params(Vec<ParamValue>),
    /// The keys that the scripts bind, after a (re)load.
    Bindings(Vec<Key>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub tess_inner: u32,
    pub tess_outer: u32,
    /// The square is cut into `patches` × `patches` patches (1, the lab's single patch, to
    /// [`tess::PATCHES_MAX`]).
    pub patches: u32,
    pub tess_mode: TessMode,
    /// Adaptive mode's target edge length in logical pixels.
    pub tess_pixels: f32,
    /// Deviation mode's most a chord may leave the curve, in logical pixels.
    pub tess_deviation: f32,
    pub view: View,
    /// Key r: yours, the reference or their difference.
    pub compare: Compare,
    /// facteurZ.
    pub z_scale: f32,
    pub function: usize,
    /// The surfaces of the `f` cycle: `[0]` is flat, the rest come from the scripts.
    pub function_names: Vec<String>,
    /// The scripts' params, set with `--set NAME=V` and `set()` like properties.
    pub params: Vec<ParamValue>,
    /// Keys that scripts bind (`bind(key, f)`); they run the script instead of the table.
    pub bindings: Vec<Key>,
    /// 0 = none, else 1-based texture index.
    pub displace_texture: usize,
    pub color_texture: usize,
    pub texture_count: usize,
    pub displace: bool,
    pub show_normals: bool,
    pub wireframe: bool,
    pub axes: bool,
    /// The box, the axes, the light spheres and rays drawn over the surface (no key: a
    /// script's or `--set`'s, for a frame of the surface alone).
    pub decorations: bool,
    pub stereo: Stereo,
    pub lights: [Vec3; 2],
    /// The light that the keys and the mouse move.
    pub light: usize,
    pub light_positional: bool,
    pub local_viewer: bool,
    pub camera: Camera,
    pub paused: bool,
    /// Scene time in seconds; it runs while the animation is not paused.
    pub time: f64,
    /// The frame in device pixels.
    pub viewport: (u32, u32),
    /// Device pixels per logical pixel; the frustum and the mouse count logical pixels, so a
    /// HiDPI window frames the scene as a scale-1 one does, only sharper. 1 headless.
    pub scale: f32,
    anim_z_dir: f32,
    anim_phi_dir: f32,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            tess_inner: TESS_DEFAULT,
            tess_outer: TESS_DEFAULT,
            patches: 1,
            tess_mode: TessMode::Fixed,
            tess_pixels: tess::TESS_PIXELS_DEFAULT,
            tess_deviation: tess::TESS_DEVIATION_DEFAULT,
            view: View::Shaded,
            compare: Compare::Yours,
            z_scale: 1.0,
            function: 1,
            function_names: functions::NAMES.iter().map(|n| n.to_string()).collect(),
            params: Vec::new(),
            bindings: Vec::new(),
            displace_texture: 0,
            color_texture: 0,
            texture_count: 0,
            displace: true,
            show_normals: false,
            wireframe: false,
            axes: true,
            decorations: true,
            stereo: Stereo::Mono,
            lights: LIGHT_DEFAULTS,
            light: 0,
            light_positional: true,
            local_viewer: false,
            camera: Camera::default(),
            paused: true,
            time: 0.0,
            viewport: (900, 600),
            scale: 1.0,
            anim_z_dir: 1.0,
            anim_phi_dir: 1.0,
        }
    }
}

fn step_level(level: u32, delta: i32) -> u32 {
    (level as i64 + delta as i64).clamp(TESS_MIN as i64, TESS_MAX as i64) as u32
}

fn cycle(value: usize, count: usize) -> usize {
    (value + 1) % (count + 1)
}

/// Moves `p` at speed `rate` for `dt`, reflecting off `lo` and `hi`. Exact for any split of
/// `dt`, so recordings do not depend on the frame rate.
fn bounce(p: f32, dir: f32, rate: f32, dt: f32, lo: f32, hi: f32) -> (f32, f32) {
    let span = hi - lo;
    let period = 2.0 * span;
    let p = p.clamp(lo, hi);
    let s = if dir >= 0.0 {
        p - lo
    } else {
        period - (p - lo)
    };
    let s = (s + rate * dt).rem_euclid(period);
    if s <= span {
        (lo + s, 1.0)
    } else {
        (hi - (s - span), -1.0)
    }
}

impl Scene {
    /// Applies one command. Returns what the caller must do beyond the state change.
    pub fn apply(&mut self, command: Command) -> Effect {
        match command {
            Command::Key(key) => return self.key(key),
            Command::Orbit { dx, dy } => self.camera.orbit(dx, dy),
            Command::Wheel(notches) => self.step_z_scale(notches),
            Command::PickLight { x, y } => self.pick_light(x, y),
            Command::LightDepth { dy } => {
                let forward = (-self.camera.eye()).normalize_or_zero();
                self.lights[self.light] += forward * (-dy * LIGHT_DEPTH_PER_PX);
            }
            Command::LightToCursor { x, y } => self.light_to_cursor(x, y),
            Command::Resize { width, height } => self.viewport = (width.max(1), height.max(1)),
            Command::Scale(scale) => {
                if scale.is_finite() && scale > 0.0 {
                    self.scale = scale;
                }
            }
            Command::Advance(dt) => self.advance(dt),
            Command::Bindings(keys) => self.bindings = keys,
            Command::Params(params) => {
                let old = std::mem::take(&mut self.params);
                self.params = params
                    .into_iter()
                    .map(|mut p| {
                        if let Some(o) = old.iter().find(|o| o.name == p.name) {
                            p.value = o.value.clamp(p.min, p.max);
                        }
                        p
                    })
                    .collect();
            }
            Command::Surfaces(names) => {
                if names.is_empty() {
                    return Effect::None;
                }
                if self.function >= names.len() {
                    self.function = 0;
                }
                self.function_names = names;
            }
            Command::TextureCount(n) => {
                self.texture_count = n;
                if self.displace_texture > n {
                    self.displace_texture = 0;
                }
                if self.color_texture > n {
                    self.color_texture = 0;
                }
            }
        }
        Effect::None
    }

    fn key(&mut self, key: Key) -> Effect {
        if let Some(effect) = effect_of(key) {
            return effect;
        }
        match key {
            Key::Char('x') => self.axes = !self.axes,
            Key::Char('i') => self.tess_inner = step_level(self.tess_inner, 1),
            Key::Char('k') => self.tess_inner = step_level(self.tess_inner, -1),
            Key::Char('o') => self.tess_outer = step_level(self.tess_outer, 1),
            Key::Char('l') => self.tess_outer = step_level(self.tess_outer, -1),
            Key::Char('u') | Key::Char('j') => {
                let delta = if key == Key::Char('u') { 1 } else { -1 };
                self.tess_outer = step_level(self.tess_outer, delta);
                self.tess_inner = self.tess_outer;
            }
            Key::Plus => self.step_z_scale(1.0),
            Key::Minus => self.step_z_scale(-1.0),
            Key::Home => self.light = 1 - self.light,
            Key::Up => self.lights[self.light].x -= LIGHT_STEP,
            Key::Down => self.lights[self.light].x += LIGHT_STEP,
            Key::Left => self.lights[self.light].y -= LIGHT_STEP,
            Key::Right => self.lights[self.light].y += LIGHT_STEP,
            Key::PageUp => self.lights[self.light].z += LIGHT_STEP,
            Key::PageDown => self.lights[self.light].z -= LIGHT_STEP,
            Key::Char('p') => self.light_positional = !self.light_positional,
            Key::Char('w') => self.local_viewer = !self.local_viewer,
            Key::Char('s') => self.stereo = self.stereo.next(),
            Key::Char('0') => {
                self.function = 0;
                self.displace_texture = 0;
                self.color_texture = 0;
                self.lights = LIGHT_DEFAULTS;
                self.light = 0;
                self.light_positional = true;
            }
            Key::Char('f') => {
                self.function = (self.function + 1) % self.function_names.len().max(1);
                self.displace_texture = 0;
            }
            Key::Char('t') => {
                self.displace_texture = cycle(self.displace_texture, self.texture_count);
                if self.displace_texture != 0 {
                    self.function = 0;
                }
            }
            Key::Char('c') => self.color_texture = cycle(self.color_texture, self.texture_count),
            Key::Char('e') => {
                let next = cycle(
                    self.displace_texture.max(self.color_texture),
                    self.texture_count,
                );
                self.displace_texture = next;
                self.color_texture = next;
                if next != 0 {
                    self.function = 0;
                }
            }
            Key::Char('g') => self.wireframe = !self.wireframe,
            Key::Char('n') => self.show_normals = !self.show_normals,
            Key::Char('z') => self.displace = !self.displace,
            Key::Char('h') => {
                self.view = match self.view {
                    View::Shaded => View::Heat,
                    View::Heat => View::Shaded,
                }
            }
            Key::Char('a') => self.tess_mode = self.tess_mode.next(),
            Key::Char('r') => self.compare = self.compare.next(),
            Key::Char('m') => self.patches = tess::next_patches(self.patches),
            Key::Space => self.paused = !self.paused,
            // Those of `effect_of`, and the characters the table leaves free.
            _ => {}
        }
        Effect::None
    }

    fn step_z_scale(&mut self, steps: f32) {
        let z = self.z_scale + steps * Z_SCALE_STEP;
        // Snap to the step grid so that ten PLUS presses give exactly 2.0, not 1.9999999.
        let z = (z / Z_SCALE_STEP).round() / Z_SCALE_STEP.recip().round();
        self.z_scale = z.clamp(-Z_SCALE_LIMIT, Z_SCALE_LIMIT);
    }

    fn advance(&mut self, dt: f64) {
        if self.paused || !dt.is_finite() || dt <= 0.0 {
            return;
        }
        self.time += dt;
        let dt = dt as f32;
        (self.z_scale, self.anim_z_dir) =
            bounce(self.z_scale, self.anim_z_dir, ANIM_Z_RATE, dt, -1.0, 1.0);
        self.camera.theta =
            (self.camera.theta + ANIM_THETA_RATE * dt + 180.0).rem_euclid(360.0) - 180.0;
        let (lo, hi) = ANIM_PHI_RANGE;
        (self.camera.phi, self.anim_phi_dir) = bounce(
            self.camera.phi,
            self.anim_phi_dir,
            ANIM_PHI_RATE,
            dt,
            lo,
            hi,
        );
    }

    /// The function index actually used for displacement (0 while a texture displaces).
    pub fn active_function(&self) -> usize {
        if self.displace_texture != 0 {
            0
        } else {
            self.function
        }
    }
}

#[cfg(test)]
mod tests;
