//! `step(title)` and `step(title, #{hold: true})`: a presenter's steps (docs/scripting.md,
//! "Presenting"). A step marks a moment of the timeline, at the cursor or, inside an `at()`
//! closure, at the closure's moment; with `hold` the window's timeline waits there for the
//! next key. A title is given once: the window's step list and `relief shot --step TITLE`
//! name steps by it.

use super::{Calls, Res};
use crate::script::timeline::Action;
use rhai::{Dynamic, Engine, Map, NativeCallContext, Position};

pub(super) fn register(engine: &mut Engine, calls: &Calls) {
    let c = calls.clone();
    engine.register_fn("step", move |ctx: NativeCallContext, title: &str| {
        c.step(ctx.call_position(), title, None)
    });
    let c = calls.clone();
    engine.register_fn(
        "step",
        move |ctx: NativeCallContext, title: &str, options: Map| {
            c.step(ctx.call_position(), title, Some(options))
        },
    );
}

impl Calls {
    fn step(&self, pos: Position, title: &str, options: Option<Map>) -> Res<()> {
        if title.trim().is_empty() {
            return Err(
                "step(\"\"): a step needs a title (the step list and --step name it)".into(),
            );
        }
        let hold = match options {
            Some(map) => hold(title, &map)?,
            None => false,
        };
        // At the top level every step of the script is known here; a closure's steps are
        // checked by the player as they fire.
        self.timeline(|tl| match tl.steps().find(|(_, t, _)| *t == title) {
            Some(_) => Err(format!(
                "step({title:?}): the title is taken already in this script; give each step a title of its own"
            )),
            None => Ok(()),
        })?;
        let action = Action::Step {
            title: title.to_string(),
            hold,
        };
        self.schedule(action, 0.0, pos)
    }
}

/// The options of `step(title, #{…})`: `hold`, a bool.
fn hold(title: &str, map: &Map) -> Res<bool> {
    let mut hold = false;
    for (key, value) in map {
        match (key.as_str(), value.as_bool()) {
            ("hold", Ok(b)) => hold = b,
            ("hold", Err(_)) => {
                return Err(format!(
                    "step({title:?}, #{{hold: …}}): hold is true or false, got {}",
                    shown(value)
                )
                .into())
            }
            (other, _) => {
                return Err(format!(
                    "step({title:?}, #{{{other}: …}}): unknown option {other:?} (a step takes hold)"
                )
                .into())
            }
        }
    }
    Ok(hold)
}

fn shown(value: &Dynamic) -> String {
    if value.is_string() {
        format!("{:?}", value.to_string())
    } else {
        value.to_string()
    }
}
