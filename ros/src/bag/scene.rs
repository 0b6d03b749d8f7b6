//! The Foxglove scene of a replay: one `foxglove_msgs/msg/SceneUpdate` per cycle (ROS 2 CDR,
//! the [`crate::msg`] types), which Foxglove's 3D panel shows as it is.
//!
//! Every update is whole: it holds every entity of its cycle, and an entity keeps its id from
//! cycle to cycle, so each update *replaces* the last one's entities (`lifetime` zero: none
//! expires by itself); the objects of the previous update that are gone are deleted by id. So
//! nothing piles up while playing, and a viewer that jumps to a time and shows only the latest
//! update there shows the whole scene.
//!
//! The entities, all in frame `map` at the cycle's stamp:
//! - `map`: the lane centre lines, road lines and road edges with a point within
//!   [`MAP_RADIUS`] of an object or the ego, as line strips;
//! - `ego`: the ego's box, from its latest odometry (blue, as jam's pictures draw agent 0);
//! - `object/<uuid>` (the UUID's 32 hex digits): the object's box (its shape, at its pose)
//!   and its predicted paths, one line strip per path: the network's mode `k` in the colour
//!   and opacity jam's pictures give mode `k` (by its probability against the most probable),
//!   a constant-velocity path in jam's fallback grey. Its metadata names its track id and
//!   where its paths came from.

use crate::msg::{
    Color, CubePrimitive, Duration, KeyValuePair, LinePrimitive, Point, Pose, PredictedObject,
    Quaternion, SceneEntity, SceneEntityDeletion, SceneUpdate, Shape,
};
use crate::node::{Cycle, PathSource, uuid_hex};
use jam::scene::HdMap;
use jam::scene::input::MapPoint;
use jam::sinks::render::motion::FALLBACK;
use jam::sinks::render::{AGENT_0, AGENT_1, AGENT_OTHER, mode_colour};
use std::collections::BTreeSet;

/// The scene's topic in a replay's output bag.
pub const SCENE_TOPIC: &str = "/jam/scene";

/// Map features with a point this close (m) to an object or the ego are drawn.
pub const MAP_RADIUS: f64 = 60.0;

/// The frame of every entity (the frame of the node's output).
const FRAME: &str = "map";

/// Line widths (m): map features, the network's paths, constant-velocity paths.
const MAP_LINE: f64 = 0.15;
const PATH_LINE: f64 = 0.3;
const FALLBACK_LINE: f64 = 0.2;

/// Map colours, as jam's pictures draw them: lane centres, road lines, road edges.
const LANE_COLOUR: (u8, u8, u8) = (185, 185, 185);
const ROAD_LINE_COLOUR: (u8, u8, u8) = (150, 150, 150);
const ROAD_EDGE_COLOUR: (u8, u8, u8) = (70, 70, 70);

/// Box opacity.
const BOX_ALPHA: f64 = 0.6;

/// A colour of 8-bit parts, with opacity `a`.
fn rgba((r, g, b): (u8, u8, u8), a: f64) -> Color {
    Color {
        r: f64::from(r) / 255.0,
        g: f64::from(g) / 255.0,
        b: f64::from(b) / 255.0,
        a,
    }
}

/// A colour of jam's pictures as its red, green and blue.
macro_rules! rgb {
    ($c:expr) => {{
        let c = $c;
        (c.0, c.1, c.2)
    }};
}

/// `p` when all its parts are finite.
fn finite(p: &Point) -> Option<Point> {
    [p.x, p.y, p.z].iter().all(|v| v.is_finite()).then_some(*p)
}

/// `q` normalised, when it is finite and not zero.
fn unit(q: &Quaternion) -> Option<Quaternion> {
    let n = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    (n.is_finite() && n > 1e-9).then(|| Quaternion {
        x: q.x / n,
        y: q.y / n,
        z: q.z / n,
        w: q.w / n,
    })
}

/// The pose of a box: `pose` when finite.
fn box_pose(pose: &Pose) -> Option<Pose> {
    Some(Pose {
        position: finite(&pose.position)?,
        orientation: unit(&pose.orientation)?,
    })
}

