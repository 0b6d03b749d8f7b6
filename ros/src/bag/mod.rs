//! rosbag2 MCAP files: read ([`BagReader`]), written ([`BagWriter`]), and replayed through the
//! prediction stage ([`replay`]) into one output bag: the input's messages, the predicted
//! objects, and a Foxglove scene ([`Scene`]) as `foxglove_msgs/msg/SceneUpdate` on
//! [`SCENE_TOPIC`] (lanes near the agents, the objects' boxes, each mode's path in jam's
//! colours), which Foxglove's 3D panel shows as it is and rosbags reads like any other topic.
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
pub use scene::{EgoBox, MAP_RADIUS, SCENE_TOPIC, Scene};
pub use write::{BagWriter, CHUNK_BYTES, ROS2_PROFILE, ZSTD_LEVEL};
