//! What a key asks of the program around the scene: the keys that leave the scene's state
//! as it is (quit, reload, the window's panels, screenshots, recording, full screen and the
//! presenter's steps), each mode doing what it can with them.

use super::Key;

/// What a command asks of the program around the scene (things that are not scene state).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    None,
    Quit,
    Reload,
    ToggleHud,
    /// Show or hide the live checklist (the window's).
    ToggleChecklist,
    Screenshot,
    /// Start or stop recording the window's frames.
    Record,
    /// A presenter's step (the window's): `]` the next, `[` the previous, `\` the first.
    NextStep,
    PreviousStep,
    FirstStep,
    /// Show or hide the list of the timeline's steps (the window's).
    ToggleSteps,
    /// Full screen on or off (the window's).
    FullScreen,
}

/// What a key asks of the program around the scene, for the keys that leave the scene as
/// it is.
pub(super) fn effect_of(key: Key) -> Option<Effect> {
    Some(match key {
        Key::Char('q') | Key::Escape => Effect::Quit,
        Key::Char('v') => Effect::Reload,
        Key::F1 => Effect::ToggleHud,
        Key::F2 => Effect::ToggleChecklist,
        Key::F3 => Effect::ToggleSteps,
        Key::F9 => Effect::Record,
        Key::F11 => Effect::FullScreen,
        Key::F12 => Effect::Screenshot,
        Key::Char(']') => Effect::NextStep,
        Key::Char('[') => Effect::PreviousStep,
        Key::Char('\\') => Effect::FirstStep,
        _ => return None,
    })
}
