//! The body of the `ros2` fuzz target, shared with its stable replay test (the ros crate's
//! `tests/ros/hostile.rs`, which includes this file), so both run the same code. Any bytes are
//! accepted; `Ok` or `Err` is fine, a panic (or an allocation far beyond the input) is the bug.

#![allow(dead_code)]

use jam_ros::bag::{BagReader, BagRecord};
use jam_ros::msg::{
    Message, Odometry, PredictedObjects, SceneUpdate, TrackedObjects, ros2msg_schema,
};
use std::io::Cursor;

/// Most records read from one input.
const RECORDS: usize = 10_000;

/// Every CDR decoder of the messages the node and the replay read or write, on `bytes`.
fn decode_all(bytes: &[u8]) {
    let _ = TrackedObjects::from_cdr(bytes);
    let _ = Odometry::from_cdr(bytes);
    let _ = PredictedObjects::from_cdr(bytes);
    let _ = SceneUpdate::from_cdr(bytes);
}

/// The message of `name` (a schema's type name) decoded from `bytes`, when it is one of ours.
fn decode_as(name: &str, bytes: &[u8]) {
    match name {
        TrackedObjects::NAME => drop(TrackedObjects::from_cdr(bytes)),
        Odometry::NAME => drop(Odometry::from_cdr(bytes)),
        PredictedObjects::NAME => drop(PredictedObjects::from_cdr(bytes)),
        SceneUpdate::NAME => drop(SceneUpdate::from_cdr(bytes)),
        _ => decode_all(bytes),
    }
}

/// `ros2`: the input as a CDR payload of every message type, then as an MCAP file read
/// record by record, each message decoded as its channel's schema says (every type when it
/// names none of ours), each schema's name looked up.
pub fn ros2(data: &[u8]) {
    decode_all(data);
    let mut reader = BagReader::new(Cursor::new(data), "fuzz.mcap");
    for _ in 0..RECORDS {
        match reader.next_record() {
            Ok(Some(BagRecord::Schema(s))) => {
                let _ = ros2msg_schema(&s.name);
            }
            Ok(Some(BagRecord::Message(m))) => {
                let schema = reader.schemas().get(&m.channel.schema_id);
                match schema {
                    Some(s) => decode_as(&s.name, &m.data),
                    None => decode_all(&m.data),
                }
            }
            Ok(Some(_)) => {}
            Ok(None) | Err(_) => break,
        }
    }
}
