//! A GLSL line's tokens, enough to mutate it: identifiers, numbers, punctuation, each with
//! its byte span in the line, so a mutant rewrites one span and keeps the rest byte for byte.
//! Whitespace and comments are not tokens; a `/* */` comment that the line leaves open is
//! carried to the next line.

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    Ident,
    Number,
    Punct,
}

/// One token of a line: its class, its text, and where it starts (a byte of the line).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token<'a> {
    pub class: Class,
    pub text: &'a str,
    pub start: usize,
}

impl Token<'_> {
    pub fn end(&self) -> usize {
        self.start + self.text.len()
    }

    pub fn is(&self, text: &str) -> bool {
        self.class == Class::Punct && self.text == text
    }
}

/// Punctuation of more than one character, longest first so `<<=` is never read as `<<`, `=`.
const LONG_PUNCT: &[&str] = &[
    "<<=", ">>=", "++", "--", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "==", "!=", "<=",
    ">=", "&&", "||", "^^", "<<", ">>",
];

/// The code tokens of `line`, and whether a `/* */` comment is still open at its end.
/// `in_block` says whether one was open at its start.
pub fn tokenize(line: &str, mut in_block: bool) -> (Vec<Token<'_>>, bool) {
    let bytes = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if in_block {
            match line[i..].find("*/") {
                Some(at) => {
                    i += at + 2;
                    in_block = false;
                }
                None => i = bytes.len(),
            }
            continue;
        }
        let rest = &line[i..];
        let c = bytes[i];
        let (class, len) = if rest.starts_with("//") {
            break;
        } else if rest.starts_with("/*") {
            in_block = true;
            i += 2;
            continue;
        } else if c.is_ascii_whitespace() {
            i += 1;
            continue;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            (Class::Ident, word_len(rest))
        } else if c.is_ascii_digit()
            || (c == b'.' && rest[1..].starts_with(|d: char| d.is_ascii_digit()))
        {
            (Class::Number, number_len(rest))
        } else {
            let long = LONG_PUNCT.iter().find(|p| rest.starts_with(**p));
            let one = rest.chars().next().map_or(1, char::len_utf8);
            (Class::Punct, long.map_or(one, |p| p.len()))
        };
        out.push(Token {
            class,
            text: &rest[..len],
            start: i,
        });
        i += len;
    }
    (out, in_block)
}

fn word_len(s: &str) -> usize {
    s.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len())
}

/// The length of the number `s` starts with: digits, a fraction, an exponent, and whatever
/// letters are glued to them (a suffix, or something invalid that [`super`] leaves alone).
fn number_len(s: &str) -> usize {
    let b = s.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = digits(0);
    if i < b.len() && b[i] == b'.' {
        i = digits(i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let sign = usize::from(i + 1 < b.len() && (b[i + 1] == b'+' || b[i + 1] == b'-'));
        if b.get(i + 1 + sign).is_some_and(u8::is_ascii_digit) {
            i = digits(i + 1 + sign);
        }
    }
    i + word_len(&s[i..])
}

/// How `(`/`)` and `[`/`]` nest in `tokens`: the depth at the end, and the lowest it reached
/// (below zero when a bracket closes one the line did not open).
pub fn balance(tokens: &[Token]) -> (i64, i64) {
    let mut depth = 0i64;
    let mut lowest = 0i64;
    for t in tokens.iter().filter(|t| t.class == Class::Punct) {
        match t.text {
            "(" | "[" => depth += 1,
            ")" | "]" => depth -= 1,
            _ => {}
        }
        lowest = lowest.min(depth);
    }
    (depth, lowest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(line: &str) -> Vec<&str> {
        tokenize(line, false).0.iter().map(|t| t.text).collect()
    }

    #[test]
    fn a_line_splits_into_words_numbers_and_punctuation_without_comments() {
        assert_eq!(
            texts("  x += vLightEye0.xy * 1e-3 /* a * b */ - .5f; // c / d"),
            [
                "x",
                "+=",
                "vLightEye0",
                ".",
                "xy",
                "*",
                "1e-3",
                "-",
                ".5f",
                ";"
            ]
        );
        assert_eq!(texts("a<<=b<=c++"), ["a", "<<=", "b", "<=", "c", "++"]);
        assert_eq!(texts("2.*x"), ["2.", "*", "x"]);
        let t = tokenize("  ab", false).0;
        assert_eq!((t[0].start, t[0].end()), (2, 4));
    }

    #[test]
    fn an_open_block_comment_carries_to_the_next_line() {
        let (t, open) = tokenize("a /* b", false);
        assert_eq!((t.len(), open), (1, true));
        let (t, open) = tokenize("c */ d", true);
        assert_eq!((t[0].text, open), ("d", false));
    }

    #[test]
    fn balance_sees_unclosed_and_overclosed_brackets() {
        assert_eq!(balance(&tokenize("f(a[0], (b))", false).0), (0, 0));
        assert_eq!(balance(&tokenize("f(a,", false).0), (1, 0));
        assert_eq!(balance(&tokenize("a) + (b", false).0), (0, -1));
    }
}
