//! The node's own work per cycle besides the network, for 100 tracked objects on Lanelet2's
//! Karlsruhe example map (`tests/data/lanelet2/mapping_example.osm`), an ego among them:
//!
//! - `cycle/decode_100`: the TrackedObjects message's CDR bytes → the message;
//! - `cycle/node_100_k4`: the node's cycle with the ego and its 4 partners predicted, timed
//!   without the network (the cycle's own `timing.node + timing.output`: messages → frame,
//!   the session's bookkeeping, pair choice, the 4 scenes, the answer), the network running
//!   but left out of the figure;
//! - `cycle/encode_100`: the PredictedObjects answer → its CDR bytes;
//! - `cycle/host_100_k4`: the three together — the figure to hold under 2 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use jam::session::Session;
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use jam_ros::msg::*;
use jam_ros::node::{Node, NodeOptions};
use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// 100 objects on the map's lane centre lines within about 60 m of a point, moving along
/// them at 8 m/s: their positions `n` cycles (0.1 s each) after the start.
struct Traffic {
    /// Per object: its lane's points and the index it started at.
    objects: Vec<(Vec<[f64; 2]>, usize, u8)>,
}

impl Traffic {
    fn new(map: &jam::scene::HdMap) -> Traffic {
        let centre = map.lanes[map.lanes.len() / 2].polyline[0];
        let mut objects = Vec::new();
        'lanes: for lane in &map.lanes {
            let pts: Vec<[f64; 2]> = lane.polyline.iter().map(|p| [p.x, p.y]).collect();
            for start in (0..pts.len()).step_by(12) {
                let [x, y] = pts[start];
                if (x - centre.x).hypot(y - centre.y) < 60.0 {
                    let label = match objects.len() % 10 {
                        0 => ObjectClassification::PEDESTRIAN,
                        1 => ObjectClassification::BICYCLE,
                        _ => ObjectClassification::CAR,
                    };
                    objects.push((pts.clone(), start, label));
                    if objects.len() == 101 {
                        break 'lanes;
                    }
                }
            }
        }
        assert_eq!(objects.len(), 101, "not enough lane points near the centre");
        Traffic { objects }
    }

    /// Object `i`'s pose and speed `n` cycles on (0.8 m per cycle along its lane, 0.5 m
    /// points; it stops at the lane's end).
    fn pose(&self, i: usize, n: usize) -> (Pose, f64) {
        let (pts, start, _) = &self.objects[i];
        let k = (start + n * 8 / 5).min(pts.len() - 2);
        let [x, y] = pts[k];
        let [x1, y1] = pts[k + 1];
        let h = (y1 - y).atan2(x1 - x);
        let speed = if start + n * 8 / 5 < pts.len() - 2 {
            8.0
        } else {
            0.0
        };
        let pose = Pose {
            position: Point { x, y, z: 0.0 },
            orientation: jam_ros::node::quaternion_of_yaw(h),
        };
        (pose, speed)
    }

    fn messages(&self, n: usize) -> (TrackedObjects, Odometry) {
        let header = Header {
            stamp: Time {
                sec: 1_700_000_000 + (n / 10) as i32,
                nanosec: (n % 10) as u32 * 100_000_000,
            },
            frame_id: "map".into(),
        };
        let objects = (1..self.objects.len())
            .map(|i| {
                let (pose, speed) = self.pose(i, n);
                let mut uuid = [0u8; 16];
                uuid[0] = i as u8;
                let mut o = TrackedObject {
                    object_id: Uuid { uuid },
                    existence_probability: 1.0,
                    classification: vec![ObjectClassification {
                        label: self.objects[i].2,
                        probability: 1.0,
                    }],
                    ..TrackedObject::default()
                };
                o.kinematics.pose_with_covariance.pose = pose;
                o.kinematics.twist_with_covariance.twist.linear.x = speed;
                o.shape.dimensions = Vector3 {
                    x: 4.5,
                    y: 1.9,
                    z: 1.6,
                };
                o
            })
            .collect();
        let (pose, speed) = self.pose(0, n);
        let mut odometry = Odometry {
            header: header.clone(),
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        odometry.pose.pose = pose;
        odometry.twist.twist.linear.x = speed;
        (TrackedObjects { header, objects }, odometry)
    }
}

fn bench(c: &mut Criterion) {
    let map = Lanelet2Map::read(
        root().join("tests/data/lanelet2/mapping_example.osm"),
        Some(GeoOrigin {
            lat: 49.0,
            lon: 8.4,
        }),
    )
    .expect("the Karlsruhe map")
    .map;
    let traffic = Traffic::new(&map);
    let index = Arc::new(Session::index_map(&map, "karlsruhe").expect("index"));
    let predictor = Arc::new(
        jam::Predictor::load(
            root().join("weights/jam_paper_f16.safetensors"),
            &candle_core::Device::Cpu,
        )
        .expect("weights"),
    );
    let options = NodeOptions {
        k: 4,
        deadline: None,
        ..NodeOptions::default()
    };
    let mut node = Node::new(predictor, index, options).expect("node");
    // The history: 11 cycles before the measured ones.
    let mut n = 0;
    for _ in 0..11 {
        let (tracked, odometry) = traffic.messages(n);
        node.on_odometry(&odometry);
        node.on_tracked(&tracked);
        n += 1;
    }
    let (tracked, _) = traffic.messages(n);
    let bytes = tracked.to_cdr();
    let answer = node
        .on_tracked(&TrackedObjects::from_cdr(&bytes).unwrap())
        .output;
    n += 1;
    let mut group = c.benchmark_group("cycle");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(10));
    group.bench_function("decode_100", |b| {
        b.iter(|| TrackedObjects::from_cdr(black_box(&bytes)).unwrap())
    });
    group.bench_function("encode_100", |b| b.iter(|| black_box(&answer).to_cdr()));
    let mut cycle = |host_only: bool, iters: u64| {
        let mut total = Duration::ZERO;
        for _ in 0..iters {
            let (tracked, odometry) = traffic.messages(n);
            n += 1;
            let bytes = tracked.to_cdr();
            let odometry_bytes = odometry.to_cdr();
            let start = Instant::now();
            let message = TrackedObjects::from_cdr(&bytes).unwrap();
            node.on_odometry(&Odometry::from_cdr(&odometry_bytes).unwrap());
            let decode = start.elapsed();
            let out = node.on_tracked(&message);
            let start = Instant::now();
            black_box(out.output.to_cdr());
            let encode = start.elapsed();
            assert!(
                out.prediction.as_ref().is_some_and(|p| p.pairs.len() == 4),
                "four pairs around the ego: {:?} {:?}",
                out.prediction.as_ref().map(|p| p.pairs.len()),
                out.warnings
            );
            total += out.timing.node + out.timing.output;
            if host_only {
                total += decode + encode;
            }
        }
        total
    };
    group.bench_function("node_100_k4", |b| {
        b.iter_custom(|iters| cycle(false, iters))
    });
    group.bench_function("host_100_k4", |b| b.iter_custom(|iters| cycle(true, iters)));
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
