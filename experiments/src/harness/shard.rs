//! `--shard i/n`: split an experiment's cases over `n` machines or jobs. Shard `i` (1-based)
//! takes the cases whose position `k` (in `cases(config)` order) has `k % n == i - 1`, so the
//! shards partition the cases and each gets a spread of them.

use std::str::FromStr;

use super::HarnessError;

/// One part of a run split `count` ways.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based index.
    pub index: usize,
    /// How many shards there are.
    pub count: usize,
}

impl Shard {
    /// The whole run.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether the case at position `k` belongs to this shard.
    pub fn takes(&self, k: usize) -> bool {
        k % self.count == self.index - 1
    }

    /// Whether this is the whole run (tables and figures are made only from a whole run).
    pub fn is_all(&self) -> bool {
        self.count == 1
    }
}

impl FromStr for Shard {
    type Err = HarnessError;
    fn from_str(s: &str) -> Result<Self, HarnessError> {
        let bad = || HarnessError::Usage(format!("--shard '{s}': expected i/n with 1 <= i <= n"));
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shards_cover_every_case_exactly_once() {
        for count in 1..=5 {
            for cases in 0..17 {
                let mut seen = vec![0; cases];
                for index in 1..=count {
                    let s = Shard { index, count };
                    (0..cases)
                        .filter(|&k| s.takes(k))
                        .for_each(|k| seen[k] += 1);
                }
                assert!(
                    seen.iter().all(|&c| c == 1),
                    "{count} shards, {cases} cases"
                );
            }
        }
    }

    #[test]
    fn shard_arguments_parse_and_bad_ones_are_refused() {
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
        for bad in ["0/3", "4/3", "1/0", "1", "a/b", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
