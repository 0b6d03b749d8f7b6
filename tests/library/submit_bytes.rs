//! The submission writer's bytes on a tiny hand-made case, against bytes derived by hand from
//! the protobuf wire format (not against our own decoder).
//!
//! The case: scenario `s1`, two joint modes, agents with track ids 7 and 300, metadata with
//! account `me`, method `M`, author `A`, the flags false, false, true, 12.2M parameters and one
//! public model `P`. The modes come in probability order (network mode 1, p = 0.75, first);
//! the submission lists them in network order.

use jam::modes::{AgentTrajectory, JointMode, JointModes, RawOutputs, TrajectoryPoint};
use jam::sinks::submit::archive::ArchiveWriter;
use jam::sinks::submit::{SubmissionMetadata, scenario_entry};
use std::io::Read;

/// Global x of agent `a` in network mode `j` at future step `t` (0..80): every value is an
/// integer or a quarter, exact in f32.
fn x(a: usize, j: usize, t: usize) -> f32 {
    (1000 * a + 100 * j + t) as f32
}

/// Global y likewise.
fn y(a: usize, j: usize, t: usize) -> f32 {
    (10 * a + j) as f32 - 0.25 * t as f32
}

fn modes() -> JointModes {
    let agent = |a: usize, j: usize| {
        let points: Vec<TrajectoryPoint> = (0..80)
            .map(|t| TrajectoryPoint {
                x: x(a, j, t),
                y: y(a, j, t),
                std_x: 1.0,
                std_y: 1.0,
                heading: 0.0,
                speed: 0.0,
            })
            .collect();
        AgentTrajectory {
            track_id: Some([7, 300][a]),
            // The scene frame is not what a submission reads: make it obviously different.
            scene: vec![
                TrajectoryPoint {
                    x: -1.0,
                    ..points[0]
                };
                80
            ],
            global: Some(points),
        }
    };
    let mode = |j: usize, probability: f32| JointMode {
        index: j,
        probability,
        agents: [agent(0, j), agent(1, j)],
    };
    JointModes {
        name: None,
        scenario_id: Some("s1".into()),
        pose: None,
        // Most probable first, as JointModes keeps them.
        modes: vec![mode(1, 0.75), mode(0, 0.25)],
        marginals: [Vec::new(), Vec::new()],
        raw: RawOutputs {
            marginal_interactions: Vec::new(),
            marginal_scores: Vec::new(),
            joint_interactions: Vec::new(),
            joint_scores: Vec::new(),
            marginal_modes: 0,
            joint_modes: 2,
            future_len: 80,
        },
    }
}

fn metadata() -> SubmissionMetadata {
    SubmissionMetadata {
        account_name: "me".into(),
        method_name: "M".into(),
        authors: vec!["A".into()],
        uses_public_model_pretraining: true,
        public_model_names: vec!["P".into()],
        ..SubmissionMetadata::new(12_202_370)
    }
}

/// A packed float field: key, length 64 (16 floats × 4 bytes, one varint byte 0x40), then each
/// float as fixed32, i.e. its IEEE-754 bits little-endian.
fn packed(key: u8, values: impl Iterator<Item = f32>) -> Vec<u8> {
    let mut out = vec![key, 0x40];
    for v in values {
        out.extend(v.to_le_bytes());
    }
    assert_eq!(out.len(), 66);
    out
}

