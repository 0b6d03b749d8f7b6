//! The rosbag2 MCAP schema text of every embedded message type, against rosbags' generator
//! (for the `foxglove_msgs` types, whose definitions jam-ros holds as text, rosbags parses our
//! text and writes it again: the same text back is our canonical form and dependency order).

use jam_ros::msg::{
    Message, Odometry, PredictedObjects, SceneUpdate, TrackedObjects, ros2msg_schema, ros2msg_types,
};

use crate::oracle;

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn schemas_are_the_rosbags_rosbag2_writers() {
    let names: Vec<&str> = ros2msg_types().collect();
    let foxglove: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .filter(|n| n.starts_with("foxglove_msgs/"))
        .map(|n| (n.to_string(), ros2msg_schema(n).expect("a schema").into()))
        .collect();
    assert_eq!(foxglove.len(), 13, "the foxglove_msgs types of a scene");
    let stdin = serde_json::to_vec(&foxglove).expect("JSON");
    let out = oracle::run_text("schema.py", &names, &stdin);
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
    // A scene update: itself, then its types in depth-first pre-order of first use.
    let scene = ros2msg_schema(SceneUpdate::NAME).unwrap_or_default();
    let deps: Vec<&str> = scene
        .lines()
        .filter_map(|l| l.strip_prefix("MSG: "))
        .collect();
    assert_eq!(
        deps,
        [
            "foxglove_msgs/SceneEntityDeletion",
            "builtin_interfaces/Time",
            "foxglove_msgs/SceneEntity",
            "builtin_interfaces/Duration",
            "foxglove_msgs/KeyValuePair",
            "foxglove_msgs/ArrowPrimitive",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "foxglove_msgs/Color",
            "foxglove_msgs/CubePrimitive",
            "geometry_msgs/Vector3",
            "foxglove_msgs/SpherePrimitive",
            "foxglove_msgs/CylinderPrimitive",
            "foxglove_msgs/LinePrimitive",
            "foxglove_msgs/TriangleListPrimitive",
            "foxglove_msgs/TextPrimitive",
            "foxglove_msgs/ModelPrimitive",
        ]
    );
    assert!(scene.starts_with(
        "foxglove_msgs/SceneEntityDeletion[] deletions\nfoxglove_msgs/SceneEntity[] entities\n"
    ));
    assert!(ros2msg_schema("autoware_perception_msgs/msg/Nothing").is_none());
    assert!(ros2msg_schema("TrackedObjects").is_none());
}
