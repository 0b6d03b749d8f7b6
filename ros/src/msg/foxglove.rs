//! The `foxglove_msgs` types of a 3D scene (`SceneUpdate` and what it holds), field for field
//! as foxglove_msgs (Foxglove's ROS 2 package of its schemas, MIT licence) defines them, with
//! their definitions for [`super::ros2msg_schema`] ([`FOXGLOVE_DEFINITIONS`]).
//!
//! Conventions as in [`super::types`]: the `.msg` field names (`type` is `type_`), `uint8`
//! `u8`, `uint32` `u32`, `float64` `f64`, `bool`, `string` `String`, `T[]` `Vec<T>`;
//! constants are associated constants. Times and poses are `builtin_interfaces` and
//! `geometry_msgs` types, as in foxglove_msgs.

use super::types::{Duration, Point, Pose, Time, Vector3};

/// The definitions of the `foxglove_msgs` types above, each as (`pkg/msg/Name`, text): the
/// field lists of foxglove_msgs' `.msg` files (MIT), field for field, written in the
/// normalised form [`super::ros2msg_schema`] emits (no comments, constants first as
/// `type NAME=value`, message types as `pkg/Name`).
pub(super) const FOXGLOVE_DEFINITIONS: &[(&str, &str)] = &[
    (
        "foxglove_msgs/msg/ArrowPrimitive",
        "geometry_msgs/Pose pose\n\
         float64 shaft_length\n\
         float64 shaft_diameter\n\
         float64 head_length\n\
         float64 head_diameter\n\
         foxglove_msgs/Color color\n",
    ),
    (
        "foxglove_msgs/msg/Color",
        "float64 r\nfloat64 g\nfloat64 b\nfloat64 a\n",
    ),
    (
        "foxglove_msgs/msg/CubePrimitive",
        "geometry_msgs/Pose pose\n\
         geometry_msgs/Vector3 size\n\
         foxglove_msgs/Color color\n",
    ),
    (
        "foxglove_msgs/msg/CylinderPrimitive",
        "geometry_msgs/Pose pose\n\
         geometry_msgs/Vector3 size\n\
         float64 bottom_scale\n\
         float64 top_scale\n\
         foxglove_msgs/Color color\n",
    ),
    (
        "foxglove_msgs/msg/KeyValuePair",
        "string key\nstring value\n",
    ),
    (
        "foxglove_msgs/msg/LinePrimitive",
        "uint8 LINE_STRIP=0\n\
         uint8 LINE_LOOP=1\n\
         uint8 LINE_LIST=2\n\
         uint8 type\n\
         geometry_msgs/Pose pose\n\
         float64 thickness\n\
         bool scale_invariant\n\
         geometry_msgs/Point[] points\n\
         foxglove_msgs/Color color\n\
         foxglove_msgs/Color[] colors\n\
         uint32[] indices\n",
    ),
    (
        "foxglove_msgs/msg/ModelPrimitive",
        "geometry_msgs/Pose pose\n\
         geometry_msgs/Vector3 scale\n\
         foxglove_msgs/Color color\n\
         bool override_color\n\
         string url\n\
         string media_type\n\
         uint8[] data\n",
    ),
    (
        "foxglove_msgs/msg/SceneEntity",
        "builtin_interfaces/Time timestamp\n\
         string frame_id\n\
         string id\n\
         builtin_interfaces/Duration lifetime\n\
         bool frame_locked\n\
         foxglove_msgs/KeyValuePair[] metadata\n\
         foxglove_msgs/ArrowPrimitive[] arrows\n\
         foxglove_msgs/CubePrimitive[] cubes\n\
         foxglove_msgs/SpherePrimitive[] spheres\n\
         foxglove_msgs/CylinderPrimitive[] cylinders\n\
         foxglove_msgs/LinePrimitive[] lines\n\
         foxglove_msgs/TriangleListPrimitive[] triangles\n\
         foxglove_msgs/TextPrimitive[] texts\n\
         foxglove_msgs/ModelPrimitive[] models\n",
    ),
    (
        "foxglove_msgs/msg/SceneEntityDeletion",
        "uint8 MATCHING_ID=0\n\
         uint8 ALL=1\n\
         builtin_interfaces/Time timestamp\n\
         uint8 type\n\
         string id\n",
    ),
    (
        "foxglove_msgs/msg/SceneUpdate",
        "foxglove_msgs/SceneEntityDeletion[] deletions\n\
         foxglove_msgs/SceneEntity[] entities\n",
    ),
    (
        "foxglove_msgs/msg/SpherePrimitive",
        "geometry_msgs/Pose pose\n\
         geometry_msgs/Vector3 size\n\
         foxglove_msgs/Color color\n",
    ),
    (
        "foxglove_msgs/msg/TextPrimitive",
        "geometry_msgs/Pose pose\n\
         bool billboard\n\
         float64 font_size\n\
         bool scale_invariant\n\
         foxglove_msgs/Color color\n\
         string text\n",
    ),
    (
        "foxglove_msgs/msg/TriangleListPrimitive",
        "geometry_msgs/Pose pose\n\
         geometry_msgs/Point[] points\n\
         foxglove_msgs/Color color\n\
         foxglove_msgs/Color[] colors\n\
         uint32[] indices\n",
    ),
];

