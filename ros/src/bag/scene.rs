//! The Foxglove scene of a replay: one `foxglove.SceneUpdate` per cycle, as JSON.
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

use crate::msg::{Point, Pose, PredictedObject, Quaternion, Shape, Time};
use crate::node::{Cycle, PathSource, uuid_hex};
use jam::render::motion::FALLBACK;
use jam::render::{AGENT_0, AGENT_1, AGENT_OTHER, mode_colour};
use jam::scene::HdMap;
use jam::scene::input::MapPoint;
use serde::Serialize;
use std::collections::BTreeSet;

/// The scene's topic in a replay's output bag.
pub const SCENE_TOPIC: &str = "/jam/scene";

/// The schema name of the scene's channel: Foxglove's scene update.
pub const SCENE_SCHEMA: &str = "foxglove.SceneUpdate";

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

/// The JSON Schema of [`SCENE_SCHEMA`], restricted to the fields the scene uses (as Foxglove's
/// own schema names and types them).
pub fn scene_update_schema() -> String {
    use serde_json::json;
    let number = json!({ "type": "number" });
    let time = json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        }
    });
    let duration = json!({
        "type": "object",
        "title": "duration",
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        }
    });
    let vector3 = |title: &str| {
        json!({
            "title": title,
            "type": "object",
            "properties": { "x": number, "y": number, "z": number }
        })
    };
    let quaternion = json!({
        "title": "foxglove.Quaternion",
        "type": "object",
        "properties": { "x": number, "y": number, "z": number, "w": number }
    });
    let pose = json!({
        "title": "foxglove.Pose",
        "type": "object",
        "properties": { "position": vector3("foxglove.Vector3"), "orientation": quaternion }
    });
    let color = json!({
        "title": "foxglove.Color",
        "type": "object",
        "properties": { "r": number, "g": number, "b": number, "a": number }
    });
    let schema = json!({
        "title": SCENE_SCHEMA,
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": {
                "type": "array",
                "items": {
                    "title": "foxglove.SceneEntityDeletion",
                    "type": "object",
                    "properties": {
                        "timestamp": time,
                        "type": {
                            "title": "foxglove.SceneEntityDeletionType",
                            "oneOf": [
                                { "title": "MATCHING_ID", "const": 0 },
                                { "title": "ALL", "const": 1 }
                            ]
                        },
                        "id": { "type": "string" }
                    }
                }
            },
            "entities": {
                "type": "array",
                "items": {
                    "title": "foxglove.SceneEntity",
                    "type": "object",
                    "properties": {
                        "timestamp": time,
                        "frame_id": { "type": "string" },
                        "id": { "type": "string" },
                        "lifetime": duration,
                        "frame_locked": { "type": "boolean" },
                        "metadata": {
                            "type": "array",
                            "items": {
                                "title": "foxglove.KeyValuePair",
                                "type": "object",
                                "properties": {
                                    "key": { "type": "string" },
                                    "value": { "type": "string" }
                                }
                            }
                        },
                        "cubes": {
                            "type": "array",
                            "items": {
                                "title": "foxglove.CubePrimitive",
                                "type": "object",
                                "properties": {
                                    "pose": pose,
                                    "size": vector3("foxglove.Vector3"),
                                    "color": color
                                }
                            }
                        },
                        "lines": {
                            "type": "array",
                            "items": {
                                "title": "foxglove.LinePrimitive",
                                "type": "object",
                                "properties": {
                                    "type": {
                                        "title": "foxglove.LineType",
                                        "oneOf": [
                                            { "title": "LINE_STRIP", "const": 0 },
                                            { "title": "LINE_LOOP", "const": 1 },
                                            { "title": "LINE_LIST", "const": 2 }
                                        ]
                                    },
                                    "pose": pose,
                                    "thickness": number,
                                    "scale_invariant": { "type": "boolean" },
                                    "points": {
                                        "type": "array",
                                        "items": vector3("foxglove.Point3")
                                    },
                                    "color": color
                                }
                            }
                        }
                    }
                }
            }
        }
    });
    schema.to_string()
}

