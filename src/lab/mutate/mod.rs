//! The mutants of a marked part of a reference shader: one small plausible bug at a time, so
//! `relief lab check` can see which of them a requirement's checks kill.
//!
//! Each mutant changes one occurrence on one line of the part, and keeps the rest of the line
//! byte for byte. Comments, preprocessor lines and the lab's marks are never touched. The
//! generator reads tokens, not types, so a mutant may not compile (a `mat4 + vec4`); the
//! check reports those, and every mutant keeps the line's brackets as they were.

mod line;
mod tokens;

use line::{Choice, Line, KEYWORDS};
use std::collections::{BTreeMap, HashSet};
use tokens::{balance, tokenize, Class, Token};

/// What kind of plausible bug a mutant is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// `+`↔`-`, `*`↔`/`, a sum for a product and back (`+`↔`*`), and the compound
    /// assignments `+=`↔`-=`, `*=`↔`/=`.
    Operator,
    /// `<`↔`>`, a strict comparison for a loose one and back, `==`↔`!=`, `&&`↔`||`, and the
    /// branches of a `c ? a : b` swapped (its condition inverted).
    Comparison,
    /// A float doubled (0 becomes 1), an integer plus one, an array index moved to its
    /// neighbour (down, or up from 0, so it stays in bounds).
    Constant,
    /// `normalize`, `abs`, `max`, `min`, `clamp` or `mix` replaced by one of its arguments.
    CallDropped,
    /// A term of a sum or difference dropped, a factor of a product (or a divisor), or a
    /// `c ? a : b` left as one of its branches.
    TermDropped,
    /// A unary minus removed, or one put before an assigned or returned expression.
    SignFlipped,
    /// A swizzle's component changed (`.x`→`.y`), or its first two swapped (`.xy`→`.yx`).
    Swizzle,
}

/// One mutant: line `line` (1-based, of the whole file) of the part becomes `to`.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Mutant {
    pub line: usize,
    pub kind: Kind,
    pub from: String,
    pub to: String,
}

/// Every mutant of the lines first..=last of `source` (a whole shader file's text), in a
/// deterministic order (by line, then by kind, then mostly left to right), no two with the
/// same resulting line, none equal to the original.
pub fn mutants(source: &str, first: usize, last: usize) -> Vec<Mutant> {
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    // A `/* */` comment opened before the part still hides its start.
    let mut in_block = false;
    for (n, text) in (1..).zip(source.lines()).take_while(|(n, _)| *n <= last) {
        let was = in_block;
        let (toks, open) = tokenize(text, was);
        in_block = open;
        let skipped = toks.first().is_some_and(|t| t.is("#"));
        if n < first || skipped {
            continue;
        }
        let before = balance(&toks);
        let line = Line::new(text, toks);
        for (kind, to) in line.mutants() {
            let kept = balance(&tokenize(&to, was).0) == before;
            if to != text && kept && seen.insert((n, to.clone())) {
                out.push(Mutant {
                    line: n,
                    kind,
                    from: text.to_string(),
                    to,
                });
            }
        }
    }
    out
}

/// At most `max` of `all`, spread over the kinds: the first of each kind, then the second of
/// each, and so on (kinds in their declared order), so a small budget still tries every
/// kind of bug. They come back in `all`'s order.
pub fn pick(all: &[Mutant], max: usize) -> Vec<Mutant> {
    let mut by_kind: BTreeMap<Kind, Vec<usize>> = BTreeMap::new();
    for (i, m) in all.iter().enumerate() {
        by_kind.entry(m.kind).or_default().push(i);
    }
    let mut chosen = Vec::new();
    for round in 0.. {
        let this: Vec<usize> = by_kind
            .values()
            .filter_map(|l| l.get(round))
            .copied()
            .collect();
        if this.is_empty() || chosen.len() >= max {
            break;
        }
        chosen.extend(this.into_iter().take(max - chosen.len()));
    }
    chosen.sort_unstable();
    chosen.into_iter().map(|i| all[i].clone()).collect()
}

