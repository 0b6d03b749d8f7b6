//! ROS messages → the session's objects: poses, twists, classes, boxes and track ids, by ROS
//! conventions.
//!
//! - **Position**: the pose's position, the box centre, in the map frame.
//! - **Heading**: the yaw of the pose's quaternion, `atan2(2(w z + x y), w² + x² − y² − z²)`
//!   in f64 (a non-unit quaternion gives the yaw of its normalised form), then as f32.
//! - **Velocity**: ROS twists are in the object's own frame (`x` forward, `y` left): the map
//!   frame's `vx = cos(yaw) x − sin(yaw) y`, `vy = sin(yaw) x + cos(yaw) y`, in f64 with the
//!   f64 yaw, then as f32.
//! - **Box**: `BOUNDING_BOX` dimensions are length, width, height; a `CYLINDER`'s diameter is
//!   its length and width; a `POLYGON`'s footprint extents (object frame) are its length and
//!   width, `dimensions.z` its height.
//! - **Class** (the most probable classification; the first at equal probability) → WOMD type:
//!   CAR, TRUCK, BUS, TRAILER, MOTORCYCLE → 1 vehicle; PEDESTRIAN → 2 pedestrian; BICYCLE → 3
//!   cyclist; UNKNOWN, ANIMAL, HAZARD, OVER_DRIVABLE, UNDER_DRIVABLE and labels past 11 → 4
//!   other; no classification → 0 unset.

use crate::msg::{ObjectClassification, Odometry, Pose, Quaternion, Shape, TrackedObject, Uuid};
use jam::scene::input::object_type;
use jam::session::Object;
use std::collections::HashMap;

/// The WOMD object type of an Autoware classification label.
pub fn womd_type(label: u8) -> i32 {
    match label {
        ObjectClassification::CAR
        | ObjectClassification::TRUCK
        | ObjectClassification::BUS
        | ObjectClassification::TRAILER
        | ObjectClassification::MOTORCYCLE => object_type::VEHICLE,
        ObjectClassification::PEDESTRIAN => object_type::PEDESTRIAN,
        ObjectClassification::BICYCLE => object_type::CYCLIST,
        _ => object_type::OTHER,
    }
}

/// The WOMD type of the most probable of `classes` (the first at equal probability; a NaN
/// probability counts as lowest), 0 (unset) when there is none.
pub fn class_of(classes: &[ObjectClassification]) -> i32 {
    let mut best: Option<&ObjectClassification> = None;
    for c in classes {
        let better = match best {
            None => true,
            Some(b) => {
                c.probability > b.probability || (b.probability.is_nan() && !c.probability.is_nan())
            }
        };
        if better {
            best = Some(c);
        }
    }
    best.map_or(object_type::UNSET, |c| womd_type(c.label))
}

/// The yaw (rad, from +x, counter-clockwise) of `q`; `None` for a zero or non-finite
/// quaternion.
pub fn yaw(q: &Quaternion) -> Option<f64> {
    let n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if !n2.is_finite() || n2 < 1e-12 {
        return None;
    }
    Some((2.0 * (q.w * q.z + q.x * q.y)).atan2(q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z))
}

/// The yaw-only quaternion of heading `h` (rad).
pub fn quaternion_of_yaw(h: f64) -> Quaternion {
    let (s, c) = (h / 2.0).sin_cos();
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}

/// The map-frame velocity of a twist `(x, y)` given in a frame rotated by `yaw`.
pub fn to_map_velocity(yaw: f64, x: f64, y: f64) -> (f64, f64) {
    let (s, c) = yaw.sin_cos();
    (c * x - s * y, s * x + c * y)
}

/// (length, width, height) of an Autoware shape; `None` when a dimension is negative or not
/// finite.
pub fn box_of(shape: &Shape) -> Option<[f32; 3]> {
    let d = shape.dimensions;
    let (length, width) = match shape.type_ {
        Shape::CYLINDER => (d.x, d.x),
        Shape::POLYGON if !shape.footprint.points.is_empty() => {
            let (mut x0, mut x1, mut y0, mut y1) = (f32::MAX, f32::MIN, f32::MAX, f32::MIN);
            for p in &shape.footprint.points {
                x0 = x0.min(p.x);
                x1 = x1.max(p.x);
                y0 = y0.min(p.y);
                y1 = y1.max(p.y);
            }
            ((x1 - x0) as f64, (y1 - y0) as f64)
        }
        _ => (d.x, d.y),
    };
    let dims = [length, width, d.z];
    dims.iter()
        .all(|v| v.is_finite() && *v >= 0.0)
        .then(|| dims.map(|v| v as f32))
}

