//! What each built-in does: at once inside a closure, or scheduled at the top level, through
//! the routing of [`Calls`].

use super::convert::{
    easing, from_value, keyframe, probe_map, screenshot_name, seconds, to_value, tolerance,
};
use super::{CallState, Calls, Reply, Request, Res, Slot, TimelineSlot};
use crate::scene::props::Value;
use crate::scene::{Command, Key};
use crate::script::bridge::COUNTERS;
use crate::script::number;
use crate::script::requirement::Requirement;
use crate::script::timeline::{within_limit, Action, CameraPath, Easing};
use rhai::{Dynamic, Engine, FnPtr, Map, NativeCallContext, Position};

/// The built-ins with two spellings (an optional last argument) share these.
impl Calls {
    fn tween(
        &self,
        pos: Position,
        name: &str,
        to: Dynamic,
        duration: Dynamic,
        ease: &str,
    ) -> Res<()> {
        let to = number(&to)?;
        let duration = seconds("tween", &duration)?;
        let easing = easing(ease)?;
        let action = Action::Tween {
            name: name.to_string(),
            to,
            duration,
            easing,
        };
        self.schedule(action, 0.0, pos)
    }

    fn screenshot(&self, pos: Position, name: &str, tol: Option<Map>) -> Res<()> {
        screenshot_name(name)?;
        let base = self.timeline(|tl| {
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
        self.schedule(action, 0.0, pos)
    }

    fn camera_path(&self, keys: rhai::Array, options: Option<Map>) -> Res<()> {
        if self.in_closure()? {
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
        self.timeline(|tl| {
            for f in &mut frames {
                f.t += tl.cursor;
                within_limit("camera_path", f.t).map_err(|e| e.to_string())?;
            }
            tl.paths
                .push(CameraPath::new(frames, ease).map_err(|e| e.to_string())?);
            Ok(())
        })
    }

    /// A held assert counts (in the closure's session, or at load); a failed one is a
    /// failure for the player.
    fn assert(&self, pos: Position, cond: bool, message: String) -> Res<()> {
        if !cond {
            return self.schedule(Action::Fail(message), 0.0, pos);
        }
        self.route(
            |session| {
                session.asserts += 1;
                Ok(())
            },
            |tl| {
                tl.passed += 1;
                Ok(())
            },
        )
    }
}

/// Registers press/set/get/camera, the mouse, the timeline calls, probe/height and assert.
pub(crate) fn register(engine: &mut Engine, slot: &Slot, rec: &TimelineSlot) {
    let calls = Calls {
        slot: slot.clone(),
        rec: rec.clone(),
    };
    scene_calls(engine, &calls);
    mouse_calls(engine, &calls);
    timeline_calls(engine, &calls);
    script_calls(engine, &calls);
    renderer_calls(engine, &calls);
    super::shading::register(engine, &calls);
    super::steps::register(engine, &calls);
}

/// press, set, get and camera: the scene now inside a closure, or at their time.
fn scene_calls(engine: &mut Engine, calls: &Calls) {
    let c = calls.clone();
    engine.register_fn("press", move |ctx: NativeCallContext, key: &str| -> Res<()> {
        let k = Key::parse(key)
            .ok()
            .or_else(|| Key::parse_bindable(key))
            .ok_or_else(|| format!("press({key:?}): not a key (a letter, a digit or a key name such as PAGEUP)"))?;
        let now = |s: &mut CallState| {
            s.apply(Command::Key(k));
            Ok(())
        };
        c.now_or_later(ctx.call_position(), now, Action::Key(k))
    });
    let c = calls.clone();
    engine.register_fn(
        "set",
        move |ctx: NativeCallContext, name: &str, value: Dynamic| -> Res<()> {
            let v = to_value(&value);
            let now = |s: &mut CallState| s.scene.set(name, v.clone()).map_err(|e| e.to_string());
            c.now_or_later(
                ctx.call_position(),
                now,
                Action::Set(name.to_string(), v.clone()),
            )
        },
    );
    let c = calls.clone();
    engine.register_fn("get", move |name: &str| -> Res<Dynamic> {
        if COUNTERS.contains(&name) {
            let Reply::Counters(result) = c.ask("get", Request::Counters)? else {
                return Err("get(): the renderer answered something else".into());
            };
            let value = result
                .map_err(|e| e.to_string())?
                .into_iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v)
                .ok_or_else(|| format!("get({name:?}): this driver gives no such counter"))?;
            return Ok(if name == "primitives" {
                Dynamic::from_int(value as i64)
            } else {
                Dynamic::from_float(value)
            });
        }
        c.session(|s| s.scene.get(name).map(from_value).map_err(|e| e.to_string()))?
            .ok_or_else(|| {
                "get() works inside at() and bind() closures (the scene exists once it plays)"
                    .into()
            })
    });
    let c = calls.clone();
    engine.register_fn(
        "camera",
        move |ctx: NativeCallContext, theta: Dynamic, phi: Dynamic, dist: Dynamic| -> Res<()> {
            let (theta, phi, dist) = (number(&theta)?, number(&phi)?, number(&dist)?);
            let now = |s: &mut CallState| {
                for (name, v) in [
                    ("camera_theta", theta),
                    ("camera_phi", phi),
                    ("camera_dist", dist),
                ] {
                    s.scene
                        .set(name, Value::Float(v))
                        .map_err(|e| e.to_string())?;
                }
                Ok(())
            };
            c.now_or_later(ctx.call_position(), now, Action::Camera(theta, phi, dist))
        },
    );
}

/// drag and click: mouse input, as the commands the window makes of it.
fn mouse_calls(engine: &mut Engine, calls: &Calls) {
    let mouse = |c: &Calls, pos: Position, commands: Vec<Command>| -> Res<()> {
        let now = |s: &mut CallState| {
            for command in commands.clone() {
                s.apply(command);
            }
            Ok(())
        };
        c.now_or_later(pos, now, Action::Commands(commands.clone()))
    };
    let c = calls.clone();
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
            mouse(&c, ctx.call_position(), commands)
        },
    );
    let c = calls.clone();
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
            mouse(&c, ctx.call_position(), commands)
        },
    );
}

