//! The submission archive: a gzipped tar of `.bin` members at the archive's top level, each a
//! serialized `MotionChallengeSubmission` with the full metadata and a share of the scenario
//! entries, in input order.
//!
//! The bytes depend only on the metadata and the entries: tar headers carry mode 0644, owner 0
//! and time 0, the gzip header time 0, so the same inputs give the same archive.

use super::proto::{ChallengeScenarioPredictions, MotionChallengeSubmission};
use crate::error::{Error, Result};
use crate::limits::{self, SUBMISSION_MEMBER_BYTES, SUBMISSION_MEMBERS};
use flate2::Compression;
use flate2::read::GzDecoder;
use flate2::write::GzEncoder;
use prost::Message;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The name of member `index`: `submission_00000.bin`, `submission_00001.bin`, ….
pub fn member_name(index: usize) -> String {
    format!("submission_{index:05}.bin")
}

/// One member of an archive.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MemberInfo {
    /// Its path in the archive.
    pub name: String,
    /// Its size (bytes).
    pub bytes: u64,
    /// Its scenario entries.
    pub entries: usize,
}

/// Writes a submission archive entry by entry, starting a new member before one would grow
/// past the shard size.
pub struct ArchiveWriter {
    tar: tar::Builder<GzEncoder<BufWriter<File>>>,
    path: PathBuf,
    /// The metadata fields (tags 2–13), appended to every member.
    metadata: Vec<u8>,
    /// The entries (tag 1) of the member being filled.
    current: Vec<u8>,
    current_entries: usize,
    shard_bytes: u64,
    members: Vec<MemberInfo>,
}

impl ArchiveWriter {
    /// Creates `path` for a submission with `header`'s metadata (its entries must be empty),
    /// splitting members at `shard_bytes` (at most [`SUBMISSION_MEMBER_BYTES`]).
    pub fn create(
        path: &Path,
        header: &MotionChallengeSubmission,
        shard_bytes: u64,
    ) -> Result<Self> {
        if !header.scenario_predictions.is_empty() {
            return Err(Error::Invalid(
                "the archive header must hold the metadata only".into(),
            ));
        }
        limits::check(
            "SUBMISSION_MEMBER_BYTES",
            SUBMISSION_MEMBER_BYTES,
            "the shard size",
            path.display(),
            shard_bytes,
        )?;
        let metadata = header.encode_to_vec();
        if shard_bytes <= metadata.len() as u64 {
            return Err(Error::Invalid(format!(
                "a shard size of {shard_bytes} bytes does not leave room for the {} bytes of \
                 metadata every member repeats",
                metadata.len()
            )));
        }
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        let gz = flate2::GzBuilder::new()
            .mtime(0)
            .write(BufWriter::new(file), Compression::default());
        Ok(ArchiveWriter {
            tar: tar::Builder::new(gz),
            path: path.to_path_buf(),
            metadata,
            current: Vec::new(),
            current_entries: 0,
            shard_bytes,
            members: Vec::new(),
        })
    }

    /// Adds one scenario entry (after those added before).
    pub fn push(&mut self, entry: &ChallengeScenarioPredictions) -> Result<()> {
        let len = entry.encoded_len();
        let field =
            prost::encoding::key_len(1) + prost::encoding::encoded_len_varint(len as u64) + len;
        let metadata = self.metadata.len();
        let member = |entries: usize| (entries + metadata) as u64;
        if self.current_entries > 0 && member(self.current.len() + field) > self.shard_bytes {
            self.flush()?;
        }
        limits::check(
            "SUBMISSION_MEMBER_BYTES",
            SUBMISSION_MEMBER_BYTES,
            "an archive member with one scenario entry",
            self.path.display(),
            member(self.current.len() + field),
        )?;
        prost::encoding::message::encode(1, entry, &mut self.current);
        self.current_entries += 1;
        Ok(())
    }

