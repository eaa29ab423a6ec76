//! The scene and timeline functions a script can call, and where each call goes.
//!
//! Inside a `bind(key, f)` or `at(t, f)` closure, a [`Session`] holds a copy of the scene:
//! `press`, `set`, `get` and `camera` change it at once, `probe` and `height` ask the
//! [`Host`] (the renderer's thread) for what is on screen, and `tween`, `caption`,
//! `screenshot` and `assert` come back as actions for the player. At the top level of a
//! script there is no scene yet: the same calls are scheduled on the script's [`Timeline`]
//! at its cursor, which `wait` moves on.

pub use super::bridge::{Host, Probe};
use super::bridge::{Link, Reply, Request};
use super::number;
use super::timeline::{Action, CameraPath, Easing, Event, Keyframe, Timeline};
use crate::scene::props::Value;
use crate::scene::{Command, Effect, Key, Scene};
use crate::tolerance::Tolerance;
use rhai::{Dynamic, Engine, EvalAltResult, FnPtr, Map, NativeCallContext, Position};
use std::sync::{Arc, Mutex};

type Res<T> = Result<T, Box<EvalAltResult>>;

/// A closure at work: the scene it changes, and what it asks of the player.
pub(crate) struct Session {
    pub scene: Scene,
    pub effects: Vec<Effect>,
    /// (seconds from now, action, where the script asked for it).
    pub actions: Vec<(f64, Action, Position)>,
    /// Asserts that ran and held (a failed one comes back as an action).
    pub asserts: usize,
    pub link: Option<Link>,
}

pub(crate) type Slot = Arc<Mutex<Option<Session>>>;
pub(crate) type Recorder = Arc<Mutex<Timeline>>;

fn with_session<T>(
    slot: &Slot,
    f: impl FnOnce(&mut Session) -> Result<T, String>,
) -> Res<Option<T>> {
    let mut guard = slot
        .lock()
        .map_err(|_| "the scene is unavailable".to_string())?;
    match guard.as_mut() {
        Some(session) => f(session).map(Some).map_err(Into::into),
        None => Ok(None),
    }
}

/// Whether a closure is running (else the script's top level is).
fn in_closure(slot: &Slot) -> Res<bool> {
    Ok(with_session(slot, |_| Ok(()))?.is_some())
}

fn with_timeline<T>(rec: &Recorder, f: impl FnOnce(&mut Timeline) -> Result<T, String>) -> Res<T> {
    let mut guard = rec
        .lock()
        .map_err(|_| "the timeline is unavailable".to_string())?;
    f(&mut guard).map_err(Into::into)
}

/// Schedules `action` at the cursor (+ `offset`) at the top level, or hands it to the player
/// inside a closure (where `offset` counts from now).
fn schedule(slot: &Slot, rec: &Recorder, action: Action, offset: f64, pos: Position) -> Res<()> {
    let inside = with_session(slot, |s| {
        s.actions.push((offset, action.clone(), pos));
        Ok(())
    })?;
    if inside.is_none() {
        with_timeline(rec, |tl| {
            tl.events.push(Event {
                t: tl.cursor + offset,
                action,
                pos,
            });
            Ok(())
        })?;
    }
    Ok(())
}

/// Mouse commands: applied now inside a closure, scheduled at the cursor at the top level.
fn mouse(slot: &Slot, rec: &Recorder, commands: Vec<Command>, pos: Position) -> Res<()> {
    let done = with_session(slot, |session| {
        for c in commands.clone() {
            let effect = session.scene.apply(c);
            session.effects.push(effect);
        }
        Ok(())
    })?;
    if done.is_none() {
        schedule(slot, rec, Action::Commands(commands), 0.0, pos)?;
    }
    Ok(())
}

fn seconds(what: &str, v: &Dynamic) -> Res<f64> {
    let s = number(v)?;
    if !s.is_finite() || s < 0.0 {
        return Err(format!("{what}: expected seconds >= 0, got {s}").into());
    }
    Ok(s)
}

pub(crate) fn to_value(value: &Dynamic) -> Value {
    if let Ok(b) = value.as_bool() {
        Value::Bool(b)
    } else if let Ok(i) = value.as_int() {
        Value::Int(i)
    } else if let Ok(f) = value.as_float() {
        Value::Float(f)
    } else {
        Value::Str(value.to_string())
    }
}

fn from_value(v: Value) -> Dynamic {
    match v {
        Value::Bool(b) => Dynamic::from_bool(b),
        Value::Int(i) => Dynamic::from_int(i),
        Value::Float(f) => Dynamic::from_float(f),
        Value::Str(t) => Dynamic::from(t),
    }
}

