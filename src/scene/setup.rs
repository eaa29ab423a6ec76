//! The command line's scene options, `--set`, `--keys` and `--time`, applied all or nothing.

use super::{keys, props, Command, Effect, Key, Scene};

/// The error of a key handler given to [`Scene::configure_with`] (a script's binding: the
/// scene cannot name the script layer's error type, so it keeps it as a source).
pub type BindingError = std::sync::Arc<dyn std::error::Error + Send + Sync>;

/// A bad `--set`, `--keys` or `--time` on the command line.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SetupError {
    #[error("--set {text}: {error}")]
    Set {
        text: String,
        error: props::PropError,
    },
    #[error("--keys: {0}")]
    Keys(#[from] keys::UnknownKey),
    #[error("--time {0}: expected a number of seconds >= 0")]
    Time(f64),
    #[error("--keys: {0}")]
    Binding(#[source] BindingError),
}

impl Scene {
    /// Applies command-line scene options: every `--set` in order, then the `--keys` through
    /// the same [`Command`] path as the window, then `--time`. Nothing is applied unless all of
    /// it parses. Returns the effects the keys asked for (quit, reload, ...).
    pub fn configure(
        &mut self,
        sets: &[String],
        keys: &str,
        time: Option<f64>,
    ) -> Result<Vec<Effect>, SetupError> {
        self.configure_with(sets, keys, time, &mut |scene, key| {
            Ok(scene.apply(Command::Key(key)))
        })
    }

    /// [`Scene::configure`] with a custom key handler (scripts' bindings run there).
    pub fn configure_with(
        &mut self,
        sets: &[String],
        keys: &str,
        time: Option<f64>,
        press: &mut dyn FnMut(&mut Scene, Key) -> Result<Effect, BindingError>,
    ) -> Result<Vec<Effect>, SetupError> {
        let keys = Key::parse_sequence_with(keys, &self.bindings)?;
        let mut next = self.clone();
        for text in sets {
            let set_error = |error| SetupError::Set {
                text: text.clone(),
                error,
            };
            let (name, value) = props::parse_assignment(text).map_err(set_error)?;
            next.set_str(name, value).map_err(set_error)?;
        }
        let mut effects = Vec::new();
        for k in keys {
            effects.push(press(&mut next, k).map_err(SetupError::Binding)?);
        }
        if let Some(t) = time {
            if !t.is_finite() || t < 0.0 {
                return Err(SetupError::Time(t));
            }
            next.set("time", props::Value::Float(t))
                .map_err(|error| SetupError::Set {
                    text: format!("time={t}"),
                    error,
                })?;
        }
        *self = next;
        Ok(effects)
    }
}