/// The box of `shape` at `pose`: its dimensions (a cylinder's `x` is its diameter), or for a
/// polygon the footprint's extent (its centre moved into the box's frame).
fn cube(pose: &Pose, shape: &Shape, colour: Color) -> Option<CubePrimitive> {
    let mut at = box_pose(pose)?;
    let d = &shape.dimensions;
    let size = match shape.type_ {
        Shape::CYLINDER => [d.x, d.x, d.z],
        Shape::POLYGON if !shape.footprint.points.is_empty() => {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for p in &shape.footprint.points {
                for (i, v) in [f64::from(p.x), f64::from(p.y)].into_iter().enumerate() {
                    lo[i] = lo[i].min(v);
                    hi[i] = hi[i].max(v);
                }
            }
            // The footprint's centre, in the object's frame, to the map's.
            let (cx, cy) = ((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0);
            let q = at.orientation;
            let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
            at.position.x += cx * yaw.cos() - cy * yaw.sin();
            at.position.y += cx * yaw.sin() + cy * yaw.cos();
            [hi[0] - lo[0], hi[1] - lo[1], d.z]
        }
        _ => [d.x, d.y, d.z],
    };
    if !size.iter().all(|v| v.is_finite() && *v >= 0.0) {
        return None;
    }
    Some(CubePrimitive {
        pose: at,
        size: crate::msg::Vector3 {
            x: size[0],
            y: size[1],
            z: size[2],
        },
        color: colour,
    })
}

/// One map feature: its points and their bounding box.
struct Feature {
    points: Vec<Point>,
    lo: [f64; 2],
    hi: [f64; 2],
    colour: Color,
}

impl Feature {
    fn new(points: &[MapPoint], colour: (u8, u8, u8)) -> Option<Feature> {
        let points: Vec<&MapPoint> = points
            .iter()
            .filter(|p| [p.x, p.y, p.z].iter().all(|v| v.is_finite()))
            .collect();
        if points.len() < 2 {
            return None;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &points {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        Some(Feature {
            points: points
                .iter()
                .map(|p| Point {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                })
                .collect(),
            lo,
            hi,
            colour: rgba(colour, 1.0),
        })
    }

    /// Whether a point of the feature may be within `r` of `(x, y)`: its box is.
    fn near(&self, x: f64, y: f64, r: f64) -> bool {
        x >= self.lo[0] - r && x <= self.hi[0] + r && y >= self.lo[1] - r && y <= self.hi[1] + r
    }

    /// Whether a point of the feature is within `r` of `(x, y)`.
    fn touches(&self, x: f64, y: f64, r: f64) -> bool {
        self.near(x, y, r)
            && self
                .points
                .iter()
                .any(|p| (p.x - x).powi(2) + (p.y - y).powi(2) <= r * r)
    }
}

/// Builds a replay's scene updates, one per cycle ([`Scene::update`]).
pub struct Scene {
    features: Vec<Feature>,
    /// The object entities of the last update.
    shown: BTreeSet<String>,
}

/// The ego as the scene draws it: its pose (from odometry) and box (length, width, height).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EgoBox {
    /// The ego's pose in `map`.
    pub pose: Pose,
    /// Length, width, height (m).
    pub size: [f32; 3],
}

impl Scene {
    /// The scene over `map`.
    pub fn new(map: &HdMap) -> Scene {
        let lanes = map.lanes.iter().map(|l| (&l.polyline, LANE_COLOUR));
        let lines = map
            .road_lines
            .iter()
            .map(|l| (&l.polyline, ROAD_LINE_COLOUR));
        let edges = map
            .road_edges
            .iter()
            .map(|l| (&l.polyline, ROAD_EDGE_COLOUR));
        Scene {
            features: lanes
                .chain(lines)
                .chain(edges)
                .filter_map(|(points, colour)| Feature::new(points, colour))
                .collect(),
            shown: BTreeSet::new(),
        }
    }

    /// The update of `cycle` (its output message and where each path came from), with the ego
    /// at `ego`.
    pub fn update(&mut self, cycle: &Cycle, ego: Option<&EgoBox>) -> SceneUpdate {
        let stamp = cycle.output.header.stamp;
        let entity = |id: String, metadata: Vec<KeyValuePair>| SceneEntity {
            timestamp: stamp,
            frame_id: FRAME.into(),
            id,
            lifetime: Duration::default(),
            frame_locked: false,
            metadata,
            ..SceneEntity::default()
        };
        let kv = |key: &str, value: String| KeyValuePair {
            key: key.into(),
            value,
        };

        // Where the agents are, for the map's features.
        let mut at: Vec<(f64, f64)> = cycle
            .output
            .objects
            .iter()
            .map(|o| o.kinematics.initial_pose_with_covariance.pose.position)
            .chain(ego.map(|e| e.pose.position))
            .filter(|p| p.x.is_finite() && p.y.is_finite())
            .map(|p| (p.x, p.y))
            .collect();
        at.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        at.dedup();
        let mut map = entity("map".into(), vec![kv("kind", "map".into())]);
        for f in &self.features {
            if at.iter().any(|&(x, y)| f.touches(x, y, MAP_RADIUS)) {
                map.lines.push(LinePrimitive {
                    type_: LinePrimitive::LINE_STRIP,
                    pose: Pose::default(),
                    thickness: MAP_LINE,
                    scale_invariant: false,
                    points: f.points.clone(),
                    color: f.colour,
                    ..LinePrimitive::default()
                });
            }
        }
        let mut entities = vec![map];

        if let Some(ego) = ego {
            let mut e = entity("ego".into(), vec![kv("kind", "ego".into())]);
            let [l, w, h] = ego.size.map(f64::from);
            let shape = Shape {
                type_: Shape::BOUNDING_BOX,
                dimensions: crate::msg::Vector3 { x: l, y: w, z: h },
                ..Shape::default()
            };
            e.cubes
                .extend(cube(&ego.pose, &shape, rgba(rgb!(AGENT_0), BOX_ALPHA)));
            entities.push(e);
        }

        let mut shown = BTreeSet::new();
        for (i, o) in cycle.output.objects.iter().enumerate() {
            let id = format!("object/{}", uuid_hex(&o.object_id.uuid));
            if !shown.insert(id.clone()) {
                continue; // the same UUID twice in one message: drawn once
            }
            let source = cycle.sources.get(i);
            let mut metadata = vec![kv("kind", "object".into())];
            if let Some(track) = cycle.track_ids.get(i) {
                metadata.push(kv("track_id", track.to_string()));
            }
            metadata.push(kv(
                "paths",
                match source {
                    Some(PathSource::Network { pair, agent }) => {
                        format!("network: pair {pair:?}, agent {agent}")
                    }
                    Some(PathSource::ConstantVelocity { reason }) => {
                        format!("constant velocity: {reason}")
                    }
                    None => "none".into(),
                },
            ));
            let mut e = entity(id, metadata);
            let box_colour = match source {
                Some(PathSource::Network { agent: 0, .. }) => AGENT_0,
                Some(PathSource::Network { .. }) => AGENT_1,
                _ => AGENT_OTHER,
            };
            e.cubes.extend(cube(
                &o.kinematics.initial_pose_with_covariance.pose,
                &o.shape,
                rgba(rgb!(box_colour), BOX_ALPHA),
            ));
            e.lines = paths(o, source);
            entities.push(e);
        }

        let deletions = self
            .shown
            .difference(&shown)
            .map(|id| SceneEntityDeletion {
                timestamp: stamp,
                type_: SceneEntityDeletion::MATCHING_ID,
                id: id.clone(),
            })
            .collect();
        self.shown = shown;
        SceneUpdate {
            deletions,
            entities,
        }
    }
}

/// The line strips of an object's paths: mode `k` of the network in jam's colour of mode `k`
/// (agent 1's darker shade when the object is agent 1 of its pair), its opacity from its
/// confidence against the most confident (0.25 to 1, as jam's pictures); a constant-velocity
/// path in jam's fallback grey.
fn paths(o: &PredictedObject, source: Option<&PathSource>) -> Vec<LinePrimitive> {
    let paths = &o.kinematics.predicted_paths;
    let best = paths
        .iter()
        .map(|p| p.confidence)
        .filter(|c| c.is_finite())
        .fold(0.0f32, f32::max);
    paths
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let points: Vec<Point> = p.path.iter().filter_map(|q| finite(&q.position)).collect();
            if points.len() < 2 {
                return None;
            }
            let (colour, alpha, thickness) = match source {
                Some(PathSource::Network { agent, .. }) => {
                    let share = if best > 0.0 && p.confidence.is_finite() {
                        (p.confidence / best).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    (
                        rgb!(mode_colour(k, *agent)),
                        0.25 + 0.75 * f64::from(share),
                        PATH_LINE,
                    )
                }
                _ => (rgb!(FALLBACK), 1.0, FALLBACK_LINE),
            };
            Some(LinePrimitive {
                type_: LinePrimitive::LINE_STRIP,
                pose: Pose::default(),
                thickness,
                scale_invariant: false,
                points,
                color: rgba(colour, alpha),
                ..LinePrimitive::default()
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::{Point32, Polygon, Vector3};
    use crate::node::quaternion_of_yaw;

    fn pose(x: f64, y: f64, heading: f64) -> Pose {
        Pose {
            position: Point { x, y, z: 0.5 },
            orientation: quaternion_of_yaw(heading),
        }
    }

    fn dims(x: f64, y: f64, z: f64) -> Vector3 {
        Vector3 { x, y, z }
    }

    const GREY: Color = Color {
        r: 0.5,
        g: 0.5,
        b: 0.5,
        a: 1.0,
    };

    #[test]
    fn boxes_take_their_size_from_the_shape() {
        let bbox = Shape {
            type_: Shape::BOUNDING_BOX,
            dimensions: dims(4.0, 2.0, 1.5),
            ..Shape::default()
        };
        let c = cube(&pose(1.0, 2.0, 0.0), &bbox, GREY).unwrap();
        assert_eq!((c.size.x, c.size.y, c.size.z), (4.0, 2.0, 1.5));
        assert_eq!((c.pose.position.x, c.pose.position.y), (1.0, 2.0));
        // A cylinder's x is its diameter.
        let cylinder = Shape {
            type_: Shape::CYLINDER,
            dimensions: dims(0.8, 0.0, 1.7),
            ..Shape::default()
        };
        let c = cube(&pose(0.0, 0.0, 0.0), &cylinder, GREY).unwrap();
        assert_eq!((c.size.x, c.size.y, c.size.z), (0.8, 0.8, 1.7));
        // A polygon: the footprint's extent, its centre (1, 0 in the object's frame) turned by
        // the heading (90°: to 0, 1 in the map's).
        let square = |x: f32, y: f32| Point32 { x, y, z: 0.0 };
        let polygon = Shape {
            type_: Shape::POLYGON,
            footprint: Polygon {
                points: vec![square(0.0, -1.0), square(2.0, -1.0), square(2.0, 1.0)],
            },
            dimensions: dims(0.0, 0.0, 1.0),
        };
        let c = cube(
            &pose(10.0, 20.0, std::f64::consts::FRAC_PI_2),
            &polygon,
            GREY,
        )
        .unwrap();
        assert_eq!((c.size.x, c.size.y, c.size.z), (2.0, 2.0, 1.0));
        assert_eq!((c.pose.position.x, c.pose.position.y), (10.0, 21.0));
    }

    #[test]
    fn a_box_without_a_pose_or_size_is_left_out() {
        let bbox = Shape {
            dimensions: dims(4.0, 2.0, 1.5),
            ..Shape::default()
        };
        let mut p = pose(0.0, 0.0, 0.0);
        p.orientation = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        };
        assert!(cube(&p, &bbox, GREY).is_none(), "a zero quaternion");
        assert!(cube(&pose(f64::NAN, 0.0, 0.0), &bbox, GREY).is_none());
        let negative = Shape {
            dimensions: dims(-1.0, 2.0, 1.5),
            ..Shape::default()
        };
        assert!(cube(&pose(0.0, 0.0, 0.0), &negative, GREY).is_none());
    }
}
