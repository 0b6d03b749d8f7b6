//! Endurance of the node, in a binary of its own (it measures the resident memory of the
//! whole process, so no other test may run beside it): 10^5 cycles of 100 tracked objects
//! that keep coming and going (new UUIDs all the time), jittered stamps that re-anchor the
//! grid now and then, each message encoded and decoded as on the wire, with the network run
//! for the closest pair every 10^4 cycles. Among the slow checks: ignored by the default
//! `cargo test`, run by `.ci/run` every time.

use jam::scene::HdMap;
use jam::session::Session;
use jam_ros::msg::*;
use jam_ros::node::{Node, NodeOptions};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Resident memory in kB (`VmRSS`).
fn rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .expect("VmRSS");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// The INTERACTION test map: a straight two-lane road (origin 0, 0).
fn map() -> HdMap {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/lanelet2/interaction_test_map.osm");
    let origin = jam::sources::lanelet2::GeoOrigin::parse("0,0").unwrap();
    jam::sources::lanelet2::Lanelet2Map::read(&path, Some(origin))
        .unwrap()
        .map
}

fn header(n: u64) -> Header {
    // 10 Hz with up to ±25 ms of jitter: some stamps fall off the ±20 ms grid.
    let jitter_ms = ((n * 37) % 51) as i64 - 25;
    let ns = n as i64 * 100_000_000 + jitter_ms * 1_000_000 + 1_000_000_000;
    Header {
        stamp: Time {
            sec: (1_700_000_000 + ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        },
        frame_id: "map".into(),
    }
}

/// Cycle `n`: 100 objects on the lanes; slot j's UUID changes every 500 cycles (shifted per
/// slot).
fn tracked(n: u64) -> TrackedObjects {
    let objects = (0..100u64)
        .map(|j| {
            let generation = (n + j * 5) / 500;
            let age = (n + j * 5) % 500;
            let mut uuid = [0u8; 16];
            uuid[..8].copy_from_slice(&(j + 100 * generation).to_le_bytes());
            let mut o = TrackedObject {
                object_id: Uuid { uuid },
                existence_probability: 1.0,
                classification: vec![ObjectClassification {
                    label: ObjectClassification::CAR,
                    probability: 1.0,
                }],
                ..TrackedObject::default()
            };
            let pose = &mut o.kinematics.pose_with_covariance.pose;
            pose.position.x = -150.0 + (j % 10) as f64 * 25.0 + age as f64 * 0.5;
            pose.position.y = (j / 10) as f64 * 4.0;
            o.kinematics.twist_with_covariance.twist.linear.x = 5.0;
            o.shape.dimensions = Vector3 {
                x: 4.5,
                y: 2.0,
                z: 1.6,
            };
            o
        })
        .collect();
    TrackedObjects {
        header: header(n),
        objects,
    }
}

#[test]
#[ignore = "slow check (endurance, about a minute): run by .ci/run, or cargo test --release -p jam-ros --test endurance -- --ignored"]
fn memory_stays_flat_over_100_000_cycles() {
    let weights =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../weights/jam_paper_f16.safetensors");
    let predictor =
        Arc::new(jam::Predictor::load(&weights, &candle_core::Device::Cpu).expect("weights"));
    let index = Arc::new(Session::index_map(&map(), "endurance").unwrap());
    let options = NodeOptions {
        k: 1,
        deadline: Some(Duration::ZERO),
        ..NodeOptions::default()
    };
    let mut node = Node::new(predictor, index, options).unwrap();
    node.warm_up().unwrap();
    let start = Instant::now();
    let mut rss = Vec::new();
    let mut network_cycles = 0;
    for n in 0..100_000u64 {
        let bytes = tracked(n).to_cdr();
        let message = TrackedObjects::from_cdr(&bytes).unwrap();
        // Every 10^4 cycles the network predicts (no deadline); otherwise the deadline
        // leaves no time and every pair falls back.
        let with_network = n % 10_000 == 9_999;
        node.set_deadline((!with_network).then_some(Duration::ZERO));
        let cycle = node.on_tracked(&message);
        network_cycles += cycle
            .sources
            .iter()
            .any(|s| matches!(s, jam_ros::node::PathSource::Network { .. }))
            as u32;
        assert_eq!(cycle.output.objects.len(), 100);
        let out = cycle.output.to_cdr();
        assert!(PredictedObjects::from_cdr(&out).is_ok());
        if n % 10_000 == 0 {
            rss.push(rss_kb());
        }
    }
    rss.push(rss_kb());
    assert!(
        network_cycles >= 9,
        "{network_cycles} cycles with the network"
    );
    eprintln!(
        "10^5 cycles in {:.1} s ({network_cycles} with the network); RSS every 10^4 cycles (kB): {rss:?}",
        start.elapsed().as_secs_f64()
    );
    // After the first 10^4 cycles (allocator pools warm), memory stays within 8 MB.
    let settled = rss[1];
    let max = *rss[1..].iter().max().unwrap();
    assert!(
        max <= settled + 8 * 1024,
        "RSS grew from {settled} kB to {max} kB: {rss:?}"
    );
}