fn easing(name: &str) -> Res<Easing> {
    Easing::parse(name)
        .ok_or_else(|| format!("unknown easing {name:?}; the easings are {}", Easing::NAMES).into())
}

/// `#{min_score: .., pixel_threshold: .., max_bad_fraction: ..}` over `base`.
fn tolerance(base: Tolerance, map: &Map) -> Res<Tolerance> {
    let mut t = base;
    for (k, v) in map {
        let x = number(v)?;
        match k.as_str() {
            "min_score" => t.min_score = x,
            "pixel_threshold" => t.pixel_threshold = x as f32,
            "max_bad_fraction" => t.max_bad_fraction = x,
            other => {
                return Err(format!(
                    "tolerance: unknown field {other:?}; the fields are min_score, pixel_threshold, max_bad_fraction"
                )
                .into())
            }
        }
    }
    Ok(t)
}

fn screenshot_name(name: &str) -> Res<()> {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if ok {
        Ok(())
    } else {
        Err(format!(
            "screenshot({name:?}): a name of letters, digits, - _ . please (it names a PNG file)"
        )
        .into())
    }
}

fn keyframe(i: usize, map: &Map) -> Res<Keyframe> {
    let field = |name: &str| -> Res<f64> {
        let v = map.get(name).ok_or_else(|| {
            format!("camera_path: key {i} has no {name:?} (each key is #{{t, theta, phi, dist}})")
        })?;
        let x = number(v)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!("camera_path: key {i}: {name} is {x}").into())
        }
    };
    Ok(Keyframe {
        t: field("t")?,
        theta: field("theta")?,
        phi: field("phi")?,
        dist: field("dist")?,
    })
}

/// Asks the host through the session's link; an error outside `relief test`/`record`.
fn ask(slot: &Slot, what: &str, request: impl FnOnce(Scene) -> Request) -> Res<Reply> {
    let reply = with_session(slot, |s| {
        let link = s.link.as_ref().ok_or_else(|| {
            format!("{what}() needs the renderer: it works in `relief test` and `relief record` timelines")
        })?;
        link.requests
            .send(request(s.scene.clone()))
            .map_err(|_| format!("{what}(): the renderer has gone"))?;
        link.replies
            .recv()
            .map_err(|_| format!("{what}(): the renderer has gone"))
    })?;
    reply.ok_or_else(|| format!("{what}() works inside at() and bind() closures").into())
}

