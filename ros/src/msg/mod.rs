//! ROS 2 messages and their CDR bytes.
//!
//! Every type of `TrackedObjects`, `PredictedObjects` and `nav_msgs/Odometry`, as plain Rust
//! structs (re-exported here), with their wire form: CDR (XCDR1, little endian) after the 4-byte
//! encapsulation header `00 01 00 00`, alignment counted from the end of that header, exactly
//! as ROS 2's DDS middlewares and rosbag2 write them. Every type is a [`Message`] (a nested
//! type, `Header` or `Pose`, is a ROS 2 message of its own too), and [`ros2msg_schema`] gives
//! the rosbag2 MCAP schema text of each. Beside them, the `foxglove_msgs` types of a 3D scene
//! (`SceneUpdate` and what it holds), which Foxglove shows as they are.
//!
//! Decoding reads CDR_LE and CDR_BE payloads, never panics on hostile bytes, and allocates at
//! most a small multiple of the payload's size: payloads over [`MAX_CDR_BYTES`] are refused,
//! and a sequence count is checked against the bytes left before anything is allocated.

mod cdr;
mod foxglove;
mod impls;
mod schema;
mod types;

pub use foxglove::*;
pub use schema::{ros2msg_schema, ros2msg_types};
pub use types::*;

use jam::{Error, Result};

/// Largest CDR payload [`Message::from_cdr`] reads: 64 MiB (a [`jam::Error::Limit`] beyond).
/// A `TrackedObjects` of 100 objects is about 100 kB, a `PredictedObjects` of 100 objects with
/// three 81-pose paths each about 1.5 MB.
pub const MAX_CDR_BYTES: u64 = 64 << 20;

/// `Ok` when a payload of `len` bytes of message `name` is within `limit` bytes.
fn check_size(len: usize, name: &str, limit: u64) -> Result<()> {
    if len as u64 <= limit {
        return Ok(());
    }
    Err(Error::Limit {
        name: "MAX_CDR_BYTES",
        what: "CDR payload length in bytes".into(),
        input: name.into(),
        value: len as u64,
        limit,
    })
}

/// A ROS 2 message type with its CDR wire form.
pub trait Message: Sized {
    /// The ROS 2 type name, `pkg/msg/Name`.
    const NAME: &'static str;

    /// The message as a CDR payload: the encapsulation header `00 01 00 00` (CDR_LE), then the
    /// fields, with no padding after the last.
    ///
    /// # Panics
    ///
    /// When a string or sequence holds more than `u32::MAX` bytes or elements, which CDR
    /// cannot state.
    fn to_cdr(&self) -> Vec<u8>;

    /// The message of a CDR payload (encapsulation header included), CDR_LE or CDR_BE.
    ///
    /// Bad bytes (truncated anywhere, a length or count past the bytes left, a string without
    /// its NUL or not UTF-8, a `bool` other than 0 or 1, another encapsulation) are a
    /// [`jam::Error::Format`] whose path is the type's [`Message::NAME`] and whose message
    /// names the field being read and its byte offset (from the payload's first byte); a
    /// payload over [`MAX_CDR_BYTES`] is a [`jam::Error::Limit`]. Bytes after the message are
    /// ignored: DDS pads payloads to a multiple of 4 bytes. Values are not judged: NaN and
    /// infinities come back bit for bit.
    fn from_cdr(bytes: &[u8]) -> Result<Self>;
}

/// The DDS topic of ROS 2 topic `topic` (`/a/b` → `rt/a/b`).
pub fn dds_topic(topic: &str) -> String {
    format!("rt/{}", topic.trim_start_matches('/'))
}

/// The DDS type name of ROS 2 type `pkg/msg/Name` (`pkg::msg::dds_::Name_`).
pub fn dds_type(name: &str) -> String {
    let mut parts: Vec<&str> = name.split('/').collect();
    let last = parts.pop().unwrap_or_default();
    let mut out = String::new();
    for p in parts {
        out.push_str(p);
        out.push_str("::");
    }
    out.push_str("dds_::");
    out.push_str(last);
    out.push('_');
    out
}