/// A `foxglove.SceneUpdate`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Entities removed (by id).
    pub deletions: Vec<SceneEntityDeletion>,
    /// Entities added or replaced.
    pub entities: Vec<SceneEntity>,
}

/// A `foxglove.SceneEntityDeletion` of type `MATCHING_ID`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneEntityDeletion {
    /// Entities older than this are deleted.
    pub timestamp: FoxgloveTime,
    /// 0: `MATCHING_ID`.
    #[serde(rename = "type")]
    pub kind: u8,
    /// The entity's id.
    pub id: String,
}

/// A `foxglove.SceneEntity`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneEntity {
    /// The cycle's stamp.
    pub timestamp: FoxgloveTime,
    /// Always `map`.
    pub frame_id: String,
    /// Stable across cycles (`map`, `ego`, `object/<uuid>`).
    pub id: String,
    /// Zero: until replaced or deleted.
    pub lifetime: FoxgloveTime,
    /// False.
    pub frame_locked: bool,
    /// What the entity is.
    pub metadata: Vec<KeyValuePair>,
    /// Boxes.
    pub cubes: Vec<CubePrimitive>,
    /// Line strips.
    pub lines: Vec<LinePrimitive>,
}

/// A time or duration (`sec`, `nsec`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct FoxgloveTime {
    /// Seconds.
    pub sec: u32,
    /// Nanoseconds (below 10⁹).
    pub nsec: u32,
}

/// A `foxglove.KeyValuePair`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// A `foxglove.CubePrimitive`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CubePrimitive {
    /// The box centre and orientation.
    pub pose: FoxglovePose,
    /// Its size along its axes (m).
    pub size: Xyz,
    /// Its colour.
    pub color: Rgba,
}

/// A `foxglove.LinePrimitive` of type `LINE_STRIP`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinePrimitive {
    /// 0: `LINE_STRIP`.
    #[serde(rename = "type")]
    pub kind: u8,
    /// The identity: points are in the entity's frame.
    pub pose: FoxglovePose,
    /// Width (m).
    pub thickness: f64,
    /// False: the width is in metres.
    pub scale_invariant: bool,
    /// The points.
    pub points: Vec<Xyz>,
    /// The colour.
    pub color: Rgba,
}

/// A `foxglove.Pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FoxglovePose {
    /// Position (m).
    pub position: Xyz,
    /// Orientation.
    pub orientation: Xyzw,
}

/// A `foxglove.Vector3` or `foxglove.Point3`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Xyz {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A `foxglove.Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Xyzw {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// A `foxglove.Color` (each part in 0..=1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rgba {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Opacity.
    pub a: f64,
}

const IDENTITY: FoxglovePose = FoxglovePose {
    position: Xyz {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    },
    orientation: Xyzw {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    },
};

