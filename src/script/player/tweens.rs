//! The player's tweens: `tween(name, to, duration, easing)` runs from the property's value
//! when it fires, and every step of the clock sets each running tween's value.

use super::Player;
use crate::scene::props::Value;
use crate::scene::Scene;
use crate::script::timeline::{ActiveTween, Easing};

impl Player {
    /// `tween(name, to, duration, easing)` from the property's value now.
    pub(super) fn tween(
        &mut self,
        scene: &mut Scene,
        name: String,
        to: f64,
        duration: f64,
        easing: Easing,
    ) -> Result<(), String> {
        let from = match scene.get(&name) {
            Ok(Value::Float(from)) => from,
            Ok(Value::Int(from)) => from as f64,
            Ok(other) => {
                return Err(format!(
                    "tween({name:?}): the property is {other}, not a number"
                ))
            }
            Err(e) => return Err(format!("tween: {e}")),
        };
        let tween = ActiveTween {
            name,
            from,
            to,
            start: self.now,
            duration,
            easing,
        };
        self.start_tween(tween, scene);
        Ok(())
    }

    pub(super) fn start_tween(&mut self, tween: ActiveTween, scene: &mut Scene) {
        self.tweens.retain(|t| t.name != tween.name);
        self.end = self.end.max(tween.start + tween.duration);
        self.tweens.push(tween);
        // Its first value applies now, so a zero-length tween is a plain set.
        apply_tweens(&mut self.tweens, self.now, scene);
    }
}

/// Sets every tween's value at `now` (integers round) and drops the finished ones. A tween
/// whose property went away (a param removed by a reload) just stops.
pub(super) fn apply_tweens(tweens: &mut Vec<ActiveTween>, now: f64, scene: &mut Scene) {
    tweens.retain(|tw| {
        let (v, done) = tw.at(now);
        let value = match scene.get(&tw.name) {
            Ok(Value::Int(_)) => Value::Int(v.round() as i64),
            _ => Value::Float(v),
        };
        scene.set(&tw.name, value).is_ok() && !done
    });
}
