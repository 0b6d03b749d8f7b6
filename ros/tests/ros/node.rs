//! The node against the session it wraps: messages built from tracks, their meaning by ROS
//! conventions (written here), and the node's answers compared with a `Session` fed those
//! frames.

use jam::scene::map_index::MapIndex;
use jam::session::{
    AroundPolicy, Frame, FramePrediction, Object, PairOutcome, Session, SessionOptions,
};
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use jam_ros::msg::*;
use jam_ros::node::{Cycle, EGO_ID, Node, NodeOptions, PathSource, SESSION_NAME};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn predictor() -> Arc<jam::Predictor> {
    static P: OnceLock<Arc<jam::Predictor>> = OnceLock::new();
    P.get_or_init(|| {
        let path = root().join("weights/jam_paper_f16.safetensors");
        Arc::new(jam::Predictor::load(&path, &candle_core::Device::Cpu).expect("shipped weights"))
    })
    .clone()
}

/// The INTERACTION test map (origin 0, 0), indexed.
pub fn map_index() -> Arc<MapIndex> {
    static M: OnceLock<Arc<MapIndex>> = OnceLock::new();
    M.get_or_init(|| {
        let path = root().join("tests/data/lanelet2/interaction_test_map.osm");
        let origin = GeoOrigin::parse("0,0").unwrap();
        let l2 = Lanelet2Map::read(&path, Some(origin)).expect("test map");
        Arc::new(Session::index_map(&l2.map, "test").expect("index"))
    })
    .clone()
}

/// The INTERACTION test tracks (two cars, 10 Hz, 10 s; car 2 from 3.1 s on).
pub fn frames() -> Vec<Frame> {
    let path = root().join("tests/data/lanelet2/interaction_test_vehicle_tracks_000.csv");
    jam::sources::interaction::read_tracks(&[path]).expect("test tracks")
}

const T0: i64 = 1_700_000_000;

/// A stamp `t` seconds after T0 (t ≥ 0).
pub fn stamp(t: f64) -> Time {
    let ns = (t * 1e9).round() as i64;
    Time {
        sec: (T0 + ns.div_euclid(1_000_000_000)) as i32,
        nanosec: ns.rem_euclid(1_000_000_000) as u32,
    }
}

pub fn uuid_of(id: i64) -> Uuid {
    let mut uuid = [0u8; 16];
    uuid[..8].copy_from_slice(&id.to_le_bytes());
    uuid[15] = 0xa5;
    Uuid { uuid }
}

/// ROS's pose of an object: centre, yaw-only quaternion.
fn pose_of(o: &Object) -> Pose {
    let h = o.heading as f64;
    Pose {
        position: Point {
            x: o.x,
            y: o.y,
            z: o.z,
        },
        orientation: Quaternion {
            x: 0.0,
            y: 0.0,
            z: (h / 2.0).sin(),
            w: (h / 2.0).cos(),
        },
    }
}

/// ROS's twist of an object: its map velocity in its own frame.
fn twist_of(o: &Object) -> Twist {
    let h = o.heading as f64;
    let (vx, vy) = (o.vx as f64, o.vy as f64);
    Twist {
        linear: Vector3 {
            x: h.cos() * vx + h.sin() * vy,
            y: -h.sin() * vx + h.cos() * vy,
            z: 0.0,
        },
        angular: Vector3::default(),
    }
}

pub fn tracked_object(o: &Object, label: u8) -> TrackedObject {
    TrackedObject {
        object_id: uuid_of(o.id),
        existence_probability: 0.9,
        classification: vec![ObjectClassification {
            label,
            probability: 1.0,
        }],
        kinematics: TrackedObjectKinematics {
            pose_with_covariance: PoseWithCovariance {
                pose: pose_of(o),
                covariance: std::array::from_fn(|i| i as f64 * 0.01),
            },
            twist_with_covariance: TwistWithCovariance {
                twist: twist_of(o),
                covariance: [0.0; 36],
            },
            orientation_availability: TrackedObjectKinematics::AVAILABLE,
            ..TrackedObjectKinematics::default()
        },
        shape: Shape {
            type_: Shape::BOUNDING_BOX,
            footprint: Polygon::default(),
            dimensions: Vector3 {
                x: o.length as f64,
                y: o.width as f64,
                z: o.height as f64,
            },
        },
    }
}

