//! One share of an indexed piece of work, for spreading it over processes or cluster
//! tasks: shard `K/N` takes the indices `i` with `i mod N = K`. Item `i` of a dataset
//! depends only on its seed and `i`, so the `N` shards together store exactly the rows
//! of one unsharded run, in any order and on any hosts, and a shard that runs again
//! finds its rows stored and does nothing.

use std::fmt;
use std::str::FromStr;

/// The most shards one piece of work is split into.
pub const MAX_SHARDS: usize = 100_000;

/// Shard `index` of `count` (`index` counts from 0, as a Slurm array `--array=0-(N-1)`
/// numbers its tasks).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// The whole piece of work: one shard of one.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`; `None` unless `index < count <= MAX_SHARDS`.
    pub fn new(index: usize, count: usize) -> Option<Self> {
        ((1..=MAX_SHARDS).contains(&count) && index < count).then_some(Self { index, count })
    }

    /// Which shard this is, from 0.
    pub fn index(&self) -> usize {
        self.index
    }

    /// How many shards there are.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether item `i` belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index
    }

    /// Whether this is the whole piece of work.
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }
}

impl Default for Shard {
    fn default() -> Self {
        Self::WHOLE
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N`, e.g. `0/4` .. `3/4`.
    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "a shard is K/N with 0 <= K < N <= {MAX_SHARDS} (K counts from 0), not `{text}`"
            )
        };
        let (k, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n).ok_or_else(bad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_indices_into_disjoint_shares_that_cover_them() {
        for count in 1..=7 {
            let shards: Vec<Shard> = (0..count).map(|k| Shard::new(k, count).unwrap()).collect();
            for i in 0..100 {
                let owners = shards.iter().filter(|s| s.contains(i)).count();
                assert_eq!(owners, 1, "index {i} of {count} shards");
            }
        }
        assert!(Shard::WHOLE.contains(12345) && Shard::WHOLE.is_whole());
    }

    #[test]
    fn a_shard_reads_as_k_of_n_and_refuses_anything_else() {
        assert_eq!("2/4".parse::<Shard>().unwrap(), Shard::new(2, 4).unwrap());
        assert_eq!("0/1".parse::<Shard>().unwrap(), Shard::WHOLE);
        assert_eq!(Shard::new(3, 8).unwrap().to_string(), "3/8");
        for bad in ["4/4", "1/0", "-1/4", "1", "a/b", "1/4/2", "0/100001", ""] {
            let err = bad.parse::<Shard>().unwrap_err();
            assert!(err.contains("K/N"), "{bad}: {err}");
        }
    }
}