    /// Writes the member being filled: its entries, then the metadata (the fields in tag
    /// order, as a protobuf encoder writes the whole message).
    fn flush(&mut self) -> Result<()> {
        let mut bytes = std::mem::take(&mut self.current);
        bytes.extend_from_slice(&self.metadata);
        let name = member_name(self.members.len());
        let io = |e: std::io::Error| Error::io(&self.path, e);
        let mut header = tar::Header::new_ustar();
        header.set_path(&name).map_err(io)?;
        header.set_size(bytes.len() as u64);
        header.set_mode(0o644);
        header.set_uid(0);
        header.set_gid(0);
        header.set_mtime(0);
        header.set_entry_type(tar::EntryType::Regular);
        header.set_cksum();
        self.tar.append(&header, bytes.as_slice()).map_err(io)?;
        self.members.push(MemberInfo {
            name,
            bytes: bytes.len() as u64,
            entries: self.current_entries,
        });
        self.current_entries = 0;
        Ok(())
    }

    /// Writes the last member and closes the archive; fails if no entry was added.
    pub fn finish(mut self) -> Result<Vec<MemberInfo>> {
        if self.current_entries > 0 {
            self.flush()?;
        }
        if self.members.is_empty() {
            return Err(Error::Invalid(
                "a submission needs at least one scenario entry".into(),
            ));
        }
        let io = |e: std::io::Error| Error::io(&self.path, e);
        let gz = self.tar.into_inner().map_err(io)?;
        let mut file = gz.finish().map_err(io)?;
        file.flush().map_err(io)?;
        Ok(self.members)
    }
}

/// One member as read back.
#[derive(Clone, Debug, PartialEq)]
pub struct ArchiveMember {
    /// Its path in the archive.
    pub name: String,
    /// Its size (bytes).
    pub bytes: u64,
    /// The decoded submission.
    pub submission: MotionChallengeSubmission,
}

