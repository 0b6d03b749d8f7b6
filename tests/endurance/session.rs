//! Endurance of the 10 Hz loop: resident memory stays flat over 10^5 frames of 100 agents that
//! keep coming and going (new ids all the time), with the scenes of a pair built every frame
//! and the network run every 10^4 frames (its pair seen for hundreds of frames then). In its own test binary, so that no other test's
//! threads or allocations share the measured process.

use jam::Predictor;
use jam::scene::HdMap;
use jam::scene::input::{Lane, MapPoint};
use jam::session::{Frame, Object, Session, SessionOptions};
use std::sync::Arc;
use std::time::Instant;

/// Resident memory in kB (`VmRSS`).
fn rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .expect("VmRSS");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Ten parallel straight lanes 4 m apart, 400 m long, points every 0.5 m.
fn map() -> HdMap {
    let lanes = (0..10)
        .map(|k| Lane {
            id: k,
            lane_type: 2,
            speed_limit_mph: 30.0,
            polyline: (0..800)
                .map(|i| MapPoint {
                    x: i as f64 * 0.5 - 200.0,
                    y: k as f64 * 4.0,
                    z: 0.0,
                })
                .collect(),
            ..Lane::default()
        })
        .collect();
    HdMap {
        lanes,
        ..HdMap::default()
    }
}

/// Frame `n`: 100 agents on the lanes; agent slot j has id `j + 100·generation`, a generation
/// lasting 500 frames (shifted per slot), so ids keep changing.
fn frame(n: u64) -> Frame {
    let objects = (0..100u64)
        .map(|j| {
            let generation = (n + j * 5) / 500;
            let age = (n + j * 5) % 500;
            Object {
                id: (j + 100 * generation) as i64,
                object_type: 1,
                x: -150.0 + (j % 10) as f64 * 25.0 + age as f64 * 0.5,
                y: (j / 10) as f64 * 4.0,
                z: 0.0,
                heading: 0.0,
                vx: 5.0,
                vy: 0.0,
                length: 4.5,
                width: 2.0,
                height: 1.6,
            }
        })
        .collect();
    Frame {
        time: n as f64 * 0.1,
        objects,
        signals: Vec::new(),
    }
}

#[test]
#[ignore = "slow check (endurance, about 40 s): run by .ci/run, or cargo test --release --test endurance -- --ignored --skip memory_stays_flat_over_10000_predictions"]
fn memory_stays_flat_over_100_000_frames() {
    let _alone = crate::alone();
    let predictor = Arc::new(
        Predictor::load(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/weights/jam_paper_f16.safetensors"
            ),
            &candle_core::Device::Cpu,
        )
        .unwrap(),
    );
    let mut session = Session::new(predictor, &map(), SessionOptions::default()).unwrap();
    let pair_of = |n: u64| {
        let f = frame(n);
        (f.objects[50].id, f.objects[51].id)
    };
    let run = |session: &mut Session, frames: std::ops::Range<u64>| {
        for n in frames {
            session.observe(&frame(n)).unwrap();
            let pair = pair_of(n);
            if n % 10_000 == 1_000 {
                let out = session.predict(&[pair]).unwrap();
                assert!(
                    out.pairs[0].modes().is_some(),
                    "frame {n}: {:?}",
                    out.pairs[0].fallback()
                );
            } else {
                std::hint::black_box(session.scenes(&[pair]).unwrap());
            }
            assert!(session.agents().len() <= 100 * 11);
        }
    };
    // Warm-up: every generation change and a prediction have happened once.
    run(&mut session, 0..2_000);
    let before = rss_kb();
    let start = Instant::now();
    run(&mut session, 2_000..102_000);
    let took = start.elapsed();
    let growth = rss_kb() as i64 - before as i64;
    println!(
        "100 000 frames of 100 agents: RSS growth {growth} kB, {:.1} µs per frame (observe + \
         one pair's scenes; the network every 10^4 frames)",
        took.as_secs_f64() * 1e6 / 100_000.0
    );
    // The held agents stay bounded (at most the last 11 frames' ids).
    assert!(session.agents().len() <= 100 * 11);
    assert!(
        growth < 16 * 1024,
        "RSS grew by {growth} kB over 10^5 frames"
    );
}
