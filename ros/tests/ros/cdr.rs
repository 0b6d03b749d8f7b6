//! The messages' CDR bytes: byte for byte against rosbags' serializer (both byte orders),
//! hand-derived bytes, hostile payloads, and random round trips. The `foxglove_msgs` types are
//! registered with rosbags from our own schema text (`ros2msg_schema`), which rosbags parses.

use std::fmt::Debug;

use jam::Error;
use jam_ros::msg::*;
use proptest::prelude::*;
use serde_json::{Value, json};

use crate::oracle;

/// A value as the JSON the oracle builds its message from (field names as in the `.msg`).
trait Json {
    fn json(&self) -> Value;
}

impl Json for f64 {
    fn json(&self) -> Value {
        json!(self)
    }
}

impl Json for f32 {
    fn json(&self) -> Value {
        // Exact: every f32 is an f64, and serde_json writes f64 so that it reads back the same.
        json!(f64::from(*self))
    }
}

impl<T: Json> Json for Vec<T> {
    fn json(&self) -> Value {
        Value::Array(self.iter().map(Json::json).collect())
    }
}

impl<T: Json, const N: usize> Json for [T; N] {
    fn json(&self) -> Value {
        Value::Array(self.iter().map(Json::json).collect())
    }
}

macro_rules! json_plain {
    ($($ty:ty),*) => {$(
        impl Json for $ty {
            fn json(&self) -> Value {
                json!(self)
            }
        }
    )*};
}
json_plain!(u8, i32, u32, bool, String);

macro_rules! json_struct {
    ($($ty:ident { $($field:ident $(as $wire:literal)?),* }),* $(,)?) => {$(
        impl Json for $ty {
            fn json(&self) -> Value {
                let mut m = serde_json::Map::new();
                $(m.insert(json_name!($field $($wire)?).to_string(), self.$field.json());)*
                Value::Object(m)
            }
        }
    )*};
}

macro_rules! json_name {
    ($field:ident) => {
        stringify!($field)
    };
    ($field:ident $wire:literal) => {
        $wire
    };
}

json_struct!(
    Time { sec, nanosec },
    Duration { sec, nanosec },
    Header { stamp, frame_id },
    Uuid { uuid },
    Point { x, y, z },
    Point32 { x, y, z },
    Vector3 { x, y, z },
    Quaternion { x, y, z, w },
    Pose { position, orientation },
    PoseWithCovariance { pose, covariance },
    Twist { linear, angular },
    TwistWithCovariance { twist, covariance },
    Accel { linear, angular },
    AccelWithCovariance { accel, covariance },
    Polygon { points },
    Odometry { header, child_frame_id, pose, twist },
    ObjectClassification { label, probability },
    Shape { type_ as "type", footprint, dimensions },
    TrackedObjectKinematics {
        pose_with_covariance,
        twist_with_covariance,
        acceleration_with_covariance,
        orientation_availability,
        is_stationary
    },
    TrackedObject { object_id, existence_probability, classification, kinematics, shape },
    TrackedObjects { header, objects },
    PredictedPath { path, time_step, confidence },
    PredictedObjectKinematics {
        initial_pose_with_covariance,
        initial_twist_with_covariance,
        initial_acceleration_with_covariance,
        predicted_paths
    },
    PredictedObject { object_id, existence_probability, classification, kinematics, shape },
    PredictedObjects { header, objects },
    SceneUpdate { deletions, entities },
    SceneEntityDeletion { timestamp, type_ as "type", id },
    SceneEntity {
        timestamp,
        frame_id,
        id,
        lifetime,
        frame_locked,
        metadata,
        arrows,
        cubes,
        spheres,
        cylinders,
        lines,
        triangles,
        texts,
        models
    },
    KeyValuePair { key, value },
    Color { r, g, b, a },
    ArrowPrimitive { pose, shaft_length, shaft_diameter, head_length, head_diameter, color },
    CubePrimitive { pose, size, color },
    SpherePrimitive { pose, size, color },
    CylinderPrimitive { pose, size, bottom_scale, top_scale, color },
    LinePrimitive {
        type_ as "type",
        pose,
        thickness,
        scale_invariant,
        points,
        color,
        colors,
        indices
    },
    TriangleListPrimitive { pose, points, color, colors, indices },
    TextPrimitive { pose, billboard, font_size, scale_invariant, color, text },
    ModelPrimitive { pose, scale, color, override_color, url, media_type, data },
);

/// Frame ids of every length 0..8 (every string padding) and non-ASCII ones.
const FRAMES: [&str; 11] = [
    "", "m", "ma", "map", "base", "lidar", "camera", "velodyn", "base_lnk", "地図", "é",
];