/// Reads a submission archive member by member, calling `each` with every regular file in it
/// decoded as a `MotionChallengeSubmission`. Other entries (directories, links) are passed to
/// `skipped` by name. Fails on a broken archive, a member over [`SUBMISSION_MEMBER_BYTES`],
/// more than [`SUBMISSION_MEMBERS`] entries, or a member that is not a submission proto.
pub fn read_archive(
    path: &Path,
    each: &mut dyn FnMut(ArchiveMember) -> Result<()>,
    skipped: &mut dyn FnMut(String),
) -> Result<()> {
    let file = File::open(path).map_err(|e| Error::io(path, e))?;
    let mut archive = tar::Archive::new(GzDecoder::new(BufReader::new(file)));
    let broken =
        |e: std::io::Error| Error::format(path, format!("not a readable tar.gz archive: {e}"));
    for (index, entry) in archive.entries().map_err(broken)?.enumerate() {
        limits::check(
            "SUBMISSION_MEMBERS",
            SUBMISSION_MEMBERS,
            "the number of archive entries",
            path.display(),
            index as u64 + 1,
        )?;
        let mut entry = entry.map_err(broken)?;
        let name = entry.path().map_err(broken)?.display().to_string();
        if !matches!(
            entry.header().entry_type(),
            tar::EntryType::Regular | tar::EntryType::Continuous
        ) {
            skipped(name);
            continue;
        }
        let size = entry.size();
        limits::check(
            "SUBMISSION_MEMBER_BYTES",
            SUBMISSION_MEMBER_BYTES,
            format!("the size of member {name}"),
            path.display(),
            size,
        )?;
        let mut bytes = Vec::with_capacity(size as usize);
        (&mut entry)
            .take(size)
            .read_to_end(&mut bytes)
            .map_err(broken)?;
        if bytes.len() as u64 != size {
            return Err(Error::format(
                path,
                format!("member {name}: {} of its {size} bytes", bytes.len()),
            ));
        }
        let submission = MotionChallengeSubmission::decode(bytes.as_slice()).map_err(|e| {
            Error::format(
                path,
                format!("member {name} is not a MotionChallengeSubmission proto: {e}"),
            )
        })?;
        each(ArchiveMember {
            name,
            bytes: size,
            submission,
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sinks::submit::proto::{
        JointPrediction, ObjectTrajectory, PredictionKind, ScoredJointTrajectory, Trajectory,
    };

    fn entry(k: usize) -> ChallengeScenarioPredictions {
        let trajectory = |a: usize| ObjectTrajectory {
            object_id: Some(a as i32 + 1),
            trajectory: Some(Trajectory {
                center_x: (0..16).map(|i| (k * 100 + i) as f32).collect(),
                center_y: vec![a as f32; 16],
            }),
        };
        ChallengeScenarioPredictions {
            scenario_id: Some(format!("scenario{k}")),
            prediction_set: Some(PredictionKind::JointPrediction(JointPrediction {
                joint_trajectories: vec![ScoredJointTrajectory {
                    trajectories: vec![trajectory(0), trajectory(1)],
                    confidence: Some(1.0),
                }],
            })),
        }
    }

    fn header() -> MotionChallengeSubmission {
        MotionChallengeSubmission {
            account_name: Some("me@example.com".into()),
            unique_method_name: Some("M".into()),
            submission_type: Some(2),
            uses_lidar_data: Some(false),
            ..Default::default()
        }
    }

    fn read_all(path: &Path) -> Vec<ArchiveMember> {
        let mut members = Vec::new();
        let mut each = |m| {
            members.push(m);
            Ok(())
        };
        read_archive(path, &mut each, &mut |n| panic!("{n}")).unwrap();
        members
    }

    #[test]
    fn a_member_is_the_whole_message_as_a_protobuf_encoder_writes_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("one.tar.gz");
        let mut writer = ArchiveWriter::create(&path, &header(), 1 << 20).unwrap();
        let entries: Vec<_> = (0..3).map(entry).collect();
        entries.iter().for_each(|e| writer.push(e).unwrap());
        let members = writer.finish().unwrap();
        assert_eq!(members.len(), 1);
        assert_eq!(members[0].name, "submission_00000.bin");
        assert_eq!(members[0].entries, 3);
        let whole = MotionChallengeSubmission {
            scenario_predictions: entries,
            ..header()
        };
        let read = read_all(&path);
        assert_eq!(read.len(), 1);
        assert_eq!(read[0].submission, whole);
        assert_eq!(read[0].bytes, whole.encode_to_vec().len() as u64);
    }

    #[test]
    fn members_split_before_the_shard_size_and_repeat_the_metadata() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("split.tar.gz");
        let entry_len = entry(0).encoded_len() as u64 + 3; // key and a 2-byte length
        let meta_len = header().encoded_len() as u64;
        // Room for two entries per member, not three.
        let shard = meta_len + 2 * entry_len + entry_len / 2;
        let mut writer = ArchiveWriter::create(&path, &header(), shard).unwrap();
        for k in 0..5 {
            writer.push(&entry(k)).unwrap();
        }
        let members = writer.finish().unwrap();
        let counts: Vec<usize> = members.iter().map(|m| m.entries).collect();
        assert_eq!(counts, [2, 2, 1]);
        assert!(members.iter().all(|m| m.bytes <= shard));
        let read = read_all(&path);
        let names: Vec<&str> = read.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "submission_00000.bin",
                "submission_00001.bin",
                "submission_00002.bin"
            ]
        );
        let mut ids = Vec::new();
        for m in &read {
            let mut h = m.submission.clone();
            ids.extend(
                h.scenario_predictions
                    .drain(..)
                    .map(|e| e.scenario_id.unwrap()),
            );
            assert_eq!(h, header(), "{}", m.name);
        }
        assert_eq!(
            ids,
            (0..5).map(|k| format!("scenario{k}")).collect::<Vec<_>>()
        );
    }

    #[test]
    fn empty_archives_and_tiny_shards_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.tar.gz");
        let writer = ArchiveWriter::create(&path, &header(), 1 << 20).unwrap();
        assert!(writer.finish().is_err());
        assert!(ArchiveWriter::create(&path, &header(), 3).is_err());
        let Err(e) = ArchiveWriter::create(&path, &header(), SUBMISSION_MEMBER_BYTES + 1) else {
            panic!("a shard size over the limit is accepted")
        };
        assert!(e.to_string().contains("SUBMISSION_MEMBER_BYTES"), "{e}");
        let mut with_entry = header();
        with_entry.scenario_predictions.push(entry(0));
        assert!(ArchiveWriter::create(&path, &with_entry, 1 << 20).is_err());
    }

    #[test]
    fn a_broken_archive_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("one.tar.gz");
        let mut writer = ArchiveWriter::create(&path, &header(), 1 << 20).unwrap();
        writer.push(&entry(0)).unwrap();
        writer.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
        let e = read_archive(&path, &mut |_| Ok(()), &mut |_| {}).unwrap_err();
        assert!(e.to_string().contains("one.tar.gz"), "{e}");
        std::fs::write(&path, b"not gzip").unwrap();
        assert!(read_archive(&path, &mut |_| Ok(()), &mut |_| {}).is_err());
    }
}
