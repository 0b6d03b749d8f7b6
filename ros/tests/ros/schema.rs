//! The rosbag2 MCAP schema text of every embedded message type, against rosbags' generator.

use jam_ros::msg::{
    Message, Odometry, PredictedObjects, TrackedObjects, ros2msg_schema, ros2msg_types,
};

use crate::oracle;

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn schemas_are_the_rosbags_rosbag2_writers() {
    let names: Vec<&str> = ros2msg_types().collect();
    let out = oracle::run_text("schema.py", &names, b"");
    let expected: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(&out).expect("schema.py prints JSON");
    assert_eq!(expected.len(), names.len());
    for name in names {
        let ours = ros2msg_schema(name).unwrap_or_else(|| panic!("no schema for {name}"));
        let theirs = expected[name].as_str().expect("a string");
        assert_eq!(ours, theirs, "{name}");
    }
}

#[test]
fn schemas_of_the_roots() {
    for name in [TrackedObjects::NAME, PredictedObjects::NAME, Odometry::NAME] {
        let text = ros2msg_schema(name).unwrap_or_else(|| panic!("no schema for {name}"));
        assert!(
            text.starts_with("std_msgs/Header header\n"),
            "{name}: {text}"
        );
        let rule = format!("{}\nMSG: std_msgs/Header\n", "=".repeat(80));
        assert!(text.contains(&rule), "{name}");
        assert!(!text.contains('#'), "{name}: comments are dropped");
    }
    // Every type the three roots use, once each.
    let tracked = ros2msg_schema(TrackedObjects::NAME).unwrap_or_default();
    assert_eq!(tracked.matches("\nMSG: ").count(), 18);
    assert_eq!(tracked.matches("MSG: geometry_msgs/Vector3\n").count(), 1);
    assert!(ros2msg_schema("autoware_perception_msgs/msg/Nothing").is_none());
    assert!(ros2msg_schema("TrackedObjects").is_none());
}