/// Registers press/set/get/camera, the timeline calls, probe/height and assert.
pub(crate) fn register(engine: &mut Engine, slot: &Slot, rec: &Recorder) {
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn("press", move |ctx: NativeCallContext, key: &str| -> Res<()> {
        let k = Key::parse(key)
            .ok()
            .or_else(|| Key::parse_bindable(key))
            .ok_or_else(|| format!("press({key:?}): not a key (a letter, a digit or a key name such as PAGEUP)"))?;
        let done = with_session(&s, |session| {
            let effect = session.scene.apply(Command::Key(k));
            session.effects.push(effect);
            Ok(())
        })?;
        if done.is_none() {
            schedule(&s, &r, Action::Key(k), 0.0, ctx.call_position())?;
        }
        Ok(())
    });
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn(
        "set",
        move |ctx: NativeCallContext, name: &str, value: Dynamic| -> Res<()> {
            let v = to_value(&value);
            let done = with_session(&s, |session| {
                session
                    .scene
                    .set(name, v.clone())
                    .map_err(|e| e.to_string())
            })?;
            if done.is_none() {
                schedule(
                    &s,
                    &r,
                    Action::Set(name.to_string(), v),
                    0.0,
                    ctx.call_position(),
                )?;
            }
            Ok(())
        },
    );
    let s = slot.clone();
    engine.register_fn("get", move |name: &str| -> Res<Dynamic> {
        with_session(&s, |session| {
            session
                .scene
                .get(name)
                .map(from_value)
                .map_err(|e| e.to_string())
        })?
        .ok_or_else(|| {
            "get() works inside at() and bind() closures (the scene exists once it plays)".into()
        })
    });
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn(
        "camera",
        move |ctx: NativeCallContext, theta: Dynamic, phi: Dynamic, dist: Dynamic| -> Res<()> {
            let (theta, phi, dist) = (number(&theta)?, number(&phi)?, number(&dist)?);
            let done = with_session(&s, |session| {
                for (name, v) in [
                    ("camera_theta", theta),
                    ("camera_phi", phi),
                    ("camera_dist", dist),
                ] {
                    session
                        .scene
                        .set(name, Value::Float(v))
                        .map_err(|e| e.to_string())?;
                }
                Ok(())
            })?;
            if done.is_none() {
                schedule(
                    &s,
                    &r,
                    Action::Camera(theta, phi, dist),
                    0.0,
                    ctx.call_position(),
                )?;
            }
            Ok(())
        },
    );
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn(
        "drag",
        move |ctx: NativeCallContext, button: &str, dx: Dynamic, dy: Dynamic| -> Res<()> {
            let (dx, dy) = (number(&dx)? as f32, number(&dy)? as f32);
            let commands = match button {
                "left" => vec![Command::Orbit { dx, dy }],
                "middle" => vec![Command::LightDepth { dy }],
                other => {
                    return Err(format!("drag({other:?}, ..): the buttons that drag are \"left\" (orbit) and \"middle\" (light depth)").into())
                }
            };
            mouse(&s, &r, commands, ctx.call_position())
        },
    );
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn(
        "click",
        move |ctx: NativeCallContext, button: &str, px: Dynamic, py: Dynamic| -> Res<()> {
            let (x, y) = (number(&px)? as f32, number(&py)? as f32);
            let commands = match button {
                // As the window does: the press picks the nearest light, right moves it there.
                "right" => vec![Command::PickLight { x, y }, Command::LightToCursor { x, y }],
                "middle" => vec![Command::PickLight { x, y }],
                other => {
                    return Err(format!("click({other:?}, ..): the buttons that click are \"right\" (move the light under the cursor) and \"middle\" (pick a light)").into())
                }
            };
            mouse(&s, &r, commands, ctx.call_position())
        },
    );
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn("at", move |ctx: NativeCallContext, t: Dynamic, f: FnPtr| -> Res<()> {
        let t = seconds("at", &t)?;
        if f.is_curried() {
            return Err("at(): a closure that captures variables can't be scheduled; use a function or a closure without captures".into());
        }
        schedule(&s, &r, Action::Call(f), t, ctx.call_position())
    });
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn("wait", move |seconds_: Dynamic| -> Res<()> {
        let dt = seconds("wait", &seconds_)?;
        if in_closure(&s)? {
            return Err(
                "wait() works at the top level of a script; inside a closure use at(seconds, f)"
                    .into(),
            );
        }
        with_timeline(&r, |tl| {
            tl.cursor += dt;
            Ok(())
        })
    });
    let tween = {
        let (s, r) = (slot.clone(), rec.clone());
        move |pos: Position, name: &str, to: Dynamic, duration: Dynamic, ease: &str| -> Res<()> {
            let to = number(&to)?;
            let duration = seconds("tween", &duration)?;
            let easing = easing(ease)?;
            let action = Action::Tween {
                name: name.to_string(),
                to,
                duration,
                easing,
            };
            schedule(&s, &r, action, 0.0, pos)
        }
    };
    let t2 = tween.clone();
    engine.register_fn(
        "tween",
        move |ctx: NativeCallContext, name: &str, to: Dynamic, d: Dynamic| {
            tween(ctx.call_position(), name, to, d, "linear")
        },
    );
    engine.register_fn(
        "tween",
        move |ctx: NativeCallContext, name: &str, to: Dynamic, d: Dynamic, ease: &str| {
            t2(ctx.call_position(), name, to, d, ease)
        },
    );
    let (s, r) = (slot.clone(), rec.clone());
    engine.register_fn(
        "caption",
        move |ctx: NativeCallContext, text: &str, duration: Dynamic| -> Res<()> {
            let duration = seconds("caption", &duration)?;
            let action = Action::Caption {
                text: text.to_string(),
                duration,
            };
            schedule(&s, &r, action, 0.0, ctx.call_position())
        },
    );
    let screenshot = {
        let (s, r) = (slot.clone(), rec.clone());
        move |pos: Position, name: &str, tol: Option<Map>| -> Res<()> {
            screenshot_name(name)?;
            let base = with_timeline(&r, |tl| {
                if tl.screenshots().any(|n| n == name) {
                    return Err(format!(
                        "screenshot({name:?}): the name is taken already in this script"
                    ));
                }
                Ok(tl.tolerance)
            })?;
            let tolerance = match tol {
                Some(map) => tolerance(base, &map)?,
                None => base,
            };
            let action = Action::Screenshot {
                name: name.to_string(),
                tolerance,
            };
            schedule(&s, &r, action, 0.0, pos)
        }
    };
    let shot2 = screenshot.clone();
    engine.register_fn("screenshot", move |ctx: NativeCallContext, name: &str| {
        screenshot(ctx.call_position(), name, None)
    });
    engine.register_fn(
        "screenshot",
        move |ctx: NativeCallContext, name: &str, tol: Map| {
            shot2(ctx.call_position(), name, Some(tol))
        },
    );
    let r = rec.clone();
    engine.register_fn("tolerance", move |map: Map| -> Res<()> {
        let mut t = with_timeline(&r, |tl| Ok(tl.tolerance))?;
        t = tolerance(t, &map)?;
        with_timeline(&r, |tl| {
            tl.tolerance = t;
            Ok(())
        })
    });
    let r = rec.clone();
    engine.register_fn("size", move |w: Dynamic, h: Dynamic| -> Res<()> {
        let (w, h) = (number(&w)?, number(&h)?);
        if w.fract() != 0.0 || h.fract() != 0.0 {
            return Err(format!("size({w}, {h}): whole pixels please").into());
        }
        let (w, h) = (w as i64, h as i64);
        if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
            return Err(format!("size({w}, {h}): each side is 1..=16384 pixels").into());
        }
        with_timeline(&r, |tl| {
            tl.size = Some((w as u32, h as u32));
            Ok(())
        })
    });
    let camera_path = {
        let (s, r) = (slot.clone(), rec.clone());
        move |keys: rhai::Array, options: Option<Map>| -> Res<()> {
            if in_closure(&s)? {
                return Err("camera_path() works at the top level of a script".into());
            }
            let mut frames = Vec::new();
            for (i, k) in keys.iter().enumerate() {
                let map = k.read_lock::<Map>().ok_or_else(|| {
                    format!("camera_path: key {i} is not a map #{{t, theta, phi, dist}}")
                })?;
                frames.push(keyframe(i, &map)?);
            }
            let mut ease = Easing::Linear;
            for (k, v) in options.iter().flatten() {
                match k.as_str() {
                    "easing" => ease = easing(&v.to_string())?,
                    other => {
                        return Err(format!(
                            "camera_path: unknown option {other:?} (the option is easing)"
                        )
                        .into())
                    }
                }
            }
            with_timeline(&r, |tl| {
                for f in &mut frames {
                    f.t += tl.cursor;
                }
                tl.paths.push(CameraPath::new(frames, ease)?);
                Ok(())
            })
        }
    };
    let cp2 = camera_path.clone();
    engine.register_fn("camera_path", move |keys: rhai::Array| {
        camera_path(keys, None)
    });
    engine.register_fn("camera_path", move |keys: rhai::Array, options: Map| {
        cp2(keys, Some(options))
    });
    let s = slot.clone();
    engine.register_fn("probe", move |px: Dynamic, py: Dynamic| -> Res<Map> {
        let (px, py) = (number(&px)?, number(&py)?);
        let Reply::Probe(result) = ask(&s, "probe", |scene| Request::Probe(scene, px, py))? else {
            return Err("probe(): the renderer answered something else".into());
        };
        let p = result?;
        let mut m = Map::new();
        m.insert("hit".into(), Dynamic::from_bool(p.hit));
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            m.insert((*axis).into(), Dynamic::from_float(p.position[i] as f64));
            m.insert(
                format!("n{axis}").into(),
                Dynamic::from_float(p.normal[i] as f64),
            );
            m.insert(
                format!("s{axis}").into(),
                Dynamic::from_float(p.surface_position[i] as f64),
            );
            m.insert(
                format!("sn{axis}").into(),
                Dynamic::from_float(p.surface_normal[i] as f64),
            );
        }
        for (i, c) in ["r", "g", "b"].iter().enumerate() {
            m.insert((*c).into(), Dynamic::from_float(p.color[i] as f64));
        }
        Ok(m)
    });
    let s = slot.clone();
    engine.register_fn("height", move |x: Dynamic, y: Dynamic| -> Res<f64> {
        let (x, y) = (number(&x)?, number(&y)?);
        let Reply::Height(result) = ask(&s, "height", |scene| Request::Height(scene, x, y))? else {
            return Err("height(): the renderer answered something else".into());
        };
        Ok(result?)
    });
    let assert = {
        let (s, r) = (slot.clone(), rec.clone());
        move |pos: Position, cond: bool, message: String| -> Res<()> {
            if cond {
                let inside = with_session(&s, |session| {
                    session.asserts += 1;
                    Ok(())
                })?;
                if inside.is_none() {
                    with_timeline(&r, |tl| {
                        tl.passed += 1;
                        Ok(())
                    })?;
                }
                return Ok(());
            }
            schedule(&s, &r, Action::Fail(message), 0.0, pos)
        }
    };
    let a2 = assert.clone();
    engine.register_fn(
        "assert",
        move |ctx: NativeCallContext, cond: bool, message: &str| {
            assert(ctx.call_position(), cond, message.to_string())
        },
    );
    engine.register_fn("assert", move |ctx: NativeCallContext, cond: bool| {
        a2(ctx.call_position(), cond, "assertion failed".to_string())
    });
}
