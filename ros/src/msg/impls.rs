//! The CDR form ([`Cdr`]) and [`Message`] of every type of [`super::types`] and
//! [`super::foxglove`]: each message's fields in their `.msg` order.

use jam::Result;

use super::cdr::{Cdr, Reader, Writer};
use super::foxglove::*;
use super::types::*;
use super::{MAX_CDR_BYTES, Message};

/// The `.msg` name of a field: the Rust name, or the one given (`type_` is `type`).
macro_rules! wire_name {
    ($field:ident) => {
        stringify!($field)
    };
    ($field:ident $wire:literal) => {
        $wire
    };
}

/// [`Cdr`] and [`Message`] for a message type: `Type = "pkg/msg/Name" { field: FieldType, ... }`
/// in `.msg` order (`field as "wire": FieldType` where the `.msg` name differs).
macro_rules! message {
    ($ty:ident = $name:literal { $($field:ident $(as $wire:literal)?: $fty:ty),* $(,)? }) => {
        impl Cdr for $ty {
            const MIN_SIZE: usize = 0 $(+ <$fty as Cdr>::MIN_SIZE)*;

            fn write(&self, w: &mut Writer) {
                $(Cdr::write(&self.$field, w);)*
            }

            fn read(r: &mut Reader<'_>) -> Result<Self> {
                Ok($ty {$(
                    $field: {
                        r.at(concat!($name, ".", wire_name!($field $($wire)?)));
                        <$fty as Cdr>::read(r)?
                    },
                )*})
            }
        }

        impl Message for $ty {
            const NAME: &'static str = $name;

            fn to_cdr(&self) -> Vec<u8> {
                let mut w = Writer::new();
                Cdr::write(self, &mut w);
                w.finish()
            }

            fn from_cdr(bytes: &[u8]) -> Result<Self> {
                super::check_size(bytes.len(), $name, MAX_CDR_BYTES)?;
                let mut r = Reader::new(bytes, $name)?;
                <$ty as Cdr>::read(&mut r)
            }
        }
    };
}