/// A pose and map-frame twist as a session object, or what is wrong with them.
fn object(
    id: i64,
    object_type: i32,
    pose: &Pose,
    twist_x: f64,
    twist_y: f64,
    dims: [f32; 3],
) -> Result<Object, String> {
    let p = pose.position;
    if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
        return Err(format!(
            "its position ({}, {}, {}) is not finite",
            p.x, p.y, p.z
        ));
    }
    let Some(h) = yaw(&pose.orientation) else {
        let q = pose.orientation;
        return Err(format!(
            "its orientation ({}, {}, {}, {}) is a zero or non-finite quaternion",
            q.x, q.y, q.z, q.w
        ));
    };
    if !(twist_x.is_finite() && twist_y.is_finite()) {
        return Err(format!("its twist ({twist_x}, {twist_y}) is not finite"));
    }
    let (vx, vy) = to_map_velocity(h, twist_x, twist_y);
    Ok(Object {
        id,
        object_type,
        x: p.x,
        y: p.y,
        z: p.z,
        heading: h as f32,
        vx: vx as f32,
        vy: vy as f32,
        length: dims[0],
        width: dims[1],
        height: dims[2],
    })
}

/// A tracked object as the session's object `id`, or what is wrong with it.
pub fn tracked_object(id: i64, o: &TrackedObject) -> Result<Object, String> {
    let dims = box_of(&o.shape).ok_or_else(|| {
        let d = o.shape.dimensions;
        format!(
            "its shape's dimensions ({}, {}, {}) are negative or not finite",
            d.x, d.y, d.z
        )
    })?;
    let k = &o.kinematics;
    let t = k.twist_with_covariance.twist.linear;
    object(
        id,
        class_of(&o.classification),
        &k.pose_with_covariance.pose,
        t.x,
        t.y,
        dims,
    )
}

/// The ego of an odometry message as the session's object `id` with box `dims`, or what is
/// wrong with it.
pub fn ego_object(id: i64, odometry: &Odometry, dims: [f32; 3]) -> Result<Object, String> {
    let t = odometry.twist.twist.linear;
    object(
        id,
        object_type::VEHICLE,
        &odometry.pose.pose,
        t.x,
        t.y,
        dims,
    )
}

/// Track ids for UUIDs: the same id for as long as the object is tracked (seen within the
/// last `forget_after` seconds), a new one (never reused) after.
#[derive(Clone, Debug)]
pub struct TrackIds {
    ids: HashMap<Uuid, (i64, f64)>,
    next: i64,
    forget_after: f64,
}

impl TrackIds {
    /// Ids from `first` on; a UUID unseen for more than `forget_after` s is forgotten.
    pub fn new(first: i64, forget_after: f64) -> Self {
        TrackIds {
            ids: HashMap::new(),
            next: first,
            forget_after,
        }
    }

    /// The track id of `uuid` seen at `time`.
    pub fn id(&mut self, uuid: &Uuid, time: f64) -> i64 {
        let next = &mut self.next;
        let entry = self.ids.entry(*uuid).or_insert_with(|| {
            let id = *next;
            *next += 1;
            (id, time)
        });
        entry.1 = time;
        entry.0
    }

    /// Forgets the UUIDs unseen since `time - forget_after`.
    pub fn forget_before(&mut self, time: f64) {
        let horizon = self.forget_after;
        self.ids.retain(|_, (_, seen)| time - *seen <= horizon);
    }