/// Deterministic, varied values: distinct non-round floats of both signs.
struct Values(u64);

impl Values {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 11
    }
    fn f64(&mut self) -> f64 {
        (self.next() as f64 / (1u64 << 53) as f64 - 0.5) * 2000.0
    }
    fn f32(&mut self) -> f32 {
        self.f64() as f32
    }
    fn unit(&mut self) -> f32 {
        (self.next() % 1000) as f32 / 1000.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn time(&mut self) -> Time {
        Time {
            sec: self.next() as i32,
            nanosec: (self.next() % 1_000_000_000) as u32,
        }
    }
    fn header(&mut self, frame: &str) -> Header {
        Header {
            stamp: self.time(),
            frame_id: frame.into(),
        }
    }
    fn point(&mut self) -> Point {
        Point {
            x: self.f64(),
            y: self.f64(),
            z: self.f64(),
        }
    }
    fn vector(&mut self) -> Vector3 {
        Vector3 {
            x: self.f64(),
            y: self.f64(),
            z: self.f64(),
        }
    }
    fn quaternion(&mut self) -> Quaternion {
        Quaternion {
            x: self.f64(),
            y: self.f64(),
            z: self.f64(),
            w: self.f64(),
        }
    }
    fn pose(&mut self) -> Pose {
        Pose {
            position: self.point(),
            orientation: self.quaternion(),
        }
    }
    /// Distinct entries: `base + 0.5 i`.
    fn covariance(&mut self) -> [f64; 36] {
        let base = self.f64();
        std::array::from_fn(|i| base + 0.5 * i as f64)
    }
    fn pose_cov(&mut self) -> PoseWithCovariance {
        PoseWithCovariance {
            pose: self.pose(),
            covariance: self.covariance(),
        }
    }
    fn twist_cov(&mut self) -> TwistWithCovariance {
        TwistWithCovariance {
            twist: Twist {
                linear: self.vector(),
                angular: self.vector(),
            },
            covariance: self.covariance(),
        }
    }
    fn accel_cov(&mut self) -> AccelWithCovariance {
        AccelWithCovariance {
            accel: Accel {
                linear: self.vector(),
                angular: self.vector(),
            },
            covariance: self.covariance(),
        }
    }
    fn uuid(&mut self) -> Uuid {
        Uuid {
            uuid: std::array::from_fn(|_| self.next() as u8),
        }
    }
    fn classes(&mut self, n: usize) -> Vec<ObjectClassification> {
        (0..n)
            .map(|_| ObjectClassification {
                label: self.below(12) as u8,
                probability: self.unit(),
            })
            .collect()
    }
    fn polygon(&mut self, n: usize) -> Polygon {
        Polygon {
            points: (0..n)
                .map(|_| Point32 {
                    x: self.f32(),
                    y: self.f32(),
                    z: self.f32(),
                })
                .collect(),
        }
    }
    fn shape(&mut self, points: usize) -> Shape {
        Shape {
            type_: (points % 3) as u8,
            footprint: self.polygon(points),
            dimensions: self.vector(),
        }
    }
    fn tracked_kinematics(&mut self) -> TrackedObjectKinematics {
        TrackedObjectKinematics {
            pose_with_covariance: self.pose_cov(),
            twist_with_covariance: self.twist_cov(),
            acceleration_with_covariance: self.accel_cov(),
            orientation_availability: self.below(3) as u8,
            is_stationary: self.below(2) == 1,
        }
    }
    fn tracked(&mut self, i: usize) -> TrackedObject {
        TrackedObject {
            object_id: self.uuid(),
            existence_probability: self.unit(),
            classification: self.classes(1 + i % 3),
            kinematics: self.tracked_kinematics(),
            shape: self.shape(i % 5),
        }
    }
    fn path(&mut self, poses: usize) -> PredictedPath {
        PredictedPath {
            path: (0..poses).map(|_| self.pose()).collect(),
            time_step: Duration {
                sec: 0,
                nanosec: 100_000_000,
            },
            confidence: self.unit(),
        }
    }
    fn predicted_kinematics(&mut self, paths: usize) -> PredictedObjectKinematics {
        PredictedObjectKinematics {
            initial_pose_with_covariance: self.pose_cov(),
            initial_twist_with_covariance: self.twist_cov(),
            initial_acceleration_with_covariance: self.accel_cov(),
            predicted_paths: (0..paths).map(|_| self.path(81)).collect(),
        }
    }
    fn predicted(&mut self, i: usize) -> PredictedObject {
        PredictedObject {
            object_id: self.uuid(),
            existence_probability: self.unit(),
            classification: self.classes(1 + i % 3),
            kinematics: self.predicted_kinematics(i % 4),
            shape: self.shape((i + 2) % 5),
        }
    }
    fn color(&mut self) -> Color {
        Color {
            r: f64::from(self.unit()),
            g: f64::from(self.unit()),
            b: f64::from(self.unit()),
            a: f64::from(self.unit()),
        }
    }
    fn points(&mut self, n: usize) -> Vec<Point> {
        (0..n).map(|_| self.point()).collect()
    }
    fn colors(&mut self, n: usize) -> Vec<Color> {
        (0..n).map(|_| self.color()).collect()
    }
    fn indices(&mut self, n: usize) -> Vec<u32> {
        (0..n).map(|_| self.below(1 << 20) as u32).collect()
    }
    fn arrow(&mut self) -> ArrowPrimitive {
        ArrowPrimitive {
            pose: self.pose(),
            shaft_length: self.f64(),
            shaft_diameter: self.f64(),
            head_length: self.f64(),
            head_diameter: self.f64(),
            color: self.color(),
        }
    }
    fn cube(&mut self) -> CubePrimitive {
        CubePrimitive {
            pose: self.pose(),
            size: self.vector(),
            color: self.color(),
        }
    }
    fn sphere(&mut self) -> SpherePrimitive {
        SpherePrimitive {
            pose: self.pose(),
            size: self.vector(),
            color: self.color(),
        }
    }
    fn cylinder(&mut self) -> CylinderPrimitive {
        CylinderPrimitive {
            pose: self.pose(),
            size: self.vector(),
            bottom_scale: self.f64(),
            top_scale: self.f64(),
            color: self.color(),
        }
    }
    /// `n` points, and as many colours and indices when `n` is odd.
    fn line(&mut self, n: usize) -> LinePrimitive {
        let per_point = n % 2;
        LinePrimitive {
            type_: (n % 3) as u8,
            pose: self.pose(),
            thickness: self.f64(),
            scale_invariant: n.is_multiple_of(2),
            points: self.points(n),
            color: self.color(),
            colors: self.colors(n * per_point),
            indices: self.indices(n * per_point),
        }
    }
    fn triangles(&mut self, n: usize) -> TriangleListPrimitive {
        TriangleListPrimitive {
            pose: self.pose(),
            points: self.points(3 * n),
            color: self.color(),
            colors: self.colors(3 * n),
            indices: self.indices(n),
        }
    }
    fn text(&mut self, text: &str) -> TextPrimitive {
        TextPrimitive {
            pose: self.pose(),
            billboard: text.len() % 2 == 1,
            font_size: self.f64(),
            scale_invariant: text.len() % 3 == 1,
            color: self.color(),
            text: text.into(),
        }
    }
    /// A model of `n` bytes of data.
    fn model(&mut self, n: usize) -> ModelPrimitive {
        ModelPrimitive {
            pose: self.pose(),
            scale: self.vector(),
            color: self.color(),
            override_color: n % 2 == 1,
            url: if n == 0 {
                "package://a/b.glb".into()
            } else {
                String::new()
            },
            media_type: "model/gltf-binary".into(),
            data: (0..n).map(|_| self.below(256) as u8).collect(),
        }
    }
    fn key_value(&mut self, key: &str) -> KeyValuePair {
        KeyValuePair {
            key: key.into(),
            value: format!("{}", self.below(1000)),
        }
    }
    /// An entity with `n` primitives of the kind `kind` (0 arrows … 7 models; 8: one of each).
    fn entity(&mut self, kind: usize, n: usize) -> SceneEntity {
        let mut e = SceneEntity {
            timestamp: self.time(),
            frame_id: FRAMES[kind % FRAMES.len()].into(),
            id: format!("entity/{kind}/{n}"),
            lifetime: Duration {
                sec: self.below(10) as i32,
                nanosec: self.below(1_000_000_000) as u32,
            },
            frame_locked: kind % 2 == 1,
            metadata: (0..n % 3).map(|i| self.key_value(FRAMES[i])).collect(),
            ..SceneEntity::default()
        };
        for k in 0..8 {
            if kind != k && kind != 8 {
                continue;
            }
            let m = if kind == 8 { 1 } else { n };
            for i in 0..m {
                match k {
                    0 => e.arrows.push(self.arrow()),
                    1 => e.cubes.push(self.cube()),
                    2 => e.spheres.push(self.sphere()),
                    3 => e.cylinders.push(self.cylinder()),
                    4 => e.lines.push(self.line(i + 1)),
                    5 => e.triangles.push(self.triangles(i + 1)),
                    6 => e.texts.push(self.text(FRAMES[(i + 3) % FRAMES.len()])),
                    _ => e.models.push(self.model(i * 3)),
                }
            }
        }
        e
    }
    fn odometry(&mut self, frame: &str, child: &str) -> Odometry {
        Odometry {
            header: self.header(frame),
            child_frame_id: child.into(),
            pose: self.pose_cov(),
            twist: self.twist_cov(),
        }
    }
}

