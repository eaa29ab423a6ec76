//! `shade`, `texel` and `project`: the lab's lighting, its textures and its camera on the CPU,
//! for checks that hold what was drawn to an independent evaluation (docs/instructors.md,
//! "Write your own checks").

use super::{Calls, Reply, Request, Res};
use crate::scene::camera::{self, Eye};
use crate::scene::shading::blinn_phong;
use crate::scene::MATERIAL_DIFFUSE;
use crate::script::number;
use glam::Vec3;
use rhai::{Array, Dynamic, Engine, Map};

/// The vector `map` holds under the names `x`, `y`, `z` (prefixed: `nx`, `ny`, `nz`).
fn vec3(what: &str, map: &Map, prefix: &str) -> Res<Vec3> {
    let get = |axis: &str| -> Res<f32> {
        let key = format!("{prefix}{axis}");
        let value = map.get(key.as_str()).ok_or_else(|| {
            format!("{what}: the probe has no `{key}` (pass what probe() returns)")
        })?;
        Ok(number(value)? as f32)
    };
    Ok(Vec3::new(get("x")?, get("y")?, get("z")?))
}

/// `[r, g, b]` as a colour.
fn colour(what: &str, rgb: &Array) -> Res<Vec3> {
    match rgb.as_slice() {
        [r, g, b] => Ok(Vec3::new(
            number(r)? as f32,
            number(g)? as f32,
            number(b)? as f32,
        )),
        _ => Err(format!("{what}: a colour is [r, g, b], got {} values", rgb.len()).into()),
    }
}

fn out(c: Vec3, slope: f32) -> Map {
    let mut m = Map::new();
    for (name, v) in [("r", c.x), ("g", c.y), ("b", c.z), ("slope", slope)] {
        m.insert(name.into(), Dynamic::from_float(v as f64));
    }
    m
}

impl Calls {
    /// Blinn-Phong at the probe's drawn point and normal, for the closure's scene.
    fn shade(&self, probe: &Map, diffuse: Vec3) -> Res<Map> {
        let p = vec3("shade()", probe, "")?;
        let n = vec3("shade()", probe, "n")?;
        let shaded = self.session(|s| Ok(blinn_phong(&s.scene, p, n, diffuse)))?;
        let s = shaded.ok_or("shade() works inside at() and bind() closures")?;
        // The framebuffer keeps [0, 1].
        Ok(out(s.color.clamp(Vec3::ZERO, Vec3::ONE), s.specular_slope))
    }

    /// The world point `p` on screen: `px`, `py` in logical pixels from the top left (as
    /// `probe` counts them), `depth` in NDC and the clip-space `w`, through the centre eye
    /// over the whole frame, the view that adaptive and deviation levels measure with
    /// (render/surface.rs).
    fn project(&self, p: Vec3) -> Res<Map> {
        let seen = self.session(|s| {
            let scene = &s.scene;
            let (w, h) = scene.logical_size(scene.viewport.0, scene.viewport.1);
            let view_proj = scene.projection(Eye::Mono) * scene.view();
            let clip_w = (view_proj * p.extend(1.0)).w;
            Ok(camera::project(view_proj, w, h, p).map(|(x, y, depth)| (x, y, depth, clip_w)))
        })?;
        let seen = seen.ok_or("project() works inside at() and bind() closures")?;
        let (px, py, depth, w) = seen.ok_or_else(|| {
            format!(
                "project({}, {}, {}): the point is behind the camera, it has no pixel",
                p.x, p.y, p.z
            )
        })?;
        let mut m = Map::new();
        for (name, v) in [("px", px), ("py", py), ("depth", depth), ("w", w)] {
            m.insert(name.into(), Dynamic::from_float(v as f64));
        }
        Ok(m)
    }
}

pub(super) fn register(engine: &mut Engine, calls: &Calls) {
    let c = calls.clone();
    engine.register_fn("shade", move |probe: Map| -> Res<Map> {
        c.shade(&probe, Vec3::splat(MATERIAL_DIFFUSE))
    });
    let c = calls.clone();
    engine.register_fn("shade", move |probe: Map, diffuse: Array| -> Res<Map> {
        c.shade(&probe, colour("shade()", &diffuse)?)
    });
    let c = calls.clone();
    engine.register_fn(
        "project",
        move |x: Dynamic, y: Dynamic, z: Dynamic| -> Res<Map> {
            let p = Vec3::new(number(&x)? as f32, number(&y)? as f32, number(&z)? as f32);
            c.project(p)
        },
    );
    let c = calls.clone();
    engine.register_fn(
        "texel",
        move |texture: Dynamic, u: Dynamic, v: Dynamic| -> Res<Array> {
            let (t, u, v) = (number(&texture)?, number(&u)?, number(&v)?);
            if t.fract() != 0.0 || t < 1.0 {
                return Err(format!("texel({t}, …): textures are numbered from 1").into());
            }
            let request = |_| Request::Texel(t as usize, u, v);
            let Reply::Texel(rgb) = c.ask("texel", request)? else {
                return Err("texel(): the renderer answered something else".into());
            };
            Ok(rgb
                .map_err(|e| e.to_string())?
                .iter()
                .map(|&x| Dynamic::from_float(x as f64))
                .collect())
        },
    );
}