    /// UUIDs held.
    #[cfg(test)]
    fn len(&self) -> usize {
        self.ids.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::{Point32, Polygon, Vector3};

    #[test]
    fn yaw_by_hand() {
        // A rotation of 90° about z: (0, 0, sin 45°, cos 45°).
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let q = Quaternion {
            x: 0.0,
            y: 0.0,
            z: h,
            w: h,
        };
        assert!((yaw(&q).unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // The same rotation scaled by 3 (not normalised) has the same yaw.
        let q3 = Quaternion {
            z: 3.0 * h,
            w: 3.0 * h,
            ..q
        };
        assert!((yaw(&q3).unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // 180°: (0, 0, 1, 0).
        let q = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 1.0,
            w: 0.0,
        };
        assert!((yaw(&q).unwrap().abs() - std::f64::consts::PI).abs() < 1e-12);
        let zero = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        };
        assert_eq!(yaw(&zero), None);
        let nan = Quaternion {
            w: f64::NAN,
            ..zero
        };
        assert_eq!(yaw(&nan), None);
        // Round trip of quaternion_of_yaw.
        for h in [-3.0, -1.0, 0.0, 0.3, 2.9] {
            assert!((yaw(&quaternion_of_yaw(h)).unwrap() - h).abs() < 1e-12);
        }
    }

    #[test]
    fn twist_in_the_object_frame() {
        // Heading 90° (facing +y), moving forward 2 m/s and left 1 m/s: map (-1, 2).
        let (vx, vy) = to_map_velocity(std::f64::consts::FRAC_PI_2, 2.0, 1.0);
        assert!((vx + 1.0).abs() < 1e-12 && (vy - 2.0).abs() < 1e-12);
    }

    #[test]
    fn classes_to_womd_types() {
        let c = |label, probability| ObjectClassification { label, probability };
        assert_eq!(class_of(&[]), 0);
        assert_eq!(class_of(&[c(ObjectClassification::BUS, 1.0)]), 1);
        assert_eq!(class_of(&[c(ObjectClassification::MOTORCYCLE, 1.0)]), 1);
        assert_eq!(class_of(&[c(ObjectClassification::PEDESTRIAN, 1.0)]), 2);
        assert_eq!(class_of(&[c(ObjectClassification::BICYCLE, 1.0)]), 3);
        assert_eq!(class_of(&[c(ObjectClassification::ANIMAL, 1.0)]), 4);
        assert_eq!(class_of(&[c(200, 1.0)]), 4);
        // The most probable wins; the first at a tie.
        assert_eq!(class_of(&[c(1, 0.3), c(7, 0.7)]), 2);
        assert_eq!(class_of(&[c(6, 0.5), c(7, 0.5)]), 3);
        assert_eq!(class_of(&[c(6, f32::NAN), c(7, 0.1)]), 2);
    }

    #[test]
    fn boxes() {
        let dims = Vector3 {
            x: 4.0,
            y: 2.0,
            z: 1.5,
        };
        let bb = Shape {
            type_: Shape::BOUNDING_BOX,
            dimensions: dims,
            ..Shape::default()
        };
        assert_eq!(box_of(&bb), Some([4.0, 2.0, 1.5]));
        let cyl = Shape {
            type_: Shape::CYLINDER,
            ..bb.clone()
        };
        assert_eq!(box_of(&cyl), Some([4.0, 4.0, 1.5]));
        let p = |x, y| Point32 { x, y, z: 0.0 };
        let poly = Shape {
            type_: Shape::POLYGON,
            footprint: Polygon {
                points: vec![p(-1.0, -0.5), p(2.0, -0.5), p(2.0, 0.75), p(-1.0, 0.75)],
            },
            ..bb.clone()
        };
        assert_eq!(box_of(&poly), Some([3.0, 1.25, 1.5]));
        let bad = Shape {
            dimensions: Vector3 { x: -1.0, ..dims },
            ..bb.clone()
        };
        assert_eq!(box_of(&bad), None);
        let nan = Shape {
            dimensions: Vector3 {
                z: f64::NAN,
                ..dims
            },
            ..bb
        };
        assert_eq!(box_of(&nan), None);
    }

    #[test]
    fn track_ids_stay_while_tracked() {
        let a = Uuid { uuid: [1; 16] };
        let b = Uuid { uuid: [2; 16] };
        let mut ids = TrackIds::new(1, 1.0);
        assert_eq!(ids.id(&a, 0.0), 1);
        assert_eq!(ids.id(&b, 0.0), 2);
        assert_eq!(ids.id(&a, 0.9), 1);
        ids.forget_before(1.5);
        assert_eq!(
            ids.len(),
            1,
            "b unseen for 1.5 s is forgotten, a seen at 0.9 is kept"
        );
        assert_eq!(ids.id(&b, 1.5), 3, "a forgotten UUID gets a new id");
        assert_eq!(ids.id(&a, 1.5), 1);
    }
}
