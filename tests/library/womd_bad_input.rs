//! Bad input: broken TFRecord framing, records that are not Scenarios, and scenarios whose
//! pairs cannot be built. Each gives a clear error for what it affects; the rest is still built.

use crate::common;

use jam::ScenarioInput;
use jam::scene::{PairMode, SceneBuilder};
use jam::sources::womd::tfrecord::{TfRecordReader, encode_record};
use std::io::Cursor;

fn scenario_bytes() -> Option<Vec<u8>> {
    let path = common::fixture("womd/womd_scenario_input.tfrecord")?;
    Some(std::fs::read(path).expect("read fixture"))
}

fn scenario() -> Option<ScenarioInput> {
    let path = common::fixture("womd/womd_scenario_input.tfrecord")?;
    jam::sources::womd::read_scenarios(path)
        .expect("open")
        .next()
        .map(|s| s.expect("decode"))
}

fn records(bytes: Vec<u8>) -> Vec<jam::Result<Vec<u8>>> {
    TfRecordReader::new(Cursor::new(bytes), "test.tfrecord").collect()
}

fn message<T: std::fmt::Debug>(r: &jam::Result<T>) -> String {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn tfrecord_reads_the_fixture_record_with_valid_checksums() {
    let Some(bytes) = scenario_bytes() else {
        return;
    };
    let all = records(bytes.clone());
    assert_eq!(all.len(), 1);
    let data = all[0].as_ref().expect("valid record");
    assert_eq!(data.len() + 16, bytes.len());
    // Re-framing the payload gives back the file byte for byte (same checksums).
    assert_eq!(encode_record(data), bytes);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn truncated_file_names_file_and_record() {
    let Some(bytes) = scenario_bytes() else {
        return;
    };
    let two = [bytes.clone(), bytes.clone()].concat();
    for cut in [bytes.len() + 5, bytes.len() + 500, two.len() - 2] {
        let all = records(two[..cut].to_vec());
        assert_eq!(all.len(), 2, "cut at {cut}");
        assert!(all[0].is_ok(), "the intact first record is still read");
        let msg = message(&all[1]);
        assert!(msg.contains("test.tfrecord"), "{msg}");
        assert!(msg.contains("record 1"), "{msg}");
        assert!(msg.contains("truncated"), "{msg}");
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn corrupted_data_checksum_is_reported() {
    let Some(mut bytes) = scenario_bytes() else {
        return;
    };
    bytes[1000] ^= 0x40;
    let all = records(bytes);
    assert_eq!(all.len(), 1);
    let msg = message(&all[0]);
    assert!(
        msg.contains("record 0") && msg.contains("data checksum mismatch"),
        "{msg}"
    );
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn corrupted_length_checksum_is_reported_and_stops_the_stream() {
    let Some(bytes) = scenario_bytes() else {
        return;
    };
    let mut two = [bytes.clone(), bytes.clone()].concat();
    two[bytes.len() + 2] ^= 0x01; // the second record's length
    let all = records(two);
    assert_eq!(all.len(), 2, "nothing after a broken header is read");
    assert!(all[0].is_ok());
    let msg = message(&all[1]);
    assert!(
        msg.contains("record 1") && msg.contains("length checksum mismatch"),
        "{msg}"
    );
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn record_that_is_not_a_scenario_is_an_error_and_the_next_record_still_decodes() {
    let Some(bytes) = scenario_bytes() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("jam-womd-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("mixed.tfrecord");
    let garbage = encode_record(&[0xff; 64]); // wire type 7: not protobuf at all
    let empty = encode_record(b""); // valid protobuf, but no Scenario content
    std::fs::write(&path, [garbage, empty, bytes].concat()).unwrap();
    let all: Vec<_> = jam::sources::womd::read_scenarios(&path).unwrap().collect();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(all.len(), 3);
    let msg = message(&all[0]);
    assert!(
        msg.contains("record 0") && msg.contains("not a WOMD Scenario"),
        "{msg}"
    );
    let msg = message(&all[1]);
    assert!(
        msg.contains("record 1") && msg.contains("not a WOMD Scenario"),
        "{msg}"
    );
    assert_eq!(all[2].as_ref().unwrap().scenario_id, "ee519cf571686d19");
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn scenario_without_tracks_to_predict_is_an_error() {
    let Some(mut input) = scenario() else { return };
    input.tracks_to_predict.clear();
    input.objects_of_interest.clear();
    let builder = SceneBuilder::new(&input).unwrap();
    for mode in [PairMode::Training, PairMode::Test] {
        let msg = message(&builder.pairs(mode));
        assert!(
            msg.contains("ee519cf571686d19") && msg.contains("no tracks_to_predict"),
            "{msg}"
        );
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn object_of_interest_missing_from_tracks_to_predict_is_an_error() {
    let Some(mut input) = scenario() else { return };
    // Track 234 (id 2694) is an object of interest; drop it from tracks_to_predict.
    assert_eq!(input.tracks[234].id, 2694);
    input.tracks_to_predict.retain(|&t| t != 234);
    let builder = SceneBuilder::new(&input).unwrap();
    for mode in [PairMode::Training, PairMode::Test] {
        let msg = message(&builder.pairs(mode));
        assert!(
            msg.contains("2694") && msg.contains("not among the tracks_to_predict"),
            "{msg}"
        );
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn agent_without_valid_current_state_fails_only_its_pairs() {
    let Some(mut input) = scenario() else { return };
    // Track 229 loses its current state (positions kept, so the pair list is unchanged).
    input.tracks[229].states[10].valid = false;
    let builder = SceneBuilder::new(&input).unwrap();
    let built = builder.build_all(PairMode::Training).unwrap();
    assert_eq!(built.len(), 8);
    let reference_dir = common::fixture("womd/reference");
    for (pair, result) in &built {
        let name = pair.file_stem(&input.scenario_id);
        if pair.agents.contains(&229) {
            let msg = message(result);
            assert!(
                msg.contains(&name) && msg.contains("no valid state"),
                "{msg}"
            );
            continue;
        }
        let arrays = result.as_ref().unwrap_or_else(|e| panic!("{name}: {e}"));
        // Arrays that depend only on the two agents are those of the reference file.
        if let Some(dir) = &reference_dir {
            let npz = candle_core::npy::NpzTensors::new(dir.join(format!("{name}.npz"))).unwrap();
            for (key, ours) in [
                ("ego", &arrays.ego),
                ("map_lanes", &arrays.map_lanes),
                ("map_crosswalks", &arrays.map_crosswalks),
            ] {
                let r = npz.get(key).unwrap().unwrap().flatten_all().unwrap();
                let r = r.to_vec1::<f32>().unwrap();
                assert!(
                    ours.iter().zip(&r).all(|(a, b)| (a - b).abs() <= 1e-4),
                    "{name} {key} differs from the reference"
                );
            }
        }
    }
    assert_eq!(built.iter().filter(|(_, r)| r.is_ok()).count(), 6);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn test_mode_on_three_tracks_to_predict_is_an_error_not_a_crash() {
    let Some(path) = common::fixture("womd/motion_data_one_scenario.tfrecord") else {
        return;
    };
    let input = jam::sources::womd::read_scenarios(path)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    assert_eq!(input.scenario_id, "637f20cafde22ff8");
    let builder = SceneBuilder::new(&input).unwrap();
    let msg = message(&builder.pairs(PairMode::Test));
    assert!(
        msg.contains("637f20cafde22ff8") && msg.contains("test mode"),
        "{msg}"
    );
    // Training mode: all 6 ordered pairs of {42, 43, 72}, labelled r (womd/README.md), built.
    let built = builder.build_all(PairMode::Training).unwrap();
    let mut names: Vec<String> = built
        .iter()
        .map(|(p, _)| p.file_stem(&input.scenario_id))
        .collect();
    names.sort();
    let mut expected: Vec<String> = [(42, 43), (42, 72), (43, 42), (43, 72), (72, 42), (72, 43)]
        .iter()
        .map(|(a, b)| format!("637f20cafde22ff8_{a}_{b}_r"))
        .collect();
    expected.sort();
    assert_eq!(names, expected);
    for (pair, result) in &built {
        let arrays = result.as_ref().unwrap_or_else(|e| panic!("{pair:?}: {e}"));
        arrays.to_scene().unwrap();
    }
}
