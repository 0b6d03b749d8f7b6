//! ROS 2 messages and their CDR bytes.
//!
//! Every type of `TrackedObjects`, `PredictedObjects` and `nav_msgs/Odometry`, as plain Rust
//! structs ([`types`]), with their wire form: CDR (XCDR1, little endian) after the 4-byte
//! encapsulation header `00 01 00 00`, alignment counted from the end of that header, exactly
//! as ROS 2's DDS middlewares and rosbag2 write them.

mod types;

pub use types::*;

use jam::Result;

/// A ROS 2 message type with its CDR wire form.
pub trait Message: Sized {
    /// The ROS 2 type name, `pkg/msg/Name`.
    const NAME: &'static str;

    /// The message as a CDR payload: the encapsulation header, then the fields.
    fn to_cdr(&self) -> Vec<u8>;

    /// The message of a CDR payload (encapsulation header included); bad bytes (truncated,
    /// lengths past the buffer, a big-endian or unknown encapsulation) are an error naming what
    /// was being read.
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
