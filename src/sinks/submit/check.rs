//! `jam submit --check`: re-read an archive and summarise it against the server's rules.

use super::archive::{MemberInfo, read_archive};
use super::proto::{MotionChallengeSubmission, SubmissionType};
use super::validate::{EntryProblem, MetadataProblem, validate_entry, validate_metadata};
use crate::error::Result;
use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The scenarios an archive is checked against: scenario id → its `tracks_to_predict` track
/// ids (in proto order).
pub type ExpectedScenarios = BTreeMap<String, Vec<i64>>;

/// The `tracks_to_predict` ids of every scenario in WOMD TFRecord files (decoded, not
/// predicted), to check an archive against; a scenario id read twice keeps its first record's.
/// Fails on a file or record that cannot be read.
pub fn expected_scenarios(files: &[PathBuf]) -> Result<ExpectedScenarios> {
    let mut expected = ExpectedScenarios::new();
    for path in files {
        for input in crate::sources::womd::read_scenarios(path)? {
            let input = input?;
            let ids = super::tracks_to_predict_ids(&input);
            expected.entry(input.scenario_id).or_insert(ids);
        }
    }
    Ok(expected)
}

/// What [`check_archive`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArchiveReport {
    /// The members read, in archive order.
    pub members: Vec<MemberInfo>,
    /// Archive entries that are not regular files (ignored).
    pub ignored: Vec<String>,
    /// Members not at the archive's top level.
    pub nested: Vec<String>,
    /// The first member's metadata (its entries left out).
    pub metadata: Option<MotionChallengeSubmission>,
    /// What is wrong with the metadata.
    pub metadata_problems: Vec<MetadataProblem>,
    /// Members whose metadata differs from the first member's.
    pub metadata_mismatch: Vec<String>,
    /// Scenario entries read.
    pub entries: usize,
    /// Valid entries by number of modes.
    pub modes: BTreeMap<usize, usize>,
    /// Invalid entries: the scenario id (or the member and entry index) and the problem.
    pub invalid: Vec<(String, EntryProblem)>,
    /// Scenario ids that appear more than once.
    pub duplicates: Vec<String>,
    /// With expected scenarios: entries whose ids were checked against `tracks_to_predict`.
    pub ids_checked: usize,
    /// With expected scenarios: entries for scenarios that are not among them.
    pub unknown: Vec<String>,
    /// With expected scenarios: those without an entry.
    pub not_in_archive: Vec<String>,
}

impl ArchiveReport {
    /// Whether the server would take the archive: metadata complete and the same in every
    /// member, every entry valid, no scenario twice, no unknown scenario. Scenarios missing
    /// from the archive are reported apart ([`ArchiveReport::not_in_archive`]).
    pub fn is_valid(&self) -> bool {
        !self.members.is_empty()
            && self.metadata_problems.is_empty()
            && self.metadata_mismatch.is_empty()
            && self.invalid.is_empty()
            && self.duplicates.is_empty()
            && self.unknown.is_empty()
    }

