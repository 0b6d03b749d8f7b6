//! Shard statistics files: `jam eval --stats-out` writes one ([`EvalStats`]), `jam eval-merge`
//! pools any number of them ([`merge`]) into the report a single run over all their inputs
//! gives, bit for bit.
//!
//! A file holds the shard's raw metric statistics ([`AccumulatorStats`]: per-bucket counts,
//! exact sums and AP samples), its counts and skipped items, the input file list and what the
//! run was ([`RunIdentity`]: metrics configuration, pair mode, weights), with the `jam` version
//! and a fingerprint of the run. Files from another `jam` version, of another run description,
//! truncated or edited into an inconsistent state are refused with an error naming the file.
//!
//! # Merging in input order
//!
//! Skipped items are listed in input order. Files with the same input list (record shards of
//! one list, `--shard I/N`) share their files' positions; each other list follows the previous
//! ones in the order the files are given. So `jam eval-merge` over the record shards of one
//! list, or over runs on consecutive parts of a list given in that order, lists the skipped
//! items exactly as the single run does.

use super::{EvalCounts, EvalOptions, EvalSummary, RecordShard, SkipKey, Skipped};
use crate::error::{Error, Result};
use crate::metrics::{AccumulatorStats, MetricsAccumulator, MotionMetricsConfig};
use crate::scene::PairMode;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The `format` field of a statistics file.
pub const STATS_FORMAT: &str = "jam-eval-stats";

/// The layout version of a statistics file.
pub const STATS_FORMAT_VERSION: u32 = 1;

/// The `jam` version that writes statistics files (and the only one whose files it reads).
pub const JAM_VERSION: &str = env!("CARGO_PKG_VERSION");

/// What must be the same for two shards to be merged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunIdentity {
    /// The metrics configuration.
    pub config: MotionMetricsConfig,
    /// Which pairs were scored.
    pub pair_mode: PairMode,
    /// The model, as [`weights_fingerprint`] names it (or any label the caller chooses).
    pub model: String,
}

impl RunIdentity {
    /// `crc32c:xxxxxxxx` of the identity's JSON.
    pub fn fingerprint(&self) -> Result<String> {
        let json = serde_json::to_vec(self)?;
        Ok(format!("crc32c:{:08x}", crc32c::crc32c(&json)))
    }
}

/// One skipped item with its place in the input order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkippedRecord {
    /// Index of its file in [`EvalStats`]'s file list.
    pub file_index: usize,
    /// Its position among the items skipped in the same record.
    pub position: usize,
    /// The item.
    #[serde(flatten)]
    pub item: Skipped,
}

/// A shard's statistics file (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalStats {
    format: String,
    format_version: u32,
    jam_version: String,
    fingerprint: String,
    run: RunIdentity,
    shard: RecordShard,
    files: Vec<String>,
    counts: EvalCounts,
    skipped: Vec<SkippedRecord>,
    statistics: AccumulatorStats,
}

/// `crc32c:xxxxxxxx, N bytes` of a weight file's contents: the same weights under any name give
/// the same label.
pub fn weights_fingerprint(path: &Path) -> Result<String> {
    let mut file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut buf = vec![0u8; 1 << 20];
    let (mut crc, mut len) = (0u32, 0u64);
    loop {
        let n = match file.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(Error::io(path, e)),
        };
        crc = crc32c::crc32c_append(crc, &buf[..n]);
        len += n as u64;
    }
    Ok(format!("crc32c:{crc:08x}, {len} bytes"))
}

impl EvalStats {
    /// The statistics of `summary`, the result of evaluating `files` with `options` and the
    /// model `model` (e.g. [`weights_fingerprint`] of the weights).
    pub fn new(
        summary: &EvalSummary,
        files: &[PathBuf],
        options: &EvalOptions,
        model: &str,
    ) -> Result<Self> {
        let run = RunIdentity {
            config: options.config.clone(),
            pair_mode: options.pair_mode,
            model: model.to_string(),
        };
        if summary.accumulator.config() != &run.config {
            return Err(Error::Invalid(
                "the summary was accumulated with another metrics configuration than the \
                 options give"
                    .into(),
            ));
        }
        let skipped = summary
            .order
            .iter()
            .zip(&summary.skipped)
            .map(|(&(file_index, _, position), item)| SkippedRecord {
                file_index,
                position,
                item: item.clone(),
            })
            .collect();
        Ok(EvalStats {
            format: STATS_FORMAT.into(),
            format_version: STATS_FORMAT_VERSION,
            jam_version: JAM_VERSION.into(),
            fingerprint: run.fingerprint()?,
            run,
            shard: options.shard,
            files: files.iter().map(|p| p.display().to_string()).collect(),
            counts: summary.counts,
            skipped,
            statistics: summary.accumulator.stats(),
        })
    }

