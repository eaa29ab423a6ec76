//! A proof as a person reads it (a table and the survivors) and as CI reads it (JSON).

use super::{Outcome, Proof};
use std::fmt::Write;

/// The proof's lines: what the lab is, its problems, the mutation table, then each mutant
/// that a requirement's own checks let through, as a one-line diff at its file and line.
pub fn table(proof: &Proof) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "lab {}: {}", proof.lab, proof.title);
    let (earned, max) = proof.reference_points;
    let _ = writeln!(out, "  reference: {} of {}", points(earned), points(max));
    let loses = if proof.starter_loses.is_empty() {
        "nothing".to_string()
    } else {
        proof.starter_loses.join(", ")
    };
    let _ = writeln!(out, "  starter: loses {loses}");
    if !proof.given.is_empty() {
        let _ = writeln!(out, "  given (no marked part): {}", proof.given.join(", "));
    }
    for line in &proof.problems {
        let _ = writeln!(out, "error: {line}");
    }
    if proof.requirements.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "{:<12} {:>5} {:>7} {:>6} {:>9} {:>8} {:>10} {:>10} {:>6}",
        "requirement",
        "parts",
        "mutants",
        "killed",
        "by others",
        "survived",
        "equivalent",
        "no compile",
        "own %"
    );
    for r in &proof.requirements {
        let score = r
            .score()
            .map_or("-".to_string(), |s| format!("{:.0}", 100.0 * s));
        let _ = writeln!(
            out,
            "{:<12} {:>5} {:>7} {:>6} {:>9} {:>8} {:>10} {:>10} {:>6}",
            r.id,
            r.parts,
            r.mutants,
            r.killed,
            r.by_others.len(),
            r.survived.len(),
            r.equivalent.len(),
            r.uncompiled,
            score
        );
    }
    for r in &proof.requirements {
        for o in &r.survived {
            let _ = writeln!(out, "survived   {}: {}", r.id, diff(o));
        }
        for o in &r.by_others {
            let by = o.killed_by.join(", ");
            let _ = writeln!(out, "by {by:<7} {}: {}", r.id, diff(o));
        }
        for o in &r.equivalent {
            let _ = writeln!(out, "equivalent {}: {}", r.id, diff(o));
        }
    }
    out
}

fn diff(o: &Outcome) -> String {
    let kind = serde_json::to_value(o.kind)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default();
    format!("{} ({kind}): `{}` → `{}`", o.at, o.from, o.to)
}

fn points(p: f64) -> String {
    if p.fract() == 0.0 {
        format!("{p:.0}")
    } else {
        format!("{p}")
    }
}

/// The proof as JSON, with each requirement's own-checks score.
pub fn json(proof: &Proof) -> String {
    let mut value = serde_json::to_value(proof).unwrap_or_default();
    if let Some(rows) = value.get_mut("requirements").and_then(|r| r.as_array_mut()) {
        for (row, r) in rows.iter_mut().zip(&proof.requirements) {
            row["score"] = r.score().into();
        }
    }
    value["passed"] = proof.problems.is_empty().into();
    serde_json::to_string_pretty(&value).unwrap_or_default()
}