/// Whether a payload decodes to a case's value (the reason when not).
type Decodes = Box<dyn Fn(&[u8]) -> Result<(), String>>;

/// One value to check: its type, its JSON for the oracle, our bytes, and a check that a payload
/// decodes to it.
struct Case {
    name: &'static str,
    json: Value,
    /// The schema text rosbags registers the type from (`foxglove_msgs`, not in `ros/msg/`).
    msgdef: Option<String>,
    ours: Vec<u8>,
    decodes: Decodes,
}

fn case<T: Message + Json + PartialEq + Debug + 'static>(value: T) -> Case {
    Case {
        name: T::NAME,
        json: value.json(),
        msgdef: T::NAME
            .starts_with("foxglove_msgs/")
            .then(|| ros2msg_schema(T::NAME).expect("a schema")),
        ours: value.to_cdr(),
        decodes: Box::new(move |bytes| match T::from_cdr(bytes) {
            Ok(v) if v == value => Ok(()),
            Ok(v) => Err(format!("decodes to {v:?}, not {value:?}")),
            Err(e) => Err(format!("does not decode: {e}")),
        }),
    }
}

/// Several values of every message type, nested ones included.
fn cases() -> Vec<Case> {
    let mut v = Values(7);
    let mut out = vec![
        case(Time::default()),
        case(Time {
            sec: -1,
            nanosec: 999_999_999,
        }),
        case(Time {
            sec: i32::MIN,
            nanosec: u32::MAX,
        }),
        case(Duration {
            sec: i32::MAX,
            nanosec: 1,
        }),
        case(Duration::default()),
        case(Uuid::default()),
        case(v.uuid()),
        case(Uuid { uuid: [255; 16] }),
        case(v.point()),
        case(v.polygon(1).points[0]),
        case(v.vector()),
        case(Quaternion::default()),
        case(v.quaternion()),
        case(v.pose()),
        case(v.pose_cov()),
        case(v.twist_cov().twist),
        case(v.twist_cov()),
        case(v.accel_cov().accel),
        case(v.accel_cov()),
        case(ObjectClassification {
            label: ObjectClassification::PEDESTRIAN,
            probability: 0.75,
        }),
        case(v.tracked_kinematics()),
        case(TrackedObjectKinematics {
            is_stationary: true,
            orientation_availability: TrackedObjectKinematics::AVAILABLE,
            ..v.tracked_kinematics()
        }),
        case(TrackedObject::default()),
        case(TrackedObjects::default()),
        case(PredictedPath::default()),
        case(v.path(1)),
        case(v.path(81)),
        case(PredictedObjectKinematics::default()),
        case(PredictedObject::default()),
        case(PredictedObjects::default()),
        case(Odometry::default()),
    ];
    for frame in FRAMES {
        out.push(case(v.header(frame)));
    }
    for n in 0..5 {
        out.push(case(v.polygon(n)));
        out.push(case(v.shape(n)));
        out.push(case(v.predicted_kinematics(n % 4)));
    }
    for i in 0..4 {
        out.push(case(v.tracked(i)));
        out.push(case(v.predicted(i)));
    }
    for (i, frame) in FRAMES.iter().enumerate() {
        let n = [0, 1, 3, 2][i % 4];
        out.push(case(TrackedObjects {
            header: v.header(frame),
            objects: (0..n).map(|k| v.tracked(i + k)).collect(),
        }));
        out.push(case(PredictedObjects {
            header: v.header(frame),
            objects: (0..n).map(|k| v.predicted(i + k)).collect(),
        }));
        out.push(case(v.odometry(frame, FRAMES[(i + 3) % FRAMES.len()])));
    }
    // The foxglove_msgs types: each alone, entities of each primitive kind, updates of them.
    out.extend([
        case(SceneUpdate::default()),
        case(SceneEntity::default()),
        case(SceneEntityDeletion::default()),
        case(SceneEntityDeletion {
            timestamp: v.time(),
            type_: SceneEntityDeletion::ALL,
            id: "地図".into(),
        }),
        case(v.key_value("track_id")),
        case(v.color()),
        case(v.arrow()),
        case(v.cube()),
        case(v.sphere()),
        case(v.cylinder()),
        case(LinePrimitive::default()),
        case(TriangleListPrimitive::default()),
        case(TextPrimitive::default()),
        case(ModelPrimitive::default()),
    ]);
    for n in 0..4 {
        out.push(case(v.line(n)));
        out.push(case(v.triangles(n)));
        out.push(case(v.text(FRAMES[n + 4])));
        out.push(case(v.model(n * 5)));
    }
    for kind in 0..9 {
        for n in [1, 2] {
            out.push(case(v.entity(kind, n)));
        }
    }
    for n in 0..4 {
        let deletions = (0..n)
            .map(|i| SceneEntityDeletion {
                timestamp: v.time(),
                type_: (i % 2) as u8,
                id: FRAMES[i + n].into(),
            })
            .collect();
        let entities = (0..9).skip(n).step_by(n + 1).map(|k| v.entity(k, n + 1));
        out.push(case(SceneUpdate {
            deletions,
            entities: entities.collect(),
        }));
    }
    out
}