/// The messages of `frame` at stamp time `t`: every object but `ego` tracked, `ego` as
/// odometry.
pub fn messages(frame: &Frame, t: f64, ego: Option<i64>) -> (TrackedObjects, Option<Odometry>) {
    let header = Header {
        stamp: stamp(t),
        frame_id: "map".into(),
    };
    let objects = frame
        .objects
        .iter()
        .filter(|o| Some(o.id) != ego)
        .map(|o| tracked_object(o, ObjectClassification::CAR))
        .collect();
    let odometry = ego
        .and_then(|id| frame.objects.iter().find(|o| o.id == id))
        .map(|o| Odometry {
            header: header.clone(),
            child_frame_id: "base_link".into(),
            pose: PoseWithCovariance {
                pose: pose_of(o),
                ..PoseWithCovariance::default()
            },
            twist: TwistWithCovariance {
                twist: twist_of(o),
                ..TwistWithCovariance::default()
            },
        });
    (TrackedObjects { header, objects }, odometry)
}

/// What the messages mean by ROS conventions, as a session frame: yaw of the quaternion,
/// twist rotated into the map frame; `ids` gives track ids to UUIDs in order of appearance
/// from 1 on, the ego is EGO_ID with the node's default box.
pub fn meaning(
    tracked: &TrackedObjects,
    odometry: Option<&Odometry>,
    ids: &mut HashMap<Uuid, i64>,
) -> Frame {
    let object = |id: i64, object_type: i32, pose: &Pose, twist: &Twist, dims: [f32; 3]| {
        let q = pose.orientation;
        let yaw =
            (2.0 * (q.w * q.z + q.x * q.y)).atan2(q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
        let (lx, ly) = (twist.linear.x, twist.linear.y);
        Object {
            id,
            object_type,
            x: pose.position.x,
            y: pose.position.y,
            z: pose.position.z,
            heading: yaw as f32,
            vx: (yaw.cos() * lx - yaw.sin() * ly) as f32,
            vy: (yaw.sin() * lx + yaw.cos() * ly) as f32,
            length: dims[0],
            width: dims[1],
            height: dims[2],
        }
    };
    let mut objects: Vec<Object> = tracked
        .objects
        .iter()
        .map(|o| {
            let next = ids.len() as i64 + 1;
            let id = *ids.entry(o.object_id).or_insert(next);
            let d = o.shape.dimensions;
            let k = &o.kinematics;
            object(
                id,
                1,
                &k.pose_with_covariance.pose,
                &k.twist_with_covariance.twist,
                [d.x as f32, d.y as f32, d.z as f32],
            )
        })
        .collect();
    if let Some(odo) = odometry {
        let dims = NodeOptions::default().ego_box;
        objects.push(object(EGO_ID, 1, &odo.pose.pose, &odo.twist.twist, dims));
    }
    Frame {
        time: tracked.header.stamp.sec as f64 + tracked.header.stamp.nanosec as f64 * 1e-9,
        objects,
        signals: Vec::new(),
    }
}

fn no_deadline() -> NodeOptions {
    NodeOptions {
        deadline: None,
        ..NodeOptions::default()
    }
}

/// Checks a cycle against the session's prediction of the same frame: every object, with
/// the modes of its first pair as paths or one constant-velocity path. Returns the number of
/// objects predicted by the network.
fn check_against(cycle: &Cycle, tracked: &TrackedObjects, expected: &FramePrediction) -> usize {
    assert_eq!(cycle.output.header.stamp, tracked.header.stamp);
    assert_eq!(cycle.output.header.frame_id, "map");
    assert_eq!(cycle.output.objects.len(), tracked.objects.len());
    let mut network = 0;
    for (k, (out, inp)) in cycle
        .output
        .objects
        .iter()
        .zip(&tracked.objects)
        .enumerate()
    {
        assert_eq!(out.object_id, inp.object_id);
        let id = cycle.track_ids[k];
        let pair = expected.pairs.iter().find(|p| p.track_ids.contains(&id));
        let paths = &out.kinematics.predicted_paths;
        let now = inp.kinematics.pose_with_covariance.pose;
        for p in paths {
            assert_eq!(p.path.len(), 81);
            assert_eq!(p.path[0], now, "a path starts at the current pose");
            assert_eq!((p.time_step.sec, p.time_step.nanosec), (0, 100_000_000));
        }
        match pair.map(|p| (&p.outcome, p.track_ids)) {
            Some((PairOutcome::Predicted(modes), ids)) => {
                network += 1;
                let agent = ids.iter().position(|&i| i == id).unwrap();
                assert!(matches!(cycle.sources[k], PathSource::Network { .. }));
                assert_eq!(paths.len(), modes.modes.len());
                for (p, m) in paths.iter().zip(&modes.modes) {
                    assert_eq!(p.confidence, m.probability);
                    let global = m.agents[agent].global.as_ref().unwrap();
                    for (pose, q) in p.path[1..].iter().zip(global) {
                        assert_eq!(pose.position.x, q.x as f64);
                        assert_eq!(pose.position.y, q.y as f64);
                        let h = q.heading as f64;
                        assert_eq!(pose.orientation.z, (h / 2.0).sin());
                        assert_eq!(pose.orientation.w, (h / 2.0).cos());
                    }
                }
            }
            _ => {
                assert!(matches!(
                    cycle.sources[k],
                    PathSource::ConstantVelocity { .. }
                ));
                assert_eq!(paths.len(), 1);
                assert_eq!(paths[0].confidence, 1.0);
            }
        }
    }
    network
}

/// Runs the node and a session over the same frames at stamps `times`, comparing each cycle.
fn node_equals_session(times: &[f64], ego: Option<i64>, k: usize) -> usize {
    let frames = frames();
    let mut node = Node::new(predictor(), map_index(), NodeOptions { k, ..no_deadline() }).unwrap();
    let mut session = Session::with_index(
        predictor(),
        map_index(),
        SessionOptions {
            name: SESSION_NAME.into(),
            ..SessionOptions::default()
        },
    )
    .unwrap();
    let mut ids = HashMap::new();
    let mut network = 0;
    for (frame, &t) in frames.iter().zip(times) {
        let (tracked, odometry) = messages(frame, t, ego);
        if let Some(o) = &odometry {
            assert!(node.on_odometry(o).is_empty());
        }
        let cycle = node.on_tracked(&tracked);
        assert!(cycle.warnings.is_empty(), "{:?}", cycle.warnings);
        assert!(!cycle.re_anchored, "on-grid stamps never re-anchor");
        let expected_frame = meaning(&tracked, odometry.as_ref(), &mut ids);
        session.observe(&expected_frame).unwrap();
        let expected = match ego {
            Some(_) => session
                .predict_around(
                    EGO_ID,
                    &AroundPolicy {
                        k,
                        ..AroundPolicy::default()
                    },
                )
                .unwrap(),
            None => {
                // The node's rule without an ego: full-history nearest pairs, closest first.
                let full: Vec<(i64, [f64; 2])> = session
                    .agents()
                    .into_iter()
                    .filter(|(id, t, s)| {
                        s.valid && (1..=3).contains(t) && session.observed_steps(*id) == Some(11)
                    })
                    .map(|(id, _, s)| (id, [s.x, s.y]))
                    .collect();
                let pairs = jam::sources::interaction::nearest_pairs(&full);
                session.predict(&pairs[..pairs.len().min(k)]).unwrap()
            }
        };
        let prediction = cycle
            .prediction
            .as_ref()
            .expect("the session took the frame");
        assert!(
            prediction.pairs == expected.pairs,
            "at {t} s the node's pairs differ from the session's"
        );
        network += check_against(&cycle, &tracked, &expected);
    }
    network
}

#[test]
fn on_grid_stamps_give_the_sessions_predictions_with_an_ego() {
    // Car 1 is the ego (odometry), car 2 is tracked from 3.1 s on: from its second frame on
    // the network predicts it with the ego.
    let times: Vec<f64> = (0..100).map(|k| 0.1 * k as f64).collect();
    let network = node_equals_session(&times, Some(1), 4);
    assert!(network >= 60, "{network} cycles predicted by the network");
}

#[test]
fn jittered_stamps_within_the_grid_tolerance_give_the_sessions_predictions() {
    // Up to ±19 ms of deterministic jitter about the grid of the first stamp: still on the
    // session's grid (±20 ms).
    let jitter = |k: usize| match k {
        0 => 0.0,
        _ => 0.019 * ((k * 7 % 5) as f64 - 2.0) / 2.0,
    };
    let times: Vec<f64> = (0..60).map(|k| 0.1 * k as f64 + jitter(k)).collect();
    let network = node_equals_session(&times, Some(1), 1);
    assert!(network >= 20, "{network}");
}

#[test]
fn without_an_ego_pairs_among_the_tracked_objects() {
    // Both cars tracked, no odometry: once both have 11 steps (car 2 from 4.1 s), they are
    // paired with each other and both predicted by the network.
    let times: Vec<f64> = (0..60).map(|k| 0.1 * k as f64).collect();
    let network = node_equals_session(&times, None, 4);
    assert_eq!(network, 2 * (60 - 40), "both cars, from frame 41 on");
}

/// Every object of `tracked` is answered, with its UUID, in order.
fn answers_every_object(cycle: &Cycle, tracked: &TrackedObjects) {
    assert_eq!(cycle.output.header.stamp, tracked.header.stamp);
    let got: Vec<Uuid> = cycle.output.objects.iter().map(|o| o.object_id).collect();
    let want: Vec<Uuid> = tracked.objects.iter().map(|o| o.object_id).collect();
    assert_eq!(got, want);
    assert_eq!(cycle.sources.len(), want.len());
}

#[test]
fn stamps_off_the_grid_never_stall_the_node() {
    // A 130 ms period (7.7 Hz) and a 98 ms one (drifting 2 ms a frame): every cycle answers
    // every object without a warning, off-grid stamps re-anchor the grid, and the network
    // keeps predicting the pair.
    for period in [0.13, 0.098] {
        let frames = frames();
        let mut node = Node::new(predictor(), map_index(), no_deadline()).unwrap();
        let (mut re_anchored, mut network) = (0, 0);
        for (k, frame) in frames.iter().enumerate().skip(30).take(40) {
            let (tracked, odometry) = messages(frame, 5.0 + k as f64 * period, Some(1));
            node.on_odometry(odometry.as_ref().unwrap());
            let cycle = node.on_tracked(&tracked);
            assert!(cycle.warnings.is_empty(), "{:?}", cycle.warnings);
            answers_every_object(&cycle, &tracked);
            re_anchored += cycle.re_anchored as usize;
            network += cycle
                .sources
                .iter()
                .filter(|s| matches!(s, PathSource::Network { .. }))
                .count();
        }
        assert!(re_anchored > 0, "period {period}: no re-anchor");
        assert!(
            network >= 30,
            "period {period}: {network} network answers of 40"
        );
    }
}

fn cycle_of(node: &mut Node, objects: Vec<TrackedObject>, t: f64) -> (Cycle, TrackedObjects) {
    let tracked = TrackedObjects {
        header: Header {
            stamp: stamp(t),
            frame_id: "map".into(),
        },
        objects,
    };
    (node.on_tracked(&tracked), tracked)
}

fn car(id: i64, x: f64) -> TrackedObject {
    tracked_object(
        &Object {
            id,
            object_type: 1,
            x,
            y: 2.5,
            vx: 10.0,
            length: 4.0,
            width: 1.8,
            height: 1.5,
            ..Object::default()
        },
        ObjectClassification::CAR,
    )
}

#[test]
fn hostile_messages_are_warned_and_still_answered() {
    let mut node = Node::new(predictor(), map_index(), no_deadline()).unwrap();
    for k in 0..12 {
        let (cycle, tracked) = cycle_of(
            &mut node,
            vec![car(1, k as f64), car(2, 20.0 + k as f64)],
            k as f64 * 0.1,
        );
        assert!(cycle.warnings.is_empty());
        answers_every_object(&cycle, &tracked);
    }
    let t = 1.2;
    let warned = |cycle: &Cycle, what: &str| {
        assert!(
            cycle.warnings.iter().any(|w| w.contains(what)),
            "no warning with `{what}`: {:?}",
            cycle.warnings
        );
    };

    // A duplicated UUID: both answered, the second at constant velocity.
    let (cycle, tracked) = cycle_of(&mut node, vec![car(1, 12.0), car(2, 32.0), car(2, 40.0)], t);
    warned(&cycle, "repeats the UUID of object 1");
    answers_every_object(&cycle, &tracked);
    assert!(matches!(
        cycle.sources[2],
        PathSource::ConstantVelocity { .. }
    ));
    assert_eq!(cycle.output.objects[2].kinematics.predicted_paths.len(), 1);

    // A NaN position: answered with no path; a zero quaternion: standing still; a negative
    // box: constant velocity, out of the session.
    let mut nan = car(3, 0.0);
    nan.kinematics.pose_with_covariance.pose.position.x = f64::NAN;
    let mut zero_q = car(4, 5.0);
    zero_q.kinematics.pose_with_covariance.pose.orientation = Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 0.0,
    };
    let mut bad_box = car(5, 8.0);
    bad_box.shape.dimensions.y = -1.0;
    let (cycle, tracked) = cycle_of(
        &mut node,
        vec![car(1, 13.0), car(2, 33.0), nan, zero_q, bad_box],
        t + 0.1,
    );
    warned(&cycle, "is not finite");
    warned(&cycle, "zero or non-finite quaternion");
    warned(&cycle, "negative or not finite");
    answers_every_object(&cycle, &tracked);
    let paths = |i: usize| &cycle.output.objects[i].kinematics.predicted_paths;
    assert!(paths(2).is_empty(), "no path from a NaN position");
    assert_eq!(paths(3).len(), 1);
    let still = &paths(3)[0].path;
    assert!(still.iter().all(|p| *p == still[0]), "standing still");
    assert_eq!(paths(4).len(), 1);
    assert!(
        paths(0).len() > 1 || paths(1).len() > 1,
        "the good pair is still predicted"
    );

    // A stamp going backwards: warned, the history restarts, every object answered (at
    // constant velocity: one frame of history).
    let (cycle, tracked) = cycle_of(&mut node, vec![car(1, 14.0), car(2, 34.0)], t - 0.5);
    warned(&cycle, "is not after the previous");
    answers_every_object(&cycle, &tracked);
    assert!(
        cycle
            .sources
            .iter()
            .all(|s| matches!(s, PathSource::ConstantVelocity { .. }))
    );
    // ... and it predicts again from there.
    let mut network = 0;
    for k in 1..=11 {
        let (cycle, _) = cycle_of(
            &mut node,
            vec![car(1, 14.0 + k as f64), car(2, 34.0 + k as f64)],
            t - 0.5 + 0.1 * k as f64,
        );
        assert!(cycle.warnings.is_empty(), "{:?}", cycle.warnings);
        network += cycle
            .sources
            .iter()
            .filter(|s| matches!(s, PathSource::Network { .. }))
            .count();
    }
    assert!(network > 0);

    // More objects than the session takes: warned, every one answered.
    let many: Vec<TrackedObject> = (0..1000).map(|i| car(100 + i, i as f64 * 0.3)).collect();
    let (cycle, tracked) = cycle_of(&mut node, many, t + 1.0);
    warned(&cycle, "MAX_FRAME_OBJECTS");
    answers_every_object(&cycle, &tracked);

    // Odometry with a NaN twist is refused with a warning.
    let mut odo = Odometry::default();
    odo.twist.twist.linear.x = f64::NAN;
    assert!(node.on_odometry(&odo)[0].contains("twist"));
}