    /// A human-readable summary: members, metadata, scenarios, modes, ids, problems.
    pub fn summary(&self) -> String {
        const SHOWN: usize = 10;
        let mut s = String::new();
        let list = |s: &mut String, title: &str, items: &[String]| {
            if items.is_empty() {
                return;
            }
            let _ = writeln!(s, "{title}: {}", items.len());
            for item in items.iter().take(SHOWN) {
                let _ = writeln!(s, "  {item}");
            }
            if items.len() > SHOWN {
                let _ = writeln!(s, "  … and {} more", items.len() - SHOWN);
            }
        };
        let _ = writeln!(s, "members: {}", self.members.len());
        for m in &self.members {
            let _ = writeln!(
                s,
                "  {}: {} bytes, {} scenarios",
                m.name, m.bytes, m.entries
            );
        }
        list(&mut s, "not at the archive's top level", &self.nested);
        list(&mut s, "ignored entries (not regular files)", &self.ignored);
        if let Some(m) = &self.metadata {
            let text = |v: &Option<String>| v.as_deref().unwrap_or("(not set)").to_string();
            let flag = |v: Option<bool>| v.map_or("(not set)".to_string(), |b| b.to_string());
            let kind = match m.submission_type.map(SubmissionType::try_from) {
                Some(Ok(t)) => format!("{t:?}"),
                Some(Err(_)) => format!("{:?} (unknown)", m.submission_type),
                None => "(not set)".into(),
            };
            let _ = writeln!(s, "metadata:");
            let _ = writeln!(s, "  submission_type: {kind}");
            let _ = writeln!(s, "  account_name: {}", text(&m.account_name));
            let _ = writeln!(s, "  unique_method_name: {}", text(&m.unique_method_name));
            let _ = writeln!(s, "  authors: {:?}", m.authors);
            let _ = writeln!(s, "  affiliation: {}", text(&m.affiliation));
            let _ = writeln!(s, "  description: {}", text(&m.description));
            let _ = writeln!(s, "  method_link: {}", text(&m.method_link));
            let _ = writeln!(s, "  uses_lidar_data: {}", flag(m.uses_lidar_data));
            let _ = writeln!(s, "  uses_camera_data: {}", flag(m.uses_camera_data));
            let _ = writeln!(
                s,
                "  uses_public_model_pretraining: {}",
                flag(m.uses_public_model_pretraining)
            );
            let _ = writeln!(s, "  public_model_names: {:?}", m.public_model_names);
            let _ = writeln!(
                s,
                "  num_model_parameters: {}",
                text(&m.num_model_parameters)
            );
        }
        let problems: Vec<String> = self
            .metadata_problems
            .iter()
            .map(|p| p.to_string())
            .collect();
        list(&mut s, "metadata problems", &problems);
        list(
            &mut s,
            "members with other metadata than the first",
            &self.metadata_mismatch,
        );
        let _ = writeln!(
            s,
            "scenarios: {} ({} valid, {} invalid)",
            self.entries,
            self.entries - self.invalid.len(),
            self.invalid.len()
        );
        let modes: Vec<String> = self
            .modes
            .iter()
            .map(|(modes, n)| format!("{modes} modes: {n}"))
            .collect();
        let _ = writeln!(
            s,
            "modes: {}",
            if modes.is_empty() {
                "-".into()
            } else {
                modes.join(", ")
            }
        );
        let valid = self.entries - self.invalid.len();
        let _ = writeln!(
            s,
            "ids: 2 distinct objects, the same in every mode, in {valid} of {} scenarios",
            self.entries
        );
        if self.ids_checked > 0 || !self.not_in_archive.is_empty() || !self.unknown.is_empty() {
            let _ = writeln!(
                s,
                "ids equal to the scenario's tracks_to_predict: {} of {} checked",
                self.ids_checked
                    - self
                        .invalid
                        .iter()
                        .filter(|(_, p)| matches!(p, EntryProblem::WrongObjects { .. }))
                        .count(),
                self.ids_checked
            );
        }
        let invalid: Vec<String> = self
            .invalid
            .iter()
            .map(|(id, p)| format!("{id}: {p}"))
            .collect();
        list(&mut s, "invalid scenario entries", &invalid);
        list(&mut s, "scenarios listed more than once", &self.duplicates);
        list(
            &mut s,
            "entries for scenarios not among the inputs",
            &self.unknown,
        );
        list(&mut s, "scenarios without an entry", &self.not_in_archive);
        let _ = write!(
            s,
            "result: {}",
            if self.is_valid() { "valid" } else { "INVALID" }
        );
        s
    }
}

/// Reads an archive and applies the server's rules to it; with `expected`, also checks each
/// entry's ids against its scenario's `tracks_to_predict` and lists the scenarios it lacks.
/// Fails only when the archive cannot be read.
pub fn check_archive(path: &Path, expected: Option<&ExpectedScenarios>) -> Result<ArchiveReport> {
    let mut report = ArchiveReport::default();
    let mut seen: HashSet<String> = HashSet::new();
    let mut ignored = Vec::new();
    read_archive(
        path,
        &mut |member| {
            if member.name.contains('/') {
                report.nested.push(member.name.clone());
            }
            let mut header = member.submission;
            let entries = std::mem::take(&mut header.scenario_predictions);
            match &report.metadata {
                None => {
                    report.metadata_problems = validate_metadata(&header);
                    report.metadata = Some(header);
                }
                Some(first) if *first != header => {
                    report.metadata_mismatch.push(member.name.clone())
                }
                Some(_) => {}
            }
            for (index, entry) in entries.iter().enumerate() {
                report.entries += 1;
                let label = match entry.scenario_id.as_deref() {
                    Some(id) if !id.is_empty() => id.to_string(),
                    _ => format!("{} entry {index}", member.name),
                };
                let ids = match (expected, entry.scenario_id.as_deref()) {
                    (Some(expected), Some(id)) => match expected.get(id) {
                        Some(ids) => {
                            report.ids_checked += 1;
                            Some(ids.as_slice())
                        }
                        None => {
                            report.unknown.push(id.to_string());
                            None
                        }
                    },
                    _ => None,
                };
                match validate_entry(entry, ids) {
                    Ok(summary) => *report.modes.entry(summary.modes).or_default() += 1,
                    Err(problem) => report.invalid.push((label.clone(), problem)),
                }
                if entry.scenario_id.is_some() && !seen.insert(label.clone()) {
                    report.duplicates.push(label);
                }
            }
            report.members.push(MemberInfo {
                name: member.name,
                bytes: member.bytes,
                entries: entries.len(),
            });
            Ok(())
        },
        &mut |name| ignored.push(name),
    )?;
    report.ignored = ignored;
    if let Some(expected) = expected {
        report.not_in_archive = expected
            .keys()
            .filter(|id| !seen.contains(*id))
            .cloned()
            .collect();
    }
    Ok(report)
}
