//! The rosbag2 MCAP schema text (`ros2msg`) of a message type, from the `.msg` files under
//! `ros/msg/`, embedded, and the `foxglove_msgs` definitions of [`super::foxglove`].

use super::foxglove::FOXGLOVE_DEFINITIONS;

/// The embedded `.msg` text of `pkg/msg/Name`.
macro_rules! msg_files {
    ($($pkg:literal: [$($name:literal),* $(,)?]),* $(,)?) => {
        &[$($((
            concat!($pkg, "/msg/", $name),
            include_str!(concat!("../../msg/", $pkg, "/msg/", $name, ".msg")),
        ),)*)*]
    };
}

/// Every embedded `.msg` file: (`pkg/msg/Name`, its verbatim text).
const MSG_FILES: &[(&str, &str)] = msg_files!(
    "autoware_map_msgs": ["LaneletMapBin"],
    "autoware_perception_msgs": [
        "DetectedObject",
        "DetectedObjectKinematics",
        "DetectedObjects",
        "ObjectClassification",
        "PredictedObject",
        "PredictedObjectKinematics",
        "PredictedObjects",
        "PredictedPath",
        "Shape",
        "TrackedObject",
        "TrackedObjectKinematics",
        "TrackedObjects",
    ],
    "builtin_interfaces": ["Duration", "Time"],
    "geometry_msgs": [
        "Accel",
        "AccelWithCovariance",
        "Point",
        "Point32",
        "Polygon",
        "Pose",
        "PoseWithCovariance",
        "Quaternion",
        "Twist",
        "TwistWithCovariance",
        "Vector3",
    ],
    "nav_msgs": ["Odometry"],
    "std_msgs": ["Header"],
    "unique_identifier_msgs": ["UUID"],
);

/// The primitive types of the `.msg` language (ROS 2), kept as they are.
const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
];

/// The integer primitives: their constants' values are written as numbers.
const INTEGERS: &[&str] = &[
    "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
];

/// Every type name ([`crate::msg::Message::NAME`] form, `pkg/msg/Name`) that
/// [`ros2msg_schema`] knows: the types of `ros/msg/`, then the `foxglove_msgs` ones.
pub fn ros2msg_types() -> impl Iterator<Item = &'static str> {
    MSG_FILES
        .iter()
        .chain(FOXGLOVE_DEFINITIONS)
        .map(|(name, _)| *name)
}

/// The rosbag2 MCAP schema (encoding `ros2msg`) of message type `name` (`pkg/msg/Name`, as
/// [`crate::msg::Message::NAME`]); `None` for a type whose `.msg` file (or one of its
/// dependencies') is not among the embedded ones ([`ros2msg_types`]). The `foxglove_msgs`
/// types' definitions are written here already in the canonical form, field for field as
/// foxglove_msgs' `.msg` files (MIT).
///
/// The text is the root type's definition, then for each type it uses, directly or not, a
/// line of 80 `=`, a line `MSG: pkg/Name` and that type's definition. Each definition is the
/// canonical form that `rosbags` (0.11) writes in its rosbag2 writer
/// (`Typestore.generate_msgdef(name, ros_version=2)`), which is what the tests compare with:
/// the `.msg` file without comments and blank lines, constants first as `type NAME=value`,
/// then the fields as `type name`, every message type written `pkg/Name`, default values
/// dropped, each definition ending in a newline; the dependencies come in depth-first
/// pre-order of first use. `ros2 bag record` (rosbag2's `message_definition_cache`) instead
/// copies each `.msg` file verbatim, comments included, and orders each type's dependencies
/// alphabetically; readers (rosbag2, rosbags, Foxglove, the `mcap` libraries) parse both.
pub fn ros2msg_schema(name: &str) -> Option<String> {
    let mut deps: Vec<(String, String)> = Vec::new();
    let mut out = definition(name, &mut deps)?;
    for (dep, text) in deps {
        out.push_str(&"=".repeat(80));
        out.push_str("\nMSG: ");
        out.push_str(&dep);
        out.push('\n');
        out.push_str(&text);
    }
    Some(out)
}

/// The embedded `.msg` text of `name` (`pkg/msg/Name`).
fn msg_file(name: &str) -> Option<&'static str> {
    MSG_FILES
        .iter()
        .chain(FOXGLOVE_DEFINITIONS)
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The canonical definition of `name` (`pkg/msg/Name`), adding each message type it uses and
/// not yet in `deps` (as `pkg/Name` with its definition) to `deps`, depth first, pre-order.
fn definition(name: &str, deps: &mut Vec<(String, String)>) -> Option<String> {
    let text = msg_file(name)?;
    let package = name.split('/').next()?;
    let mut constants = String::new();
    let mut fields = String::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or_default().trim();
        let Some((ty, rest)) = line.split_once(char::is_whitespace) else {
            continue;
        };
        let rest = rest.trim();
        let name_end = rest
            .find(|c: char| c.is_whitespace() || c == '=')
            .unwrap_or(rest.len());
        let (field, after) = rest.split_at(name_end);
        if let Some(value) = after.trim_start().strip_prefix('=') {
            let value = value.trim();
            let value = match INTEGERS.contains(&ty) {
                true => value.parse::<i128>().ok()?.to_string(),
                false => value.to_owned(),
            };
            constants.push_str(&format!("{ty} {field}={value}\n"));
            continue;
        }
        let (base, array) = match ty.find('[') {
            Some(i) => ty.split_at(i),
            None => (ty, ""),
        };
        let base = if PRIMITIVES.contains(&base) || base.starts_with("string<=") {
            base.to_owned()
        } else {
            let (pkg, short) = match base.split_once('/') {
                Some((pkg, short)) => (pkg, short.trim_start_matches("msg/")),
                None if base == "Header" => ("std_msgs", base),
                None => (package, base),
            };
            let dep = format!("{pkg}/{short}");
            if !deps.iter().any(|(d, _)| *d == dep) {
                deps.push((dep, String::new()));
                let i = deps.len() - 1;
                deps[i].1 = definition(&format!("{pkg}/msg/{short}"), deps)?;
            }
            format!("{pkg}/{short}")
        };
        fields.push_str(&format!("{base}{array} {field}\n"));
    }
    Some(constants + &fields)
}
