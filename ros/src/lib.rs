//! `jam-ros`: jam as a ROS 2 prediction stage for Autoware, with no ROS installation.
//!
//! - [`msg`]: the messages (`autoware_perception_msgs` `TrackedObjects` and
//!   `PredictedObjects`, `nav_msgs/Odometry` and what they contain) and their CDR bytes;
//! - [`node`]: the prediction stage itself, independent of the transport: tracked objects and
//!   ego odometry in, predicted objects out, through a [`jam::session::Session`];
//! - [`dds`]: the live node on DDS (RTPS), Autoware's topics and QoS;
//! - [`bag`]: rosbag2 MCAP files, read and replayed through the same node, written back with
//!   the predictions and a Foxglove scene (`foxglove_msgs/msg/SceneUpdate`).

pub mod bag;
pub mod dds;
pub mod msg;
pub mod node;