/// Which functions may be dropped for which of their arguments, and how many they take.
const DROPPABLE: &[(&str, &[usize], usize)] = &[
    ("normalize", &[0], 1),
    ("abs", &[0], 1),
    ("max", &[0, 1], 2),
    ("min", &[0, 1], 2),
    ("clamp", &[0], 3),
    ("mix", &[0, 1], 3),
];

/// Mutants as the generators make them: a kind and a whole new line.
type Found = Vec<(Kind, String)>;

impl Line<'_> {
    /// Every mutant of the line, by kind, each kind's left to right.
    fn mutants(&self) -> Found {
        let mut out = Vec::new();
        self.replace_each(Kind::Operator, &mut out, |i, t| self.operator(i, t));
        self.replace_each(Kind::Comparison, &mut out, |_, t| comparison(t.text));
        let choices = if self.balanced {
            self.choices()
        } else {
            Vec::new()
        };
        for c in &choices {
            out.push((Kind::Comparison, self.swapped(c)));
        }
        self.constants(&mut out);
        if self.balanced {
            self.calls_dropped(&mut out);
            self.terms_dropped(&mut out);
        }
        for c in &choices {
            for (lo, hi) in [(c.then, c.colon - 1), (c.colon + 1, c.end)] {
                let (start, end) = (self.toks[c.start].start, self.toks[c.end].end());
                out.push((Kind::TermDropped, self.with(start, end, self.span(lo, hi))));
            }
        }
        self.signs(&mut out);
        self.swizzles(&mut out);
        out
    }

    /// A mutant for each replacement `to` gives each punctuation token.
    fn replace_each(
        &self,
        kind: Kind,
        out: &mut Found,
        to: impl Fn(usize, &Token) -> &'static [&'static str],
    ) {
        for (i, t) in self.toks.iter().enumerate() {
            if t.class == Class::Punct {
                for r in to(i, t) {
                    out.push((kind, self.with(t.start, t.end(), r)));
                }
            }
        }
    }

    /// What a binary operator may become. Besides the swap within a level, a sum and a
    /// product trade places: a factor added instead of multiplied (`uZScale + Fct(…)`) is a
    /// slip students make, and it gives a lone product a second operator mutant.
    fn operator(&self, i: usize, t: &Token) -> &'static [&'static str] {
        match t.text {
            "+" | "-" if self.operand_before(i) != Some(true) => &[],
            "+" => &["-", "*"],
            "-" => &["+"],
            "*" => &["/", "+"],
            "/" => &["*"],
            "+=" => &["-="],
            "-=" => &["+="],
            "*=" => &["/="],
            "/=" => &["*="],
            _ => &[],
        }
    }

    fn constants(&self, out: &mut Found) {
        for (i, t) in self.toks.iter().enumerate() {
            let index = i > 0
                && self.toks[i - 1].is("[")
                && self.toks.get(i + 1).is_some_and(|n| n.is("]"));
            if t.class == Class::Number {
                if let Some(to) = changed_number(t.text, index) {
                    out.push((Kind::Constant, self.with(t.start, t.end(), &to)));
                }
            }
        }
    }

    fn calls_dropped(&self, out: &mut Found) {
        for (i, t) in self.toks.iter().enumerate() {
            let Some(&(_, keep, arity)) = DROPPABLE.iter().find(|d| d.0 == t.text) else {
                continue;
            };
            let open = i + 1;
            if t.class != Class::Ident || !self.toks.get(open).is_some_and(|o| o.is("(")) {
                continue;
            }
            let Some(close) = self.close[open] else {
                continue;
            };
            let items = self.level(open + 1, close);
            let Some((args, _)) = self.split(&items, |j| self.toks[j].is(",")) else {
                continue;
            };
            if args.len() != arity {
                continue;
            }
            for arg in keep.iter().map(|&k| &args[k]) {
                let text = self.span(arg[0], arg[arg.len() - 1]);
                let to = if self.simple(arg) || self.alone(i, close) {
                    text.to_string()
                } else {
                    format!("({text})")
                };
                out.push((
                    Kind::CallDropped,
                    self.with(t.start, self.toks[close].end(), &to),
                ));
            }
        }
    }

    /// Each level of the line (its top and every bracketed group) cut into the expressions
    /// between lower operators; each of their terms and factors dropped in turn.
    fn terms_dropped(&self, out: &mut Found) {
        for (lo, hi) in self.groups() {
            let items = self.level(lo, hi);
            for sum in items.split(|&j| self.lower(j)).filter(|s| !s.is_empty()) {
                let binary = |j: usize| {
                    let t = &self.toks[j];
                    (t.is("+") || t.is("-")) && self.operand_before(j) == Some(true)
                };
                let Some((terms, ops)) = self.split(sum, binary) else {
                    continue;
                };
                self.drop_pieces(&terms, &ops, out, |op| {
                    if op == "-" {
                        Some("-")
                    } else {
                        Some("")
                    }
                });
                for term in &terms {
                    let product = |j: usize| self.toks[j].is("*") || self.toks[j].is("/");
                    if let Some((factors, ops)) = self.split(term, product) {
                        self.drop_pieces(&factors, &ops, out, |op| (op == "*").then_some(""));
                    }
                }
            }
        }
    }

    /// The choice `c` with its branches swapped: its condition inverted.
    fn swapped(&self, c: &Choice) -> String {
        let t = &self.toks;
        let (then, other) = (
            self.span(c.then, c.colon - 1),
            self.span(c.colon + 1, c.end),
        );
        let between = &self.text[t[c.colon - 1].end()..t[c.colon + 1].start];
        let (start, end) = (t[c.then].start, t[c.end].end());
        self.with(start, end, &format!("{other}{between}{then}"))
    }

    /// A mutant for each of `pieces` (at least two, `seps` between them) left out. A later
    /// piece goes with the separator before it; the first one goes with the separator after
    /// it, which `first` replaces (a `-` stays as a sign), or None when it cannot go (a
    /// dividend).
    fn drop_pieces(
        &self,
        pieces: &[Vec<usize>],
        seps: &[usize],
        out: &mut Found,
        first: impl Fn(&str) -> Option<&'static str>,
    ) {
        if pieces.len() < 2 {
            return;
        }
        if let Some(with) = first(self.toks[seps[0]].text) {
            let (start, end) = (self.toks[pieces[0][0]].start, self.toks[pieces[1][0]].start);
            out.push((Kind::TermDropped, self.with(start, end, with)));
        }
        for k in 1..pieces.len() {
            let start = self.toks[*pieces[k - 1].last().unwrap_or(&0)].end();
            let end = self.toks[*pieces[k].last().unwrap_or(&0)].end();
            out.push((Kind::TermDropped, self.with(start, end, "")));
        }
    }

    /// Unary minuses removed, then a minus put before the expression an `=` or a `return`
    /// at the line's top gives.
    fn signs(&self, out: &mut Found) {
        for (i, t) in self.toks.iter().enumerate() {
            if t.is("-") && self.operand_before(i) == Some(false) {
                out.push((Kind::SignFlipped, self.with(t.start, t.end(), "")));
            }
        }
        if !self.balanced {
            return;
        }
        let top = self.level(0, self.toks.len());
        for (k, &j) in top.iter().enumerate() {
            let t = &self.toks[j];
            if !(t.is("=") || (t.class == Class::Ident && t.text == "return")) {
                continue;
            }
            let rest = &top[k + 1..];
            let Some(end) = rest.iter().position(|&e| self.toks[e].is(";")) else {
                continue;
            };
            let expr = &rest[..end];
            if expr.is_empty() || self.toks[expr[0]].is("-") || self.boolean(expr) {
                continue;
            }
            let text = self.span(expr[0], expr[expr.len() - 1]);
            let (start, stop) = (
                self.toks[expr[0]].start,
                self.toks[expr[expr.len() - 1]].end(),
            );
            out.push((
                Kind::SignFlipped,
                self.with(start, stop, &format!("-({text})")),
            ));
        }
    }

    fn swizzles(&self, out: &mut Found) {
        for (i, t) in self.toks.iter().enumerate() {
            let (Some(prev), Some(next)) = (
                i.checked_sub(1).map(|p| &self.toks[p]),
                self.toks.get(i + 1),
            ) else {
                continue;
            };
            let member = match prev.class {
                Class::Ident => !KEYWORDS.contains(&prev.text),
                Class::Number => false,
                Class::Punct => prev.is(")") || prev.is("]"),
            };
            let glued = prev.end() == t.start && t.end() == next.start;
            if t.is(".") && member && glued && next.class == Class::Ident {
                if let Some(to) = swizzled(next.text) {
                    out.push((Kind::Swizzle, self.with(next.start, next.end(), &to)));
                }
            }
        }
    }
}