    /// The `jam` version that wrote the file.
    pub fn jam_version(&self) -> &str {
        &self.jam_version
    }

    /// What was evaluated.
    pub fn run(&self) -> &RunIdentity {
        &self.run
    }

    /// The run's fingerprint.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// Which records the shard took.
    pub fn shard(&self) -> RecordShard {
        self.shard
    }

    /// The input files, as given.
    pub fn files(&self) -> &[String] {
        &self.files
    }

    /// The shard's counts.
    pub fn counts(&self) -> &EvalCounts {
        &self.counts
    }

    /// Writes the file (compact JSON), through a temporary file beside it so that an
    /// interrupted write leaves no partial file under `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        let json = serde_json::to_vec(self)?;
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".partial");
        let tmp = PathBuf::from(tmp);
        std::fs::write(&tmp, &json).map_err(|e| Error::io(&tmp, e))?;
        std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
    }

    /// Reads and checks a statistics file: its format, the `jam` version (it must be this
    /// one's), the fingerprint against the run description, and that its counts, skipped
    /// items and statistics agree with each other.
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        // The format marker first, so that a foreign JSON file gets a clear message.
        #[derive(Deserialize)]
        struct Marker {
            format: Option<String>,
            jam_version: Option<String>,
        }
        let marker: Marker = serde_json::from_slice(&bytes).map_err(|e| {
            Error::format(
                path,
                format!("not a complete jam eval statistics file (truncated?): {e}"),
            )
        })?;
        if marker.format.as_deref() != Some(STATS_FORMAT) {
            return Err(Error::format(
                path,
                "not a jam eval statistics file (written by `jam eval --stats-out`)",
            ));
        }
        match marker.jam_version.as_deref() {
            Some(JAM_VERSION) => {}
            other => {
                return Err(Error::format(
                    path,
                    format!(
                        "written by jam {}, this is jam {JAM_VERSION}: statistics are only \
                         merged by the version that wrote them (re-run the shard)",
                        other.unwrap_or("(unknown)")
                    ),
                ));
            }
        }
        let stats: EvalStats = serde_json::from_slice(&bytes)
            .map_err(|e| Error::format(path, format!("invalid statistics file: {e}")))?;
        stats
            .check()
            .map_err(|e| Error::format(path, e.to_string()))?;
        Ok(stats)
    }

    /// Internal consistency, as [`EvalStats::new`] writes it.
    fn check(&self) -> Result<()> {
        let bad = |m: String| Err(Error::Invalid(m));
        if self.format_version != STATS_FORMAT_VERSION {
            return bad(format!(
                "statistics layout version {}, this jam reads version {STATS_FORMAT_VERSION}",
                self.format_version
            ));
        }
        if self.run.fingerprint()? != self.fingerprint {
            return bad(format!(
                "the fingerprint {} does not match the run description (the file was edited \
                 or corrupted)",
                self.fingerprint
            ));
        }
        self.shard.validate()?;
        let c = &self.counts;
        let input_errors = self
            .skipped
            .iter()
            .filter(|s| s.item.stage.is_input_error())
            .count() as u64;
        let warnings = self
            .skipped
            .iter()
            .filter(|s| s.item.stage == super::SkipStage::Warning)
            .count() as u64;
        if c.skipped + warnings != self.skipped.len() as u64
            || c.warnings != warnings
            || c.input_errors != input_errors
        {
            return bad(format!(
                "the counts ({} skipped, {} warnings, {} input errors) do not match the {} \
                 items listed ({warnings} warnings, {input_errors} input errors)",
                c.skipped,
                c.warnings,
                c.input_errors,
                self.skipped.len()
            ));
        }
        if let Some(s) = self
            .skipped
            .iter()
            .find(|s| s.file_index >= self.files.len())
        {
            return bad(format!(
                "a skipped item names file {} of {}",
                s.file_index,
                self.files.len()
            ));
        }
        let acc = self.accumulator()?;
        if acc.scenarios() != c.pairs_scored {
            return bad(format!(
                "{} pairs scored but statistics of {} scenarios",
                c.pairs_scored,
                acc.scenarios()
            ));
        }
        Ok(())
    }

    fn accumulator(&self) -> Result<MetricsAccumulator> {
        MetricsAccumulator::from_stats(self.run.config.clone(), &self.statistics)
    }
}

