//! A line of GLSL as the mutants read it: its tokens, where its brackets close, its levels
//! (the tokens between a bracket and its closing one, groups inside standing whole), and the
//! expressions those levels hold: sums, products, choices, truth values.

use super::tokens::{Class, Token};

/// Words after which a `-` is unary although they are identifiers.
pub const KEYWORDS: &[&str] = &["return", "case", "else", "do"];

/// The assignments, which bind least of all but the comma.
const ASSIGN: &[&str] = &[
    "=", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<=", ">>=",
];

/// The other operators below `+`/`-` in GLSL's precedence, and what ends a statement: with
/// [`ASSIGN`], they end the sums whose terms may be dropped.
const LOWER: &[&str] = &[
    ",", ";", "?", ":", "<", ">", "<=", ">=", "==", "!=", "&&", "||", "^^", "&", "|", "^", "<<",
    ">>", "{", "}",
];

/// One line of code being mutated: its text, its tokens, and where each bracket closes.
pub struct Line<'a> {
    pub text: &'a str,
    pub toks: Vec<Token<'a>>,
    /// For an opening bracket, the index of the token that closes it on this line.
    pub close: Vec<Option<usize>>,
    /// Every bracket is closed on the line: the mutants that read its structure apply.
    pub balanced: bool,
}

/// A `c ? a : b` of a line, as token indices: where `c` starts, where `a` starts, the `:`
/// (`a` ends on the token before it, `b` starts on the one after), and where `b` ends.
pub struct Choice {
    pub start: usize,
    pub then: usize,
    pub colon: usize,
    pub end: usize,
}

impl<'a> Line<'a> {
    pub fn new(text: &'a str, toks: Vec<Token<'a>>) -> Self {
        let mut close = vec![None; toks.len()];
        let mut open = Vec::new();
        let mut balanced = true;
        for (i, t) in toks.iter().enumerate() {
            if t.is("(") || t.is("[") {
                open.push(i);
            } else if t.is(")") || t.is("]") {
                match open.pop() {
                    Some(o) => close[o] = Some(i),
                    None => balanced = false,
                }
            }
        }
        balanced &= open.is_empty();
        Line {
            text,
            toks,
            close,
            balanced,
        }
    }

    /// The line with bytes start..end replaced by `with`.
    pub fn with(&self, start: usize, end: usize, with: &str) -> String {
        format!("{}{with}{}", &self.text[..start], &self.text[end..])
    }