fn comparison(op: &str) -> &'static [&'static str] {
    match op {
        "<" => &[">", "<="],
        ">" => &["<", ">="],
        "<=" => &[">=", "<"],
        ">=" => &["<=", ">"],
        "==" => &["!="],
        "!=" => &["=="],
        "&&" => &["||"],
        "||" => &["&&"],
        _ => &[],
    }
}

/// The literal `text` with another value of its type, written as validly: a float doubled
/// (0 becomes 1) with as many decimals, an integer plus one, an array index one down (0 one
/// up). None for what it cannot read (an octal, a malformed literal).
fn changed_number(text: &str, index: bool) -> Option<String> {
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        let (digits, suffix) = hex.split_at(hex.find(['u', 'U']).unwrap_or(hex.len()));
        let n = u64::from_str_radix(digits, 16).ok()?;
        return Some(format!("{}{:x}{suffix}", &text[..2], n + 1));
    }
    let core = text.trim_end_matches(|c: char| c.is_ascii_alphabetic() && !"eE".contains(c));
    let suffix = &text[core.len()..];
    let (mantissa, exponent) = core.split_at(core.find(['e', 'E']).unwrap_or(core.len()));
    let float = mantissa.contains('.') || !exponent.is_empty();
    let valid_suffix = if float {
        ["", "f", "F", "lf", "LF"].contains(&suffix)
    } else {
        ["", "u", "U"].contains(&suffix)
    };
    if !valid_suffix || !mantissa.bytes().any(|b| b.is_ascii_digit()) {
        return None;
    }
    if !float {
        if mantissa.len() > 1 && mantissa.starts_with('0') {
            return None;
        }
        let n: u64 = mantissa.parse().ok()?;
        let n = if index && n > 0 { n - 1 } else { n + 1 };
        return Some(format!("{n}{suffix}"));
    }
    let v: f64 = mantissa.parse().ok()?;
    let v = if v == 0.0 { 1.0 } else { v * 2.0 };
    let written = match mantissa.split_once('.') {
        None => format!("{v}"),
        Some((_, "")) => format!("{v:.0}."),
        Some((_, frac)) => format!("{v:.*}", frac.len()),
    };
    Some(format!("{written}{exponent}{suffix}"))
}

/// The swizzle `s` with one component changed (length 1) or its first two swapped; None when
/// `s` is not a swizzle or swapping changes nothing.
fn swizzled(s: &str) -> Option<String> {
    let set = ["xyzw", "rgba", "stpq"]
        .into_iter()
        .find(|set| s.chars().all(|c| set.contains(c)))?;
    let c: Vec<char> = s.chars().collect();
    let to = match c.len() {
        1 => {
            let at = set.find(c[0])?;
            set.chars().nth(usize::from(at == 0))?.to_string()
        }
        2..=4 if c[0] != c[1] => [c[1], c[0]].iter().chain(&c[2..]).collect(),
        _ => return None,
    };
    Some(to)
}

#[cfg(test)]
mod tests;
