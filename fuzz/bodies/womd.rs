//! The bodies of the WOMD fuzz targets, shared with their stable replay test
//! (`tests/library/fuzz_replay_womd.rs`, which includes this file), so both run the same code.
//! Whatever the input, these must return without panicking; errors are expected.

#![allow(dead_code)] // each target uses one body

use jam::scene::{PairMode, SceneBuilder};
use jam::sources::womd::TfRecordReader;
use std::io::Cursor;

/// Most pairs built per mode and input (each costs a scene build).
const PAIRS: usize = 8;

/// `tfrecord`: every record of `data` read as a TFRecord stream; the intact ones decoded as
/// scenarios.
pub fn tfrecord(data: &[u8]) {
    let records = TfRecordReader::new(Cursor::new(data), "fuzz.tfrecord").take(1000);
    for bytes in records.flatten() {
        let _ = jam::sources::womd::decode_scenario(&bytes, "fuzz.tfrecord: record");
    }
}

/// `scenario`: `data` decoded as a `Scenario` proto, its warnings, its pairs in both modes and
/// their scenes.
pub fn scenario(data: &[u8]) {
    let Ok(input) = jam::sources::womd::decode_scenario(data, "fuzz") else {
        return;
    };
    let _ = input.warnings();
    let _ = jam::eval::eval_tracks(&input);
    let Ok(builder) = SceneBuilder::new(&input) else {
        return;
    };
    for mode in [PairMode::Training, PairMode::Test] {
        let Ok(pairs) = builder.pairs(mode) else {
            continue;
        };
        for pair in pairs.into_iter().take(PAIRS) {
            let _ = builder.scene(pair, mode);
        }
    }
}