/// Pools shard statistics (each with the path it was read from, for messages) into the
/// summary of one evaluation over all their inputs (see the [module docs](self) for the order
/// of skipped items).
///
/// Fails unless every file has the same run description (configuration, pair mode, model), on
/// the same shard given twice, and when the record shards of one file list do not make up the
/// whole list (all of `0/N` … `N-1/N`, once each).
pub fn merge(parts: &[(PathBuf, EvalStats)]) -> Result<EvalSummary> {
    let (first_path, first) = parts
        .first()
        .ok_or_else(|| Error::Invalid("no statistics files to merge".into()))?;
    // File lists: their offset in the merged order, and the shards seen of each.
    let mut lists: Vec<(&[String], usize, BTreeMap<RecordShard, &Path>)> = Vec::new();
    let mut next_offset = 0;
    let mut accumulator = MetricsAccumulator::new(first.run.config.clone())?;
    let mut counts = EvalCounts::default();
    let mut skipped: Vec<(SkipKey, Skipped)> = Vec::new();
    for (path, part) in parts {
        if part.run != first.run {
            return Err(Error::Invalid(format!(
                "{} and {} describe different runs ({}), so their statistics do not merge: \
                 {} vs {}",
                first_path.display(),
                path.display(),
                run_difference(&first.run, &part.run),
                first.fingerprint,
                part.fingerprint
            )));
        }
        let list = match lists.iter_mut().position(|l| l.0 == part.files.as_slice()) {
            Some(i) => i,
            None => {
                lists.push((&part.files, next_offset, BTreeMap::new()));
                next_offset += part.files.len();
                lists.len() - 1
            }
        };
        let (_, offset, shards) = &mut lists[list];
        if let Some(other) = shards.insert(part.shard, path) {
            return Err(Error::Invalid(format!(
                "{} and {} are the same shard ({} of the same files): each shard must be \
                 merged once",
                other.display(),
                path.display(),
                part.shard
            )));
        }
        accumulator.merge(part.accumulator().map_err(|e| Error::format(path, e))?)?;
        counts.add(&part.counts);
        let offset = *offset;
        skipped.extend(part.skipped.iter().map(|s| {
            let key = (
                offset + s.file_index,
                s.item.record.unwrap_or(usize::MAX),
                s.position,
            );
            (key, s.item.clone())
        }));
    }
    for (files, _, shards) in &lists {
        check_complete(files, shards)?;
    }
    skipped.sort_by_key(|(key, _)| *key);
    let (order, skipped) = skipped.into_iter().unzip();
    Ok(EvalSummary {
        accumulator,
        counts,
        skipped,
        order,
    })
}

/// What differs between two run descriptions, in words.
fn run_difference(a: &RunIdentity, b: &RunIdentity) -> String {
    let mut parts = Vec::new();
    if a.config != b.config {
        parts.push("the metrics configurations differ");
    }
    if a.pair_mode != b.pair_mode {
        parts.push("the pair modes differ");
    }
    if a.model != b.model {
        parts.push("the weights differ");
    }
    parts.join(", ")
}

