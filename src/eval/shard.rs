//! Record sharding (`jam eval --shard I/N`): which records of the inputs one evaluation takes,
//! so that a batch scheduler can split one list of files by record as well as by file.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Every `count`-th record of the inputs, starting at record `index`, counting the records of
/// all input files in order (a record that cannot be read counts too, so every shard agrees on
/// the numbering). File-level counts and errors belong to shard `file index mod count`. The
/// shards `0/N` … `N-1/N` of the same file list partition it exactly: each record, file and
/// error is counted by exactly one of them. Every shard still reads the framing and bytes of
/// all records (it only decodes and predicts its own), so splitting by file costs less I/O.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordShard {
    /// This shard's index, below `count`.
    pub index: u64,
    /// The number of shards (at least 1).
    pub count: u64,
}

impl Default for RecordShard {
    /// The whole input: shard `0/1`.
    fn default() -> Self {
        RecordShard { index: 0, count: 1 }
    }
}

impl RecordShard {
    /// Shard `index` of `count`; fails unless `index < count`.
    pub fn new(index: u64, count: u64) -> Result<Self> {
        let shard = RecordShard { index, count };
        shard.validate()?;
        Ok(shard)
    }

    /// Checks that `index < count` (so `count ≥ 1`).
    pub fn validate(&self) -> Result<()> {
        if self.index >= self.count {
            return Err(Error::Invalid(format!(
                "shard {self}: the index must be below the number of shards (I/N with 0 ≤ I < N)"
            )));
        }
        Ok(())
    }

    /// Whether the record at `position` (0-based, over all input files in order) is this
    /// shard's.
    pub fn takes_record(&self, position: u64) -> bool {
        position % self.count == self.index
    }

    /// Whether input file `file` (its 0-based index) is counted, and its open errors reported,
    /// by this shard.
    pub fn takes_file(&self, file: usize) -> bool {
        file as u64 % self.count == self.index
    }
}

impl std::fmt::Display for RecordShard {
    /// `I/N`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for RecordShard {
    type Err = Error;

    /// Parses `I/N` (decimal, `0 ≤ I < N`).
    fn from_str(s: &str) -> Result<Self> {
        let bad = || {
            Error::Invalid(format!(
                "shard `{s}`: expected I/N with 0 ≤ I < N, e.g. 0/4"
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index = i.trim().parse().map_err(|_| bad())?;
        let count = n.trim().parse().map_err(|_| bad())?;
        RecordShard::new(index, count).map_err(|_| bad())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_partitions() {
        let s: RecordShard = "2/3".parse().unwrap();
        assert_eq!(s, RecordShard { index: 2, count: 3 });
        assert_eq!(s.to_string(), "2/3");
        for bad in ["3/3", "1", "a/2", "0/0", "-1/2", "1/2/3"] {
            assert!(bad.parse::<RecordShard>().is_err(), "{bad}");
        }
        // Every position and file belongs to exactly one of the shards 0/3, 1/3, 2/3.
        let shards: Vec<RecordShard> = (0..3).map(|i| RecordShard::new(i, 3).unwrap()).collect();
        for position in 0..10 {
            assert_eq!(
                shards.iter().filter(|s| s.takes_record(position)).count(),
                1
            );
            assert_eq!(
                shards
                    .iter()
                    .filter(|s| s.takes_file(position as usize))
                    .count(),
                1
            );
        }
        // Positions 2, 5, 8 are shard 2/3's.
        let mine: Vec<u64> = (0..10).filter(|&p| s.takes_record(p)).collect();
        assert_eq!(mine, [2, 5, 8]);
        assert!(RecordShard::default().takes_record(7));
    }
}