#[test]
fn options_are_checked() {
    for bad in [
        NodeOptions {
            k: 0,
            ..NodeOptions::default()
        },
        NodeOptions {
            max_batch: 0,
            ..NodeOptions::default()
        },
        NodeOptions {
            ego_box: [f32::NAN, 1.0, 1.0],
            ..NodeOptions::default()
        },
    ] {
        assert!(Node::new(predictor(), map_index(), bad).is_err());
    }
}

#[test]
fn only_vehicles_pedestrians_and_cyclists_are_partners() {
    // The ego at x = 0 with an animal beside it and a car 30 m ahead: with k = 1 the car is
    // the partner (the model predicts no "other" agent), the animal goes at constant velocity.
    let mut node = Node::new(
        predictor(),
        map_index(),
        NodeOptions {
            k: 1,
            ..no_deadline()
        },
    )
    .unwrap();
    let mut last = None;
    for k in 0..12 {
        let t = k as f64 * 0.1;
        let x = k as f64;
        let mut animal = car(7, x);
        animal.classification[0].label = ObjectClassification::ANIMAL;
        animal.kinematics.pose_with_covariance.pose.position.y = 5.5;
        let tracked = TrackedObjects {
            header: Header {
                stamp: stamp(t),
                frame_id: "map".into(),
            },
            objects: vec![animal, car(8, 30.0 + x)],
        };
        let ego = car(0, x);
        let odometry = Odometry {
            header: tracked.header.clone(),
            child_frame_id: "base_link".into(),
            pose: ego.kinematics.pose_with_covariance,
            twist: ego.kinematics.twist_with_covariance,
        };
        assert!(node.on_odometry(&odometry).is_empty());
        last = Some(node.on_tracked(&tracked));
    }
    let cycle = last.unwrap();
    assert!(cycle.warnings.is_empty(), "{:?}", cycle.warnings);
    assert!(
        matches!(&cycle.sources[0], PathSource::ConstantVelocity { reason } if reason == "not paired")
    );
    assert!(matches!(
        cycle.sources[1],
        PathSource::Network { agent: 1, .. }
    ));
}
