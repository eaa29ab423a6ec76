//! Key names: the vocabulary shared by the window, `--keys`, and the scripts' `press()` and
//! `bind()`.
//!
//! A key is a single character of the key table (README, Keys and mouse) or one of the named
//! keys. Parsing a name never panics: an unknown name is an error that quotes it.

use std::fmt;

/// A key of the key table, independent of any windowing library.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// A printable key, stored lower-case (`f`, `0`, `q`, ...).
    Char(char),
    Plus,
    Minus,
    Home,
    Up,
    Down,
    Left,
    Right,
    PageUp,
    PageDown,
    Space,
    Escape,
    /// Toggles the help/state overlay (added key; the course's table does not use it).
    F1,
    /// Shows or hides the live checklist of the workspace's checks (added key).
    F2,
    /// Shows or hides the list of a timeline's steps (added key).
    F3,
    /// Starts or stops recording the window's frames (added key).
    F9,
    /// Full screen on or off (added key).
    F11,
    /// Saves a screenshot of the window (added key).
    F12,
}

/// Named keys and their canonical spelling, as `--keys` accepts them.
const NAMED: &[(&str, Key)] = &[
    ("PLUS", Key::Plus),
    ("MINUS", Key::Minus),
    ("HOME", Key::Home),
    ("UP", Key::Up),
    ("DOWN", Key::Down),
    ("LEFT", Key::Left),
    ("RIGHT", Key::Right),
    ("PAGEUP", Key::PageUp),
    ("PAGEDOWN", Key::PageDown),
    ("SPACE", Key::Space),
    ("ESCAPE", Key::Escape),
    ("F1", Key::F1),
    ("F2", Key::F2),
    ("F3", Key::F3),
    ("F9", Key::F9),
    ("F11", Key::F11),
    ("F12", Key::F12),
];

/// The single-character keys that mean something (README, Keys and mouse): the lab's
/// letters and digit, then the presenter's steps (`]` next, `[` previous, `\` first), which
/// the lab's table leaves free.
pub const CHAR_KEYS: &str = "qxvikolujpws0ftcegnzhamr[]\\";

/// The error spells the step keys apart: inside the quotes a backslash would read as an
/// escape.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown key {name:?}: use one of the characters \"qxvikolujpws0ftcegnzhamr\", [ ] \\ or {named}")]
pub struct UnknownKey {
    pub name: String,
    named: String,
}

impl Key {
    /// Parses one key name: a single key character, `+`/`-`, or a named key (any case).
    pub fn parse(name: &str) -> Result<Key, UnknownKey> {
        let mut chars = name.chars();
        if let (Some(c), None) = (chars.next(), chars.clone().next()) {
            let c = c.to_ascii_lowercase();
            return match c {
                '+' => Ok(Key::Plus),
                '-' => Ok(Key::Minus),
                ' ' => Ok(Key::Space),
                c if CHAR_KEYS.contains(c) => Ok(Key::Char(c)),
                _ => Err(Self::unknown(name)),
            };
        }
        NAMED
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, k)| *k)
            .ok_or_else(|| Self::unknown(name))
    }

    /// Parses a whitespace-separated key sequence such as `"f f g PAGEUP"`.
    pub fn parse_sequence(text: &str) -> Result<Vec<Key>, UnknownKey> {
        Self::parse_sequence_with(text, &[])
    }

    /// Like [`Key::parse_sequence`], also accepting keys that scripts bind.
    pub fn parse_sequence_with(text: &str, bound: &[Key]) -> Result<Vec<Key>, UnknownKey> {
        text.split_whitespace()
            .map(|name| {
                Key::parse(name).or_else(|e| match Key::parse_bindable(name) {
                    Some(k) if bound.contains(&k) => Ok(k),
                    _ => Err(e),
                })
            })
            .collect()
    }

    /// A key a script may bind: any key of the table, or any other letter or digit.
    pub fn parse_bindable(name: &str) -> Option<Key> {
        if let Ok(k) = Key::parse(name) {
            return Some(k);
        }
        let mut chars = name.chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) if c.is_ascii_alphanumeric() => Some(Key::Char(c.to_ascii_lowercase())),
            _ => None,
        }
    }

    /// Whether the key table (README, Keys and mouse, F1/F2/F9/F12 included) already gives this key
    /// a meaning.
    pub fn in_table(self) -> bool {
        match self {
            Key::Char(c) => CHAR_KEYS.contains(c),
            _ => true,
        }
    }

    fn unknown(name: &str) -> UnknownKey {
        let named: Vec<&str> = NAMED.iter().map(|(n, _)| *n).collect();
        UnknownKey {
            name: name.to_string(),
            named: named.join(" "),
        }
    }

    /// Keys whose action makes sense when the key auto-repeats (steps, not toggles).
    pub fn repeats(self) -> bool {
        matches!(
            self,
            Key::Char('i' | 'k' | 'o' | 'l' | 'u' | 'j')
                | Key::Plus
                | Key::Minus
                | Key::Up
                | Key::Down
                | Key::Left
                | Key::Right
                | Key::PageUp
                | Key::PageDown
        )
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Key::Char(c) => write!(f, "{c}"),
            other => {
                let name = NAMED
                    .iter()
                    .find(|(_, k)| k == other)
                    .map(|(n, _)| *n)
                    .unwrap_or("?");
                f.write_str(name)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_chars_and_names() {
        assert_eq!(Key::parse("f"), Ok(Key::Char('f')));
        assert_eq!(Key::parse("F"), Ok(Key::Char('f')));
        assert_eq!(Key::parse("0"), Ok(Key::Char('0')));
        assert_eq!(Key::parse("+"), Ok(Key::Plus));
        assert_eq!(Key::parse("PLUS"), Ok(Key::Plus));
        assert_eq!(Key::parse("pageup"), Ok(Key::PageUp));
        assert_eq!(Key::parse("F1"), Ok(Key::F1));
        assert_eq!(
            Key::parse_sequence("f f  g\tHOME").unwrap(),
            vec![Key::Char('f'), Key::Char('f'), Key::Char('g'), Key::Home]
        );
    }

    #[test]
    fn unknown_keys_are_named_in_the_error() {
        let err = Key::parse("y").unwrap_err();
        assert!(err.to_string().starts_with("unknown key \"y\""), "{err}");
        let err = Key::parse_sequence("f PGUP g").unwrap_err();
        assert_eq!(err.name, "PGUP");
    }

    #[test]
    fn the_step_keys_are_characters_of_the_table() {
        for (name, c) in [("]", ']'), ("[", '['), ("\\", '\\')] {
            assert_eq!(Key::parse(name), Ok(Key::Char(c)));
            assert!(Key::Char(c).in_table() && !Key::Char(c).repeats(), "{name}");
        }
        // The error names every character the table takes.
        let err = Key::parse("y").unwrap_err().to_string();
        for c in CHAR_KEYS.chars() {
            assert!(err.contains(c), "{c} in {err}");
        }
    }

    #[test]
    fn display_round_trips() {
        for name in [
            "f", "PLUS", "PAGEDOWN", "SPACE", "F3", "F11", "F12", "0", "]", "\\",
        ] {
            assert_eq!(Key::parse(name).unwrap().to_string(), name);
        }
    }
}