/// at, wait, tween, caption and screenshot: the timeline's events.
fn timeline_calls(engine: &mut Engine, calls: &Calls) {
    let c = calls.clone();
    engine.register_fn("at", move |ctx: NativeCallContext, t: Dynamic, f: FnPtr| -> Res<()> {
        let t = seconds("at", &t)?;
        if f.is_curried() {
            return Err("at(): a closure that captures variables can't be scheduled; use a function or a closure without captures".into());
        }
        c.schedule(Action::Call(f), t, ctx.call_position())
    });
    let c = calls.clone();
    engine.register_fn("wait", move |seconds_: Dynamic| -> Res<()> {
        let dt = seconds("wait", &seconds_)?;
        if c.in_closure()? {
            return Err(
                "wait() works at the top level of a script; inside a closure use at(seconds, f)"
                    .into(),
            );
        }
        c.timeline(|tl| {
            within_limit("wait", tl.cursor + dt).map_err(|e| e.to_string())?;
            tl.cursor += dt;
            Ok(())
        })
    });
    let c = calls.clone();
    engine.register_fn(
        "tween",
        move |ctx: NativeCallContext, name: &str, to: Dynamic, d: Dynamic| {
            c.tween(ctx.call_position(), name, to, d, "linear")
        },
    );
    let c = calls.clone();
    engine.register_fn(
        "tween",
        move |ctx: NativeCallContext, name: &str, to: Dynamic, d: Dynamic, ease: &str| {
            c.tween(ctx.call_position(), name, to, d, ease)
        },
    );
    let c = calls.clone();
    engine.register_fn(
        "caption",
        move |ctx: NativeCallContext, text: &str, duration: Dynamic| -> Res<()> {
            let duration = seconds("caption", &duration)?;
            let action = Action::Caption {
                text: text.to_string(),
                duration,
            };
            c.schedule(action, 0.0, ctx.call_position())
        },
    );
    let c = calls.clone();
    engine.register_fn("screenshot", move |ctx: NativeCallContext, name: &str| {
        c.screenshot(ctx.call_position(), name, None)
    });
    let c = calls.clone();
    engine.register_fn(
        "screenshot",
        move |ctx: NativeCallContext, name: &str, tol: Map| {
            c.screenshot(ctx.call_position(), name, Some(tol))
        },
    );
}