/// `foxglove_msgs/msg/SceneUpdate`: entities deleted, then entities added or replaced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneUpdate {
    pub deletions: Vec<SceneEntityDeletion>,
    pub entities: Vec<SceneEntity>,
}

/// `foxglove_msgs/msg/SceneEntityDeletion`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneEntityDeletion {
    pub timestamp: Time,
    pub type_: u8,
    pub id: String,
}

impl SceneEntityDeletion {
    /// Deletes the entity of id `id` (older than `timestamp`).
    pub const MATCHING_ID: u8 = 0;
    /// Deletes every entity (older than `timestamp`).
    pub const ALL: u8 = 1;
}

/// `foxglove_msgs/msg/SceneEntity`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneEntity {
    pub timestamp: Time,
    pub frame_id: String,
    pub id: String,
    pub lifetime: Duration,
    pub frame_locked: bool,
    pub metadata: Vec<KeyValuePair>,
    pub arrows: Vec<ArrowPrimitive>,
    pub cubes: Vec<CubePrimitive>,
    pub spheres: Vec<SpherePrimitive>,
    pub cylinders: Vec<CylinderPrimitive>,
    pub lines: Vec<LinePrimitive>,
    pub triangles: Vec<TriangleListPrimitive>,
    pub texts: Vec<TextPrimitive>,
    pub models: Vec<ModelPrimitive>,
}

/// `foxglove_msgs/msg/KeyValuePair`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct KeyValuePair {
    pub key: String,
    pub value: String,
}

/// `foxglove_msgs/msg/Color` (each part in 0..=1, `a` the opacity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

/// `foxglove_msgs/msg/ArrowPrimitive`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArrowPrimitive {
    pub pose: Pose,
    pub shaft_length: f64,
    pub shaft_diameter: f64,
    pub head_length: f64,
    pub head_diameter: f64,
    pub color: Color,
}

/// `foxglove_msgs/msg/CubePrimitive`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CubePrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

/// `foxglove_msgs/msg/SpherePrimitive`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpherePrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

/// `foxglove_msgs/msg/CylinderPrimitive`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CylinderPrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub bottom_scale: f64,
    pub top_scale: f64,
    pub color: Color,
}

/// `foxglove_msgs/msg/LinePrimitive`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinePrimitive {
    pub type_: u8,
    pub pose: Pose,
    pub thickness: f64,
    pub scale_invariant: bool,
    pub points: Vec<Point>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

impl LinePrimitive {
    /// Each point joined to the next.
    pub const LINE_STRIP: u8 = 0;
    /// A strip, the last point joined to the first.
    pub const LINE_LOOP: u8 = 1;
    /// Each pair of points a segment.
    pub const LINE_LIST: u8 = 2;
}

/// `foxglove_msgs/msg/TriangleListPrimitive`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleListPrimitive {
    pub pose: Pose,
    pub points: Vec<Point>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

/// `foxglove_msgs/msg/TextPrimitive`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextPrimitive {
    pub pose: Pose,
    pub billboard: bool,
    pub font_size: f64,
    pub scale_invariant: bool,
    pub color: Color,
    pub text: String,
}

/// `foxglove_msgs/msg/ModelPrimitive`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelPrimitive {
    pub pose: Pose,
    pub scale: Vector3,
    pub color: Color,
    pub override_color: bool,
    pub url: String,
    pub media_type: String,
    pub data: Vec<u8>,
}