/// The oracle's bytes for `cases`, in one byte order.
fn rosbags_bytes(cases: &[Case], little_endian: bool) -> Vec<Vec<u8>> {
    let input: Vec<Value> = cases
        .iter()
        .map(|c| {
            let mut case = json!({"type": c.name, "value": c.json, "little_endian": little_endian});
            if let Some(text) = &c.msgdef {
                case["msgdef"] = json!(text);
            }
            case
        })
        .collect();
    let stdin = serde_json::to_vec(&input).expect("JSON");
    let out = oracle::run_text("cdr.py", &[], &stdin);
    let lines: Vec<Vec<u8>> = out.lines().map(unhex).collect();
    assert_eq!(lines.len(), cases.len(), "one line per case");
    lines
}

fn unhex(s: &str) -> Vec<u8> {
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).expect("hex"))
        .collect()
}

/// Where two byte strings first differ, for a readable failure.
fn first_difference(a: &[u8], b: &[u8]) -> String {
    let i = a.iter().zip(b).take_while(|(x, y)| x == y).count();
    format!(
        "lengths {} and {}, first difference at byte {i}: {:02x?} vs {:02x?}",
        a.len(),
        b.len(),
        &a[i.min(a.len())..(i + 8).min(a.len())],
        &b[i.min(b.len())..(i + 8).min(b.len())]
    )
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn bytes_are_rosbags_and_rosbags_bytes_decode() {
    let cases = cases();
    let le = rosbags_bytes(&cases, true);
    let be = rosbags_bytes(&cases, false);
    let mut failures = Vec::new();
    let mut types = std::collections::BTreeSet::new();
    for (i, c) in cases.iter().enumerate() {
        types.insert(c.name);
        if c.ours != le[i] {
            failures.push(format!(
                "case {i} {}: our bytes differ from rosbags': {}",
                c.name,
                first_difference(&c.ours, &le[i])
            ));
        }
        assert_eq!(&be[i][..4], &[0, 0, 0, 0], "rosbags' big-endian header");
        for (order, bytes) in [("little", &le[i]), ("big", &be[i])] {
            if let Err(e) = (c.decodes)(bytes) {
                failures.push(format!(
                    "case {i} {}: rosbags' {order}-endian bytes: {e}",
                    c.name
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Every type of `types.rs` and `foxglove.rs` was compared.
    assert_eq!(types.len(), 25 + 13, "{types:?}");
    // Multi-byte values differ between the orders: the big-endian path was exercised.
    let swapped = cases.iter().zip(&be).filter(|(c, b)| c.ours[4..] != b[4..]);
    assert!(swapped.count() > cases.len() / 2);
}

// ---- Without the oracle: bytes derived by hand from the CDR rules.

#[test]
fn header_bytes_by_hand() {
    let h = Header {
        stamp: Time { sec: 1, nanosec: 2 },
        frame_id: "ab".into(),
    };
    let bytes = h.to_cdr();
    assert_eq!(
        bytes,
        [
            0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, b'a', b'b', 0
        ]
    );
    let be = [
        0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, b'a', b'b', 0,
    ];
    assert_eq!(Header::from_cdr(&be).ok(), Some(h));
}

#[test]
fn alignment_counts_from_the_end_of_the_header() {
    // An empty path: the count (4 bytes), then time_step's int32 at offset 4 (no 8-alignment
    // for the absent poses), then the float32.
    let p = PredictedPath {
        path: vec![],
        time_step: Duration { sec: 3, nanosec: 4 },
        confidence: 1.0,
    };
    let mut expected = vec![0, 1, 0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 4, 0, 0, 0];
    expected.extend(1.0f32.to_le_bytes());
    assert_eq!(p.to_cdr(), expected);
    // One pose: the count at 0, padding at 4..8, the pose's float64s from offset 8.
    let p = PredictedPath {
        path: vec![Pose::default()],
        ..p
    };
    let bytes = p.to_cdr();
    assert_eq!(&bytes[4..12], &[1, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(&bytes[12 + 48..12 + 56], &1.0f64.to_le_bytes()); // w
    assert_eq!(bytes.len(), 4 + 8 + 56 + 8 + 4);
}

#[test]
fn nan_and_infinities_round_trip_bit_for_bit() {
    let odd = [
        f64::NAN,
        -f64::NAN,
        f64::from_bits(0x7ff0_0000_0000_0001),
        f64::INFINITY,
        f64::NEG_INFINITY,
        -0.0,
        f64::MIN_POSITIVE / 2.0,
    ];
    let mut o = Odometry::default();
    for (i, x) in o.pose.covariance.iter_mut().enumerate() {
        *x = odd[i % odd.len()];
    }
    o.twist.twist.linear.x = f64::NAN;
    let back = Odometry::from_cdr(&o.to_cdr()).expect("decodes");
    let bits = |c: &[f64; 36]| c.map(f64::to_bits);
    assert_eq!(bits(&back.pose.covariance), bits(&o.pose.covariance));
    assert_eq!(
        back.twist.twist.linear.x.to_bits(),
        o.twist.twist.linear.x.to_bits()
    );
    let p = Point32 {
        x: f32::from_bits(0x7fc0_1234),
        y: f32::NEG_INFINITY,
        z: -0.0,
    };
    let q = Point32::from_cdr(&p.to_cdr()).expect("decodes");
    assert_eq!(
        [q.x, q.y, q.z].map(f32::to_bits),
        [p.x, p.y, p.z].map(f32::to_bits)
    );
}

#[test]
fn trailing_bytes_are_ignored() {
    let mut v = Values(3);
    let t = TrackedObjects {
        header: v.header("map"),
        objects: vec![v.tracked(1)],
    };
    let mut bytes = t.to_cdr();
    bytes.extend([0, 0, 0]);
    assert_eq!(TrackedObjects::from_cdr(&bytes).ok(), Some(t));
}

// ---- Hostile bytes: errors, never panics or huge allocations.

/// The error message of a payload that must not decode.
fn error_of<T: Message + Debug>(bytes: &[u8]) -> String {
    match T::from_cdr(bytes) {
        Ok(v) => panic!("{} decoded {bytes:02x?} to {v:?}", T::NAME),
        Err(e @ Error::Format { .. }) => {
            let msg = e.to_string();
            assert!(msg.starts_with(T::NAME), "{msg}");
            msg
        }
        Err(e) => panic!("not a format error: {e}"),
    }
}

fn every_truncation_fails<T: Message + Debug>(value: &T) {
    let bytes = value.to_cdr();
    for n in 0..bytes.len() {
        let msg = error_of::<T>(&bytes[..n]);
        assert!(
            msg.contains("truncated") || msg.contains("needs at least"),
            "{n}: {msg}"
        );
    }
}

#[test]
fn every_truncation_is_an_error() {
    let mut v = Values(11);
    every_truncation_fails(&TrackedObjects {
        header: v.header("base"),
        objects: (0..3).map(|i| v.tracked(i)).collect(),
    });
    every_truncation_fails(&PredictedObjects {
        header: v.header("地図"),
        objects: (0..2).map(|i| v.predicted(i + 1)).collect(),
    });
    every_truncation_fails(&v.odometry("map", "base_link"));
    every_truncation_fails(&TrackedObjects::default());
    every_truncation_fails(&SceneUpdate {
        deletions: vec![SceneEntityDeletion::default()],
        entities: (0..9).map(|k| v.entity(k, 2)).collect(),
    });
}

/// A TrackedObjects payload whose `objects` count is `count`, with nothing after it.
fn objects_with_count(count: u32) -> Vec<u8> {
    let mut bytes = TrackedObjects::default().to_cdr();
    let at = bytes.len() - 4;
    bytes[at..].copy_from_slice(&count.to_le_bytes());
    bytes
}

#[test]
fn a_huge_sequence_count_is_an_error_before_allocating() {
    let start = std::time::Instant::now();
    let msg = error_of::<TrackedObjects>(&objects_with_count(u32::MAX));
    assert!(msg.contains("TrackedObjects.objects"), "{msg}");
    assert!(msg.contains("count 4294967295"), "{msg}");
    // 10^6 objects claimed in 1 MB: too few bytes for as many minimal objects.
    let mut bytes = objects_with_count(1_000_000);
    bytes.extend(vec![0u8; 1 << 20]);
    let msg = error_of::<TrackedObjects>(&bytes);
    assert!(msg.contains("count 1000000"), "{msg}");
    // A count within the bytes left by element count, but not by element size.
    let mut bytes = objects_with_count(100);
    bytes.extend(vec![0u8; 1000]);
    let msg = error_of::<TrackedObjects>(&bytes);
    assert!(msg.contains("count 100"), "{msg}");
    // A polygon's point count, deep inside.
    let mut p = Polygon::default().to_cdr();
    p[4..8].copy_from_slice(&u32::MAX.to_le_bytes());
    let msg = error_of::<Polygon>(&p);
    assert!(msg.contains("Polygon.points"), "{msg}");
    assert!(start.elapsed().as_secs() < 5);
}

/// A Header payload with `frame_id`'s length `len` and bytes `text`.
fn header_with_string(len: u32, text: &[u8]) -> Vec<u8> {
    let mut bytes = vec![0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0];
    bytes.extend(len.to_le_bytes());
    bytes.extend(text);
    bytes
}

#[test]
fn bad_strings_are_errors_naming_the_field() {
    assert!(Header::from_cdr(&header_with_string(4, b"abc\0")).is_ok());
    let msg = error_of::<Header>(&header_with_string(3, b"abc"));
    assert!(msg.contains("std_msgs/msg/Header.frame_id"), "{msg}");
    assert!(msg.contains("NUL"), "{msg}");
    let msg = error_of::<Header>(&header_with_string(0, b""));
    assert!(msg.contains("NUL"), "{msg}");
    let msg = error_of::<Header>(&header_with_string(3, &[0xff, 0xfe, 0]));
    assert!(msg.contains("UTF-8") && msg.contains("frame_id"), "{msg}");
    let msg = error_of::<Header>(&header_with_string(u32::MAX, b"abc\0"));
    assert!(
        msg.contains("truncated") && msg.contains("frame_id"),
        "{msg}"
    );
}

#[test]
fn a_bool_other_than_0_or_1_is_an_error() {
    let k = TrackedObjectKinematics {
        is_stationary: true,
        ..Default::default()
    };
    let mut bytes = k.to_cdr();
    let last = bytes.len() - 1;
    assert_eq!(bytes[last], 1);
    bytes[last] = 2;
    let msg = error_of::<TrackedObjectKinematics>(&bytes);
    assert!(
        msg.contains("is_stationary") && msg.contains("is 2"),
        "{msg}"
    );
    assert!(msg.contains(&format!("byte offset {last}")), "{msg}");
}

#[test]
fn other_encapsulations_are_errors() {
    let body = &Time::default().to_cdr()[4..];
    for (id, name) in [
        ([0, 7], "CDR2_LE"),
        ([0, 3], "PL_CDR_LE"),
        ([0, 2], "PL_CDR_BE"),
        ([1, 0], "unknown"),
    ] {
        let mut bytes = vec![id[0], id[1], 0, 0];
        bytes.extend(body);
        let msg = error_of::<Time>(&bytes);
        assert!(msg.contains("encapsulation") && msg.contains(name), "{msg}");
    }
    // The option bytes are ignored.
    assert!(Time::from_cdr(&[0, 1, 0, 3, 0, 0, 0, 0, 0, 0, 0, 0]).is_ok());
    let msg = error_of::<Time>(&[0, 1]);
    assert!(
        msg.ends_with("truncated: encapsulation header needs 4 bytes, 2 left"),
        "{msg}"
    );
}

#[test]
fn a_payload_over_the_cap_is_a_limit_error() {
    let bytes = vec![0u8; MAX_CDR_BYTES as usize + 1];
    match TrackedObjects::from_cdr(&bytes) {
        Err(Error::Limit { name, value, .. }) => {
            assert_eq!(name, "MAX_CDR_BYTES");
            assert_eq!(value, MAX_CDR_BYTES + 1);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn dds_names() {
    assert_eq!(
        dds_topic("/perception/object_recognition/tracking/objects"),
        "rt/perception/object_recognition/tracking/objects"
    );
    assert_eq!(
        dds_type(TrackedObjects::NAME),
        "autoware_perception_msgs::msg::dds_::TrackedObjects_"
    );
    assert_eq!(dds_type(Odometry::NAME), "nav_msgs::msg::dds_::Odometry_");
}

#[test]
fn names() {
    assert_eq!(
        TrackedObjects::NAME,
        "autoware_perception_msgs/msg/TrackedObjects"
    );
    assert_eq!(
        PredictedObjects::NAME,
        "autoware_perception_msgs/msg/PredictedObjects"
    );
    assert_eq!(Odometry::NAME, "nav_msgs/msg/Odometry");
    assert_eq!(Uuid::NAME, "unique_identifier_msgs/msg/UUID");
    assert_eq!(SceneUpdate::NAME, "foxglove_msgs/msg/SceneUpdate");
    assert_eq!(LinePrimitive::NAME, "foxglove_msgs/msg/LinePrimitive");
}

// ---- Random values.

fn any_f64() -> impl Strategy<Value = f64> {
    any::<u64>().prop_map(f64::from_bits)
}

fn any_f32() -> impl Strategy<Value = f32> {
    any::<u32>().prop_map(f32::from_bits)
}

fn any_cov() -> impl Strategy<Value = [f64; 36]> {
    prop::collection::vec(any_f64(), 36).prop_map(|v| std::array::from_fn(|i| v[i]))
}

fn any_pose() -> impl Strategy<Value = Pose> {
    prop::array::uniform7(any_f64()).prop_map(|a| Pose {
        position: Point {
            x: a[0],
            y: a[1],
            z: a[2],
        },
        orientation: Quaternion {
            x: a[3],
            y: a[4],
            z: a[5],
            w: a[6],
        },
    })
}

fn any_vector() -> impl Strategy<Value = Vector3> {
    prop::array::uniform3(any_f64()).prop_map(|[x, y, z]| Vector3 { x, y, z })
}

fn any_tracked() -> impl Strategy<Value = TrackedObject> {
    (
        any::<[u8; 16]>(),
        any_f32(),
        prop::collection::vec((any::<u8>(), any_f32()), 0..4),
        (
            any_pose(),
            any_cov(),
            any_vector(),
            any_cov(),
            any::<u8>(),
            any::<bool>(),
        ),
        (
            any::<u8>(),
            prop::collection::vec(prop::array::uniform3(any_f32()), 0..6),
            any_vector(),
        ),
    )
        .prop_map(
            |(uuid, p, classes, (pose, c1, v, c2, o, s), (ty, pts, dims))| TrackedObject {
                object_id: Uuid { uuid },
                existence_probability: p,
                classification: classes
                    .into_iter()
                    .map(|(label, probability)| ObjectClassification { label, probability })
                    .collect(),
                kinematics: TrackedObjectKinematics {
                    pose_with_covariance: PoseWithCovariance {
                        pose,
                        covariance: c1,
                    },
                    twist_with_covariance: TwistWithCovariance {
                        twist: Twist {
                            linear: v,
                            angular: dims,
                        },
                        covariance: c2,
                    },
                    acceleration_with_covariance: AccelWithCovariance::default(),
                    orientation_availability: o,
                    is_stationary: s,
                },
                shape: Shape {
                    type_: ty,
                    footprint: Polygon {
                        points: pts
                            .into_iter()
                            .map(|[x, y, z]| Point32 { x, y, z })
                            .collect(),
                    },
                    dimensions: dims,
                },
            },
        )
}

fn any_tracked_objects() -> impl Strategy<Value = TrackedObjects> {
    (
        any::<(i32, u32)>(),
        ".{0,9}",
        prop::collection::vec(any_tracked(), 0..4),
    )
        .prop_map(|((sec, nanosec), frame_id, objects)| TrackedObjects {
            header: Header {
                stamp: Time { sec, nanosec },
                frame_id,
            },
            objects,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random values (any float bits) come back with the same bytes.
    #[test]
    fn tracked_objects_round_trip(t in any_tracked_objects()) {
        let bytes = t.to_cdr();
        let back = TrackedObjects::from_cdr(&bytes).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(back.to_cdr(), bytes);
        prop_assert_eq!(back.objects.len(), t.objects.len());
        prop_assert_eq!(back.header, t.header);
    }

    /// Corrupted payloads decode or fail, never panic.
    #[test]
    fn corrupted_payloads_never_panic(
        t in any_tracked_objects(),
        flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
        cut in any::<prop::sample::Index>(),
    ) {
        let mut bytes = t.to_cdr();
        for (at, x) in flips {
            let i = at.index(bytes.len());
            bytes[i] ^= x;
        }
        let _ = TrackedObjects::from_cdr(&bytes);
        let _ = TrackedObjects::from_cdr(&bytes[..cut.index(bytes.len() + 1)]);
        let _ = PredictedObjects::from_cdr(&bytes);
        let _ = Odometry::from_cdr(&bytes);
    }
}