/// The bytes, derived by hand. Keys are `(field << 3) | wire type` (0 varint, 2 length-delimited,
/// 5 fixed32); lengths are varints (7 bits per byte, low group first, high bit = more).
///
/// ```text
/// Trajectory (132 bytes):       0x12 0x40 <16 × f32 center_x>  0x1A 0x40 <16 × f32 center_y>
///   points: future steps 4, 9, …, 79 (scenario steps 15, 20, …, 90)
/// ObjectTrajectory id 7 (137):  0x08 0x07 | 0x12 0x84 0x01 <Trajectory>      (132 = 0x84 0x01)
/// ObjectTrajectory id 300 (138): 0x08 0xAC 0x02 | 0x12 0x84 0x01 <Trajectory> (300 = 0xAC 0x02)
/// ScoredJointTrajectory (286):  0x12 0x89 0x01 <obj 7>  0x12 0x8A 0x01 <obj 300>  0x1D <f32 p>
///   (3 + 137 + 3 + 138 + 5 = 286)
/// JointPrediction (578):        0x0A 0x9E 0x02 <mode 0>  0x0A 0x9E 0x02 <mode 1>  (286 = 0x9E 0x02)
/// ChallengeScenarioPredictions (585): 0x0A 0x02 "s1" | 0x1A 0xC2 0x04 <JointPrediction>
///   (578 = 0xC2 0x04; 4 + 3 + 578 = 585)
/// MotionChallengeSubmission:    0x0A 0xC9 0x04 <entry>                         (585 = 0xC9 0x04)
///   0x10 0x02 (submission_type 2)  0x1A 0x02 "me"  0x22 0x01 "M"  0x2A 0x01 "A"
///   0x48 0x00  0x50 0x00  0x58 0x01 (flags 9, 10, 11)  0x62 0x05 "12.2M"  0x6A 0x01 "P"
/// ```
fn expected_bytes() -> Vec<u8> {
    let trajectory = |a: usize, j: usize| {
        let steps = || (0..16).map(|i| 5 * i + 4);
        let mut t = packed(0x12, steps().map(|s| x(a, j, s)));
        t.extend(packed(0x1A, steps().map(|s| y(a, j, s))));
        assert_eq!(t.len(), 132);
        t
    };
    let object = |a: usize, j: usize| {
        let mut o = match a {
            0 => vec![0x08, 0x07],
            _ => vec![0x08, 0xAC, 0x02],
        };
        o.extend([0x12, 0x84, 0x01]);
        o.extend(trajectory(a, j));
        o
    };
    let mode = |j: usize, p: f32| {
        let mut m = vec![0x12, 0x89, 0x01];
        m.extend(object(0, j));
        m.extend([0x12, 0x8A, 0x01]);
        m.extend(object(1, j));
        m.push(0x1D);
        m.extend(p.to_le_bytes());
        assert_eq!(m.len(), 286);
        m
    };
    let mut joint = vec![0x0A, 0x9E, 0x02];
    joint.extend(mode(0, 0.25));
    joint.extend([0x0A, 0x9E, 0x02]);
    joint.extend(mode(1, 0.75));
    assert_eq!(joint.len(), 578);
    let mut entry = vec![0x0A, 0x02, b's', b'1', 0x1A, 0xC2, 0x04];
    entry.extend(joint);
    assert_eq!(entry.len(), 585);
    let mut out = vec![0x0A, 0xC9, 0x04];
    out.extend(entry);
    out.extend([
        0x10, 0x02, 0x1A, 0x02, b'm', b'e', 0x22, 0x01, b'M', 0x2A, 0x01, b'A',
    ]);
    out.extend([0x48, 0x00, 0x50, 0x00, 0x58, 0x01]);
    out.extend([0x62, 0x05]);
    out.extend(b"12.2M");
    out.extend([0x6A, 0x01, b'P']);
    out
}

#[test]
fn the_writer_produces_the_hand_derived_bytes() {
    // The confidences' bits, by hand: 0.25 = 2^-2 → 0x3E800000, 0.75 = 1.5·2^-1 → 0x3F400000.
    assert_eq!(0.25f32.to_le_bytes(), [0x00, 0x00, 0x80, 0x3E]);
    assert_eq!(0.75f32.to_le_bytes(), [0x00, 0x00, 0x40, 0x3F]);

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tiny.tar.gz");
    let entry = scenario_entry(&modes()).unwrap();
    let mut writer = ArchiveWriter::create(&path, &metadata().to_proto(), 1 << 20).unwrap();
    writer.push(&entry).unwrap();
    writer.finish().unwrap();

    // Unpack with the tar and gzip readers directly (not our archive reader).
    let file = std::fs::File::open(&path).unwrap();
    let mut archive = tar::Archive::new(flate2::read::GzDecoder::new(file));
    let mut members = Vec::new();
    for e in archive.entries().unwrap() {
        let mut e = e.unwrap();
        let name = e.path().unwrap().display().to_string();
        assert_eq!(e.header().entry_type(), tar::EntryType::Regular);
        assert_eq!(e.header().mtime().unwrap(), 0);
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).unwrap();
        members.push((name, bytes));
    }
    assert_eq!(members.len(), 1);
    let (name, bytes) = &members[0];
    assert_eq!(name, "submission_00000.bin", "a flat .bin member");
    let expected = expected_bytes();
    if let Some(i) = bytes.iter().zip(&expected).position(|(a, b)| a != b) {
        panic!(
            "first difference at byte {i}: ours {:02x?}, expected {:02x?}",
            &bytes[i..(i + 8).min(bytes.len())],
            &expected[i..(i + 8).min(expected.len())]
        );
    }
    assert_eq!(bytes.len(), expected.len());
}

#[test]
fn the_archive_is_the_same_for_the_same_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str| {
        let path = dir.path().join(name);
        let mut writer = ArchiveWriter::create(&path, &metadata().to_proto(), 1 << 20).unwrap();
        writer.push(&scenario_entry(&modes()).unwrap()).unwrap();
        writer.finish().unwrap();
        std::fs::read(path).unwrap()
    };
    assert_eq!(write("a.tar.gz"), write("b.tar.gz"));
}
