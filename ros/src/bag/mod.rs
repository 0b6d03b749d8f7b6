//! rosbag2 MCAP files: read ([`BagReader`]), written ([`BagWriter`]), and replayed through the
//! prediction stage ([`replay`]), with a Foxglove scene ([`Scene`]) in a file of its own.
//!
//! A rosbag2 MCAP file has profile `ros2`; each topic is a channel with message encoding
//! `cdr` and a schema named `pkg/msg/Name` of encoding `ros2msg` (the `.msg` text and its
//! dependencies); its messages are the CDR payloads, each with a log time (when recorded) and
//! a publish time. rosbag2 writes chunks uncompressed, lz4- or zstd-compressed; all three are
//! read. The replay's output is always zstd (see [`BagWriter`]).

mod read;
mod replay;
mod scene;
mod write;

pub use read::{BagMessage, BagReader, BagRecord, Channel, Metadata, Schema};
pub use replay::{
    MAX_KEPT_WARNINGS, ODOMETRY_TOPIC, OUTPUT_TOPIC, ReplayOptions, ReplaySummary, TRACKED_TOPIC,
    replay,
};
pub use scene::{
    CubePrimitive, EgoBox, FoxglovePose, FoxgloveTime, KeyValuePair, LinePrimitive, MAP_RADIUS,
    Rgba, SCENE_SCHEMA, SCENE_TOPIC, Scene, SceneEntity, SceneEntityDeletion, SceneUpdate, Xyz,
    Xyzw, foxglove_time, scene_update_schema,
};
pub use write::{BagWriter, CHUNK_BYTES, ROS2_PROFILE, ZSTD_LEVEL};
