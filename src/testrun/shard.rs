//! `relief test --shard K/N`: the K-th of N disjoint slices of the scripts, ordered by path,
//! so a CI matrix can split one suite across machines and every script runs exactly once.

use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based: the K of K/N.
    pub index: usize,
    pub count: usize,
}

/// A `--shard` that is not K/N with 1 <= K <= N; the text as given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expected K/N with 1 <= K <= N, such as 2/4, got {0:?}")]
pub struct ShardError(pub String);

impl std::str::FromStr for Shard {
    type Err = ShardError;

    fn from_str(text: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError(text.to_string());
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// This shard's scripts: all of them sorted by path (each once), cut into `count`
    /// contiguous slices whose sizes differ by at most one.
    pub fn pick(&self, scripts: &[PathBuf]) -> Vec<PathBuf> {
        let mut all = scripts.to_vec();
        all.sort();
        all.dedup();
        let (len, n, k) = (all.len(), self.count, self.index - 1);
        all[k * len / n..(k + 1) * len / n].to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_disjoint_cover_everything_and_follow_the_path_order() {
        let scripts: Vec<PathBuf> = ["c", "a", "e", "b", "d", "g", "f"]
            .iter()
            .map(|s| PathBuf::from(format!("tests/{s}.rhai")))
            .collect();
        for n in 1..=9 {
            let mut seen = Vec::new();
            for k in 1..=n {
                let part = Shard { index: k, count: n }.pick(&scripts);
                assert!(
                    part.len().abs_diff(scripts.len() / n) <= 1,
                    "{k}/{n}: {part:?}"
                );
                seen.extend(part);
            }
            let mut sorted = scripts.clone();
            sorted.sort();
            assert_eq!(
                seen, sorted,
                "the shards of {n}, in order, are every script once"
            );
        }
    }

    #[test]
    fn shard_text_is_k_of_n() {
        assert_eq!("2/3".parse(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.to_string().contains("expected K/N"), "{bad}: {e}");
        }
    }
}