/// `v` to the millimetre (JSON stays short; a viewer needs no more).
fn mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// `v` to 10⁻⁶ (quaternions, colours).
fn fine(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

fn rgba((r, g, b): (u8, u8, u8), a: f64) -> Rgba {
    Rgba {
        r: fine(f64::from(r) / 255.0),
        g: fine(f64::from(g) / 255.0),
        b: fine(f64::from(b) / 255.0),
        a: fine(a),
    }
}

/// A colour of jam's pictures as its red, green and blue.
macro_rules! rgb {
    ($c:expr) => {{
        let c = $c;
        (c.0, c.1, c.2)
    }};
}

/// A ROS time as Foxglove's (a negative one as 0).
pub fn foxglove_time(t: Time) -> FoxgloveTime {
    if t.sec < 0 {
        return FoxgloveTime::default();
    }
    FoxgloveTime {
        sec: t.sec as u32,
        nsec: t.nanosec.min(999_999_999),
    }
}

/// `p` when all its parts are finite.
fn xyz(p: &Point) -> Option<Xyz> {
    [p.x, p.y, p.z].iter().all(|v| v.is_finite()).then(|| Xyz {
        x: mm(p.x),
        y: mm(p.y),
        z: mm(p.z),
    })
}

/// `q` normalised, when it is finite and not zero.
fn unit(q: &Quaternion) -> Option<Xyzw> {
    let n = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    (n.is_finite() && n > 1e-9).then(|| Xyzw {
        x: fine(q.x / n),
        y: fine(q.y / n),
        z: fine(q.z / n),
        w: fine(q.w / n),
    })
}

/// The pose of a box: `pose` when finite.
fn box_pose(pose: &Pose) -> Option<FoxglovePose> {
    Some(FoxglovePose {
        position: xyz(&pose.position)?,
        orientation: unit(&pose.orientation)?,
    })
}

/// The box of `shape` at `pose`: its dimensions (a cylinder's `x` is its diameter), or for a
/// polygon the footprint's extent (its centre moved into the box's frame).
fn cube(pose: &Pose, shape: &Shape, colour: Rgba) -> Option<CubePrimitive> {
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
            at.position.x = mm(at.position.x + cx * yaw.cos() - cy * yaw.sin());
            at.position.y = mm(at.position.y + cx * yaw.sin() + cy * yaw.cos());
            [hi[0] - lo[0], hi[1] - lo[1], d.z]
        }
        _ => [d.x, d.y, d.z],
    };
    if !size.iter().all(|v| v.is_finite() && *v >= 0.0) {
        return None;
    }
    Some(CubePrimitive {
        pose: at,
        size: Xyz {
            x: mm(size[0]),
            y: mm(size[1]),
            z: mm(size[2]),
        },
        color: colour,
    })
}

/// One map feature: its points and their bounding box.
struct Feature {
    points: Vec<Xyz>,
    lo: [f64; 2],
    hi: [f64; 2],
    colour: Rgba,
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
                .map(|p| Xyz {
                    x: mm(p.x),
                    y: mm(p.y),
                    z: mm(p.z),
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
        let stamp = foxglove_time(cycle.output.header.stamp);
        let entity = |id: String, metadata: Vec<KeyValuePair>| SceneEntity {
            timestamp: stamp,
            frame_id: FRAME.into(),
            id,
            lifetime: FoxgloveTime::default(),
            frame_locked: false,
            metadata,
            cubes: Vec::new(),
            lines: Vec::new(),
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
                    kind: 0,
                    pose: IDENTITY,
                    thickness: MAP_LINE,
                    scale_invariant: false,
                    points: f.points.clone(),
                    color: f.colour,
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
                kind: 0,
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
            let points: Vec<Xyz> = p.path.iter().filter_map(|q| xyz(&q.position)).collect();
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
                kind: 0,
                pose: IDENTITY,
                thickness,
                scale_invariant: false,
                points,
                color: rgba(colour, alpha),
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

    const GREY: Rgba = Rgba {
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

    #[test]
    fn times_are_foxglove_times() {
        let t = |sec, nanosec| foxglove_time(Time { sec, nanosec });
        assert_eq!(t(5, 7), FoxgloveTime { sec: 5, nsec: 7 });
        assert_eq!(t(-1, 7), FoxgloveTime::default());
    }

    #[test]
    fn the_schema_is_json_schema_of_the_fields_used() {
        let schema: serde_json::Value = serde_json::from_str(&scene_update_schema()).unwrap();
        assert_eq!(schema["title"], SCENE_SCHEMA);
        let entity = &schema["properties"]["entities"]["items"]["properties"];
        // Every field an update writes is in the schema.
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities: vec![SceneEntity {
                timestamp: FoxgloveTime::default(),
                frame_id: FRAME.into(),
                id: "x".into(),
                lifetime: FoxgloveTime::default(),
                frame_locked: false,
                metadata: Vec::new(),
                cubes: Vec::new(),
                lines: Vec::new(),
            }],
        };
        let written = serde_json::to_value(&update).unwrap();
        for key in written["entities"][0].as_object().unwrap().keys() {
            assert!(entity.get(key).is_some(), "{key}");
        }
        for key in [
            "pose",
            "thickness",
            "scale_invariant",
            "points",
            "color",
            "type",
        ] {
            assert!(
                entity["lines"]["items"]["properties"].get(key).is_some(),
                "{key}"
            );
        }
    }
}
