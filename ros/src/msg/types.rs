//! The message types, field for field as their `.msg` files (under `ros/msg/`) define them.
//!
//! Field names are the `.msg` names (`type` is `type_`); `uint8` is `u8`, `float32` `f32`,
//! `float64` `f64`, `int32` `i32`, `uint32` `u32`, `string` `String`, `T[]` `Vec<T>` and
//! `T[N]` `[T; N]`. Constants are associated constants of their type.

/// `builtin_interfaces/msg/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

/// `builtin_interfaces/msg/Duration`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Duration {
    pub sec: i32,
    pub nanosec: u32,
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// `unique_identifier_msgs/msg/UUID`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Uuid {
    pub uuid: [u8; 16],
}

/// `geometry_msgs/msg/Point`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Point32`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point32 {
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion` (its `.msg` defaults `w` to 1; `Default` here is the
/// identity too).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub position: Point,
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseWithCovariance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseWithCovariance {
    pub pose: Pose,
    pub covariance: [f64; 36],
}

/// `geometry_msgs/msg/Twist`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    pub linear: Vector3,
    pub angular: Vector3,
}

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwistWithCovariance {
    pub twist: Twist,
    pub covariance: [f64; 36],
}

/// `geometry_msgs/msg/Accel`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Accel {
    pub linear: Vector3,
    pub angular: Vector3,
}

/// `geometry_msgs/msg/AccelWithCovariance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelWithCovariance {
    pub accel: Accel,
    pub covariance: [f64; 36],
}

macro_rules! default_with_covariance {
    ($($ty:ident { $field:ident }),*) => {$(
        impl Default for $ty {
            fn default() -> Self {
                $ty {
                    $field: Default::default(),
                    covariance: [0.0; 36],
                }
            }
        }
    )*};
}
default_with_covariance!(
    PoseWithCovariance { pose },
    TwistWithCovariance { twist },
    AccelWithCovariance { accel }
);

/// `geometry_msgs/msg/Polygon`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Polygon {
    pub points: Vec<Point32>,
}

/// `nav_msgs/msg/Odometry`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Odometry {
    pub header: Header,
    pub child_frame_id: String,
    pub pose: PoseWithCovariance,
    pub twist: TwistWithCovariance,
}

/// `autoware_perception_msgs/msg/ObjectClassification`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObjectClassification {
    pub label: u8,
    pub probability: f32,
}

impl ObjectClassification {
    pub const UNKNOWN: u8 = 0;
    pub const CAR: u8 = 1;
    pub const TRUCK: u8 = 2;
    pub const BUS: u8 = 3;
    pub const TRAILER: u8 = 4;
    pub const MOTORCYCLE: u8 = 5;
    pub const BICYCLE: u8 = 6;
    pub const PEDESTRIAN: u8 = 7;
    pub const ANIMAL: u8 = 8;
    pub const HAZARD: u8 = 9;
    pub const OVER_DRIVABLE: u8 = 10;
    pub const UNDER_DRIVABLE: u8 = 11;
}

/// `autoware_perception_msgs/msg/Shape`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shape {
    pub type_: u8,
    pub footprint: Polygon,
    pub dimensions: Vector3,
}

impl Shape {
    pub const BOUNDING_BOX: u8 = 0;
    pub const CYLINDER: u8 = 1;
    pub const POLYGON: u8 = 2;
}

/// `autoware_perception_msgs/msg/TrackedObjectKinematics`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackedObjectKinematics {
    pub pose_with_covariance: PoseWithCovariance,
    pub twist_with_covariance: TwistWithCovariance,
    pub acceleration_with_covariance: AccelWithCovariance,
    pub orientation_availability: u8,
    pub is_stationary: bool,
}

impl TrackedObjectKinematics {
    pub const UNAVAILABLE: u8 = 0;
    pub const SIGN_UNKNOWN: u8 = 1;
    pub const AVAILABLE: u8 = 2;
}

/// `autoware_perception_msgs/msg/TrackedObject`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackedObject {
    pub object_id: Uuid,
    pub existence_probability: f32,
    pub classification: Vec<ObjectClassification>,
    pub kinematics: TrackedObjectKinematics,
    pub shape: Shape,
}

/// `autoware_perception_msgs/msg/TrackedObjects`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackedObjects {
    pub header: Header,
    pub objects: Vec<TrackedObject>,
}

/// `autoware_perception_msgs/msg/PredictedPath`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PredictedPath {
    pub path: Vec<Pose>,
    pub time_step: Duration,
    pub confidence: f32,
}

/// `autoware_perception_msgs/msg/PredictedObjectKinematics`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PredictedObjectKinematics {
    pub initial_pose_with_covariance: PoseWithCovariance,
    pub initial_twist_with_covariance: TwistWithCovariance,
    pub initial_acceleration_with_covariance: AccelWithCovariance,
    pub predicted_paths: Vec<PredictedPath>,
}

/// `autoware_perception_msgs/msg/PredictedObject`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PredictedObject {
    pub object_id: Uuid,
    pub existence_probability: f32,
    pub classification: Vec<ObjectClassification>,
    pub kinematics: PredictedObjectKinematics,
    pub shape: Shape,
}

/// `autoware_perception_msgs/msg/PredictedObjects`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PredictedObjects {
    pub header: Header,
    pub objects: Vec<PredictedObject>,
}