message!(Time = "builtin_interfaces/msg/Time" { sec: i32, nanosec: u32 });
message!(Duration = "builtin_interfaces/msg/Duration" { sec: i32, nanosec: u32 });
message!(Header = "std_msgs/msg/Header" { stamp: Time, frame_id: String });
message!(Uuid = "unique_identifier_msgs/msg/UUID" { uuid: [u8; 16] });
message!(Point = "geometry_msgs/msg/Point" { x: f64, y: f64, z: f64 });
message!(Point32 = "geometry_msgs/msg/Point32" { x: f32, y: f32, z: f32 });
message!(Vector3 = "geometry_msgs/msg/Vector3" { x: f64, y: f64, z: f64 });
message!(Quaternion = "geometry_msgs/msg/Quaternion" { x: f64, y: f64, z: f64, w: f64 });
message!(Pose = "geometry_msgs/msg/Pose" { position: Point, orientation: Quaternion });
message!(PoseWithCovariance = "geometry_msgs/msg/PoseWithCovariance" {
    pose: Pose,
    covariance: [f64; 36],
});
message!(Twist = "geometry_msgs/msg/Twist" { linear: Vector3, angular: Vector3 });
message!(TwistWithCovariance = "geometry_msgs/msg/TwistWithCovariance" {
    twist: Twist,
    covariance: [f64; 36],
});
message!(Accel = "geometry_msgs/msg/Accel" { linear: Vector3, angular: Vector3 });
message!(AccelWithCovariance = "geometry_msgs/msg/AccelWithCovariance" {
    accel: Accel,
    covariance: [f64; 36],
});
message!(Polygon = "geometry_msgs/msg/Polygon" { points: Vec<Point32> });
message!(Odometry = "nav_msgs/msg/Odometry" {
    header: Header,
    child_frame_id: String,
    pose: PoseWithCovariance,
    twist: TwistWithCovariance,
});
message!(ObjectClassification = "autoware_perception_msgs/msg/ObjectClassification" {
    label: u8,
    probability: f32,
});
message!(Shape = "autoware_perception_msgs/msg/Shape" {
    type_ as "type": u8,
    footprint: Polygon,
    dimensions: Vector3,
});
message!(TrackedObjectKinematics = "autoware_perception_msgs/msg/TrackedObjectKinematics" {
    pose_with_covariance: PoseWithCovariance,
    twist_with_covariance: TwistWithCovariance,
    acceleration_with_covariance: AccelWithCovariance,
    orientation_availability: u8,
    is_stationary: bool,
});
message!(TrackedObject = "autoware_perception_msgs/msg/TrackedObject" {
    object_id: Uuid,
    existence_probability: f32,
    classification: Vec<ObjectClassification>,
    kinematics: TrackedObjectKinematics,
    shape: Shape,
});
message!(TrackedObjects = "autoware_perception_msgs/msg/TrackedObjects" {
    header: Header,
    objects: Vec<TrackedObject>,
});
message!(PredictedPath = "autoware_perception_msgs/msg/PredictedPath" {
    path: Vec<Pose>,
    time_step: Duration,
    confidence: f32,
});
message!(PredictedObjectKinematics = "autoware_perception_msgs/msg/PredictedObjectKinematics" {
    initial_pose_with_covariance: PoseWithCovariance,
    initial_twist_with_covariance: TwistWithCovariance,
    initial_acceleration_with_covariance: AccelWithCovariance,
    predicted_paths: Vec<PredictedPath>,
});
message!(PredictedObject = "autoware_perception_msgs/msg/PredictedObject" {
    object_id: Uuid,
    existence_probability: f32,
    classification: Vec<ObjectClassification>,
    kinematics: PredictedObjectKinematics,
    shape: Shape,
});
message!(PredictedObjects = "autoware_perception_msgs/msg/PredictedObjects" {
    header: Header,
    objects: Vec<PredictedObject>,
});
message!(SceneUpdate = "foxglove_msgs/msg/SceneUpdate" {
    deletions: Vec<SceneEntityDeletion>,
    entities: Vec<SceneEntity>,
});
message!(SceneEntityDeletion = "foxglove_msgs/msg/SceneEntityDeletion" {
    timestamp: Time,
    type_ as "type": u8,
    id: String,
});
message!(SceneEntity = "foxglove_msgs/msg/SceneEntity" {
    timestamp: Time,
    frame_id: String,
    id: String,
    lifetime: Duration,
    frame_locked: bool,
    metadata: Vec<KeyValuePair>,
    arrows: Vec<ArrowPrimitive>,
    cubes: Vec<CubePrimitive>,
    spheres: Vec<SpherePrimitive>,
    cylinders: Vec<CylinderPrimitive>,
    lines: Vec<LinePrimitive>,
    triangles: Vec<TriangleListPrimitive>,
    texts: Vec<TextPrimitive>,
    models: Vec<ModelPrimitive>,
});
message!(KeyValuePair = "foxglove_msgs/msg/KeyValuePair" { key: String, value: String });
message!(Color = "foxglove_msgs/msg/Color" { r: f64, g: f64, b: f64, a: f64 });
message!(ArrowPrimitive = "foxglove_msgs/msg/ArrowPrimitive" {
    pose: Pose,
    shaft_length: f64,
    shaft_diameter: f64,
    head_length: f64,
    head_diameter: f64,
    color: Color,
});
message!(CubePrimitive = "foxglove_msgs/msg/CubePrimitive" {
    pose: Pose,
    size: Vector3,
    color: Color,
});
message!(SpherePrimitive = "foxglove_msgs/msg/SpherePrimitive" {
    pose: Pose,
    size: Vector3,
    color: Color,
});
message!(CylinderPrimitive = "foxglove_msgs/msg/CylinderPrimitive" {
    pose: Pose,
    size: Vector3,
    bottom_scale: f64,
    top_scale: f64,
    color: Color,
});
message!(LinePrimitive = "foxglove_msgs/msg/LinePrimitive" {
    type_ as "type": u8,
    pose: Pose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Point>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
});
message!(TriangleListPrimitive = "foxglove_msgs/msg/TriangleListPrimitive" {
    pose: Pose,
    points: Vec<Point>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
});
message!(TextPrimitive = "foxglove_msgs/msg/TextPrimitive" {
    pose: Pose,
    billboard: bool,
    font_size: f64,
    scale_invariant: bool,
    color: Color,
    text: String,
});
message!(ModelPrimitive = "foxglove_msgs/msg/ModelPrimitive" {
    pose: Pose,
    scale: Vector3,
    color: Color,
    override_color: bool,
    url: String,
    media_type: String,
    data: Vec<u8>,
});