/// The shards of one file list must be `0/N` … `N-1/N` for one N.
fn check_complete(files: &[String], shards: &BTreeMap<RecordShard, &Path>) -> Result<()> {
    let Some((first, first_path)) = shards.iter().next() else {
        return Ok(());
    };
    let n = first.count;
    let describe = || {
        let shown: Vec<String> = files.iter().take(3).cloned().collect();
        let more = if files.len() > 3 { ", …" } else { "" };
        format!("the statistics of [{}{more}]", shown.join(", "))
    };
    if let Some((other, path)) = shards.iter().find(|(s, _)| s.count != n) {
        return Err(Error::Invalid(format!(
            "{}: {} is shard {first} but {} is shard {other}; the shards of one file list must \
             all split it the same way",
            describe(),
            first_path.display(),
            path.display()
        )));
    }
    if shards.len() as u64 != n {
        let missing: Vec<String> = (0..n)
            .filter(|&i| !shards.contains_key(&RecordShard { index: i, count: n }))
            .take(5)
            .map(|i| format!("{i}/{n}"))
            .collect();
        return Err(Error::Invalid(format!(
            "{}: shard(s) {} missing; the merge of an incomplete set of shards would not be \
             the evaluation of the files",
            describe(),
            missing.join(", ")
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! Sharded evaluation of the synthetic inputs of the evaluation tests (good scenarios, an
    //! undecodable record, a scenario without pairs, a truncated record), with their stand-in
    //! predictor.

    use super::*;
    use crate::eval::evaluate_files;
    use crate::eval::tests::{fake_predict, write_inputs};

    fn options(shard: RecordShard, jobs: usize) -> EvalOptions {
        EvalOptions {
            jobs,
            shard,
            ..EvalOptions::default()
        }
    }

    /// Evaluates `files` as shard `shard` and returns its statistics, written to and read back
    /// from `dir`.
    fn shard_stats(dir: &Path, files: &[PathBuf], shard: RecordShard) -> (PathBuf, EvalStats) {
        let options = options(shard, 2);
        let summary = evaluate_files(files, &options, &fake_predict, &|_| {}).unwrap();
        let path = dir.join(format!(
            "stats-{}-{}-{}.json",
            files.len(),
            shard.index,
            shard.count
        ));
        EvalStats::new(&summary, files, &options, "model")
            .unwrap()
            .write(&path)
            .unwrap();
        let read = EvalStats::read(&path).unwrap();
        (path, read)
    }

    fn whole(files: &[PathBuf]) -> EvalSummary {
        evaluate_files(files, &EvalOptions::default(), &fake_predict, &|_| {}).unwrap()
    }

    fn json(summary: &EvalSummary) -> String {
        serde_json::to_string(&summary.report()).unwrap()
    }

    #[test]
    fn record_shards_merge_to_the_single_run_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let files = write_inputs(dir.path());
        let expected = whole(&files);
        assert_eq!(expected.skipped.len(), 3);
        for n in 1..=4 {
            let mut parts: Vec<_> = (0..n)
                .map(|i| shard_stats(dir.path(), &files, RecordShard::new(i, n).unwrap()))
                .collect();
            let merged = merge(&parts).unwrap();
            assert_eq!(merged, expected, "{n} shards");
            assert_eq!(json(&merged), json(&expected), "{n} shards");
            parts.reverse();
            assert_eq!(merge(&parts).unwrap(), expected, "{n} shards, reversed");
        }
    }

    #[test]
    fn runs_on_parts_of_a_list_merge_in_the_order_given() {
        let dir = tempfile::tempdir().unwrap();
        let files = write_inputs(dir.path());
        let expected = whole(&files);
        let parts = [
            shard_stats(dir.path(), &files[..1], RecordShard::default()),
            shard_stats(dir.path(), &files[1..], RecordShard::new(0, 2).unwrap()),
            shard_stats(dir.path(), &files[1..], RecordShard::new(1, 2).unwrap()),
        ];
        assert_eq!(merge(&parts).unwrap(), expected);
    }

    #[test]
    fn overlapping_incomplete_or_foreign_shards_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let files = write_inputs(dir.path());
        let s = |i, n| shard_stats(dir.path(), &files, RecordShard::new(i, n).unwrap());
        let err = |parts: &[(PathBuf, EvalStats)]| merge(parts).unwrap_err().to_string();
        let e = err(&[s(0, 2), s(0, 2), s(1, 2)]);
        assert!(e.contains("the same shard (0/2"), "{e}");
        let e = err(&[s(0, 3), s(2, 3)]);
        assert!(e.contains("shard(s) 1/3 missing"), "{e}");
        let e = err(&[s(0, 2), s(1, 3)]);
        assert!(e.contains("split it the same way"), "{e}");
        assert!(err(&[]).contains("no statistics files"));

        let mut other_model = s(1, 2);
        other_model.1.run.model = "other".into();
        let e = err(&[s(0, 2), other_model]);
        assert!(e.contains("the weights differ"), "{e}");
        let mut other_config = s(1, 2);
        other_config.1.run.config.speed_lower_bound = 1.5;
        let e = err(&[s(0, 2), other_config]);
        assert!(e.contains("the metrics configurations differ"), "{e}");
    }

    #[test]
    fn truncated_edited_and_foreign_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let files = write_inputs(dir.path());
        let (path, _) = shard_stats(dir.path(), &files, RecordShard::default());
        let text = std::fs::read_to_string(&path).unwrap();
        let bad = dir.path().join("bad.json");
        let read_err = |contents: &str| {
            std::fs::write(&bad, contents).unwrap();
            EvalStats::read(&bad).unwrap_err().to_string()
        };
        let e = read_err(&text[..text.len() / 2]);
        assert!(e.contains("bad.json") && e.contains("truncated"), "{e}");
        let e = read_err(&text[..text.len() - 1]);
        assert!(e.contains("truncated"), "{e}");
        let e = read_err(r#"{"predictions": []}"#);
        assert!(e.contains("not a jam eval statistics file"), "{e}");
        let version = format!("\"jam_version\":\"{JAM_VERSION}\"");
        assert!(text.contains(&version));
        let e = read_err(&text.replace(&version, "\"jam_version\":\"0.0.1-other\""));
        assert!(e.contains("written by jam 0.0.1-other"), "{e}");
        let e = read_err(&text.replace("\"model\":\"model\"", "\"model\":\"edited\""));
        assert!(e.contains("fingerprint"), "{e}");
        let e = read_err(&text.replace("\"pairs_scored\":8", "\"pairs_scored\":7"));
        assert!(
            e.contains("8 scenarios") || e.contains("statistics of 8"),
            "{e}"
        );
        let e = read_err(&text.replace("\"skipped\":3", "\"skipped\":2"));
        assert!(e.contains("do not match"), "{e}");
    }
}