/// tolerance, size, requirement and camera_path: what the script declares of itself.
fn script_calls(engine: &mut Engine, calls: &Calls) {
    let c = calls.clone();
    engine.register_fn("tolerance", move |map: Map| -> Res<()> {
        let mut t = c.timeline(|tl| Ok(tl.tolerance))?;
        t = tolerance(t, &map)?;
        c.timeline(|tl| {
            tl.tolerance = t;
            Ok(())
        })
    });
    let c = calls.clone();
    engine.register_fn("size", move |w: Dynamic, h: Dynamic| -> Res<()> {
        let (w, h) = (number(&w)?, number(&h)?);
        if w.fract() != 0.0 || h.fract() != 0.0 {
            return Err(format!("size({w}, {h}): whole pixels please").into());
        }
        let (w, h) = (w as i64, h as i64);
        if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
            return Err(format!("size({w}, {h}): each side is 1..=16384 pixels").into());
        }
        c.timeline(|tl| {
            tl.size = Some((w as u32, h as u32));
            Ok(())
        })
    });
    let c = calls.clone();
    engine.register_fn(
        "requirement",
        move |ctx: NativeCallContext, id: &str, title: &str, points: Dynamic| -> Res<()> {
            if c.in_closure()? {
                return Err("requirement() belongs at the top level of the script".into());
            }
            let line = ctx.call_position().line().unwrap_or(0);
            let declared =
                Requirement::new(id, title, number(&points)?, line).map_err(|e| e.to_string())?;
            c.timeline(|tl| {
                if let Some(e) = tl
                    .requirements
                    .iter()
                    .find_map(|r| declared.conflict(r, &format!("line {}", r.line)))
                {
                    return Err(e);
                }
                if !tl.requirements.iter().any(|r| r.id == declared.id) {
                    tl.requirements.push(declared);
                }
                Ok(())
            })
        },
    );
    let c = calls.clone();
    engine.register_fn("camera_path", move |keys: rhai::Array| {
        c.camera_path(keys, None)
    });
    let c = calls.clone();
    engine.register_fn("camera_path", move |keys: rhai::Array, options: Map| {
        c.camera_path(keys, Some(options))
    });
}

/// probe, height and assert: questions to the renderer, and the checks on its answers.
fn renderer_calls(engine: &mut Engine, calls: &Calls) {
    let c = calls.clone();
    engine.register_fn("probe", move |px: Dynamic, py: Dynamic| -> Res<Map> {
        let (px, py) = (number(&px)?, number(&py)?);
        let Reply::Probe(result) = c.ask("probe", |scene| Request::Probe(scene, px, py))? else {
            return Err("probe(): the renderer answered something else".into());
        };
        Ok(probe_map(&result.map_err(|e| e.to_string())?))
    });
    let c = calls.clone();
    engine.register_fn("height", move |x: Dynamic, y: Dynamic| -> Res<f64> {
        let (x, y) = (number(&x)?, number(&y)?);
        let Reply::Height(result) = c.ask("height", |scene| Request::Height(scene, x, y))? else {
            return Err("height(): the renderer answered something else".into());
        };
        Ok(result.map_err(|e| e.to_string())?)
    });
    let c = calls.clone();
    engine.register_fn(
        "assert",
        move |ctx: NativeCallContext, cond: bool, message: &str| {
            c.assert(ctx.call_position(), cond, message.to_string())
        },
    );
    let c = calls.clone();
    engine.register_fn("assert", move |ctx: NativeCallContext, cond: bool| {
        c.assert(ctx.call_position(), cond, "assertion failed".to_string())
    });
}