    /// The line's text from token `lo` to token `hi`, both included.
    pub fn span(&self, lo: usize, hi: usize) -> &'a str {
        &self.text[self.toks[lo].start..self.toks[hi].end()]
    }

    /// Whether the token before `i` ends an operand (so a `+`/`-` at `i` is binary); None at
    /// the line's start or after `++`/`--`, where that cannot be told.
    pub fn operand_before(&self, i: usize) -> Option<bool> {
        let p = self.toks[..i].last()?;
        match p.class {
            Class::Number => Some(true),
            Class::Ident => Some(!KEYWORDS.contains(&p.text)),
            Class::Punct if p.is("++") || p.is("--") => None,
            Class::Punct => Some(p.is(")") || p.is("]")),
        }
    }

    /// The tokens lo..hi at their own nesting level: a bracketed group inside stands as its
    /// opening and closing tokens.
    pub fn level(&self, lo: usize, hi: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut j = lo;
        while j < hi {
            out.push(j);
            j = match self.close[j] {
                Some(c) if c < hi => {
                    out.push(c);
                    c + 1
                }
                _ => j + 1,
            };
        }
        out
    }

    /// `items` (of one level) cut at the tokens `at` says are separators: the pieces, and the
    /// separators between them. None when a piece would be empty.
    pub fn split(
        &self,
        items: &[usize],
        at: impl Fn(usize) -> bool,
    ) -> Option<(Vec<Vec<usize>>, Vec<usize>)> {
        let mut pieces = vec![Vec::new()];
        let mut seps = Vec::new();
        for &j in items {
            if at(j) {
                seps.push(j);
                pieces.push(Vec::new());
            } else {
                pieces.last_mut()?.push(j);
            }
        }
        pieces
            .iter()
            .all(|p| !p.is_empty())
            .then_some((pieces, seps))
    }

    /// Whether the level's `items` hold no operator, so they need no parentheses anywhere.
    pub fn simple(&self, items: &[usize]) -> bool {
        items
            .iter()
            .map(|&j| &self.toks[j])
            .all(|t| t.class != Class::Punct || [".", "(", ")", "[", "]"].contains(&t.text))
    }

    /// Whether tokens from..=to are a whole expression, between `=`/`return`/`(`/`,` and
    /// `;`/`)`/`,`, so what replaces them needs no parentheses.
    pub fn alone(&self, from: usize, to: usize) -> bool {
        let before = self.toks[..from].last().is_none_or(|p| {
            p.is("=") || p.is("(") || p.is(",") || (p.class == Class::Ident && p.text == "return")
        });
        let after = self.toks.get(to + 1);
        before && after.is_some_and(|n| n.is(";") || n.is(")") || n.is(","))
    }

    /// The levels of the line as token ranges: its top, and inside each pair of brackets.
    pub fn groups(&self) -> Vec<(usize, usize)> {
        let inner = (0..self.toks.len()).filter_map(|j| self.close[j].map(|c| (j + 1, c)));
        std::iter::once((0, self.toks.len())).chain(inner).collect()
    }

    /// Whether token `j` binds less than `+`/`-`, or starts a statement's expression: where
    /// a sum ends.
    pub fn lower(&self, j: usize) -> bool {
        let t = &self.toks[j];
        let op = t.class == Class::Punct;
        (op && (LOWER.contains(&t.text) || ASSIGN.contains(&t.text))) || t.text == "return"
    }

    /// Every `c ? a : b` of the line, at every level.
    pub fn choices(&self) -> Vec<Choice> {
        let mut out = Vec::new();
        for (lo, hi) in self.groups() {
            let items = self.level(lo, hi);
            for (k, &q) in items.iter().enumerate() {
                if self.toks[q].is("?") {
                    out.extend(self.choice(&items, k));
                }
            }
        }
        out
    }

    /// The choice whose `?` is `items[k]`: its condition reaches back to the operator that
    /// binds less than `?:` does, the branch after its `:` forward to one.
    pub fn choice(&self, items: &[usize], k: usize) -> Option<Choice> {
        let stop = |j: usize| {
            let t = &self.toks[j];
            let assign = t.class == Class::Punct && ASSIGN.contains(&t.text);
            assign || [",", ";", "?", ":", "{", "}"].iter().any(|s| t.is(s)) || t.text == "return"
        };
        let cond = items[..k]
            .iter()
            .rposition(|&j| stop(j))
            .map_or(0, |s| s + 1);
        let mut depth = 0;
        let mut colon = None;
        let mut end = None;
        for (i, &j) in items.iter().enumerate().skip(k + 1) {
            let t = &self.toks[j];
            if t.is("?") {
                depth += 1;
            } else if t.is(":") && depth > 0 {
                depth -= 1;
            } else if colon.is_none() && t.is(":") {
                colon = Some(i);
            } else if stop(j) && (colon.is_some() || t.is(";")) {
                break;
            }
            end = Some(i);
        }
        let (colon, end) = (colon?, end?);
        (cond < k && k + 1 < colon && colon < end).then(|| Choice {
            start: items[cond],
            then: items[k + 1],
            colon: items[colon],
            end: items[end],
        })
    }

    /// Whether a level's expression is a truth value, which has no sign.
    pub fn boolean(&self, items: &[usize]) -> bool {
        let t = |j: usize| &self.toks[j];
        let logic = ["&&", "||", "^^", "!", "<", ">", "<=", ">=", "==", "!="];
        let any = |set: &[&str]| {
            items
                .iter()
                .any(|&j| t(j).class == Class::Punct && set.contains(&t(j).text))
        };
        let word = items.len() == 1 && matches!(t(items[0]).text, "true" | "false");
        word || (any(&logic) && !any(&["?"]))
    }
}
