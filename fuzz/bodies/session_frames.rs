//! The body of the `session_frames` fuzz target, shared with its stable replay test
//! (`tests/library/hostile_readers.rs`, which includes this file), so both run the same code.
//! Arbitrary bytes become a short sequence of frames fed to a [`Session`] on a small map; any
//! outcome but a panic is fine (errors are expected).

#![allow(dead_code)]

use jam::Predictor;
use jam::scene::input::{Lane, MapPoint, TrafficSignal};
use jam::scene::{Frame, HdMap, Object};
use jam::session::{AroundPolicy, Session, SessionOptions};
use std::sync::{Arc, OnceLock};

/// Most frames made from one input.
const FRAMES: usize = 16;
/// Most objects per frame.
const OBJECTS: usize = 8;
/// Most signal states per frame.
const SIGNALS: usize = 2;

/// The shipped paper weights, loaded once (`None` when they are not there: nothing is run).
fn predictor() -> Option<Arc<Predictor>> {
    static PREDICTOR: OnceLock<Option<Arc<Predictor>>> = OnceLock::new();
    PREDICTOR
        .get_or_init(|| {
            // The fuzz crate's directory is `fuzz/`, the library's the repository root.
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
            let path = ["../weights", "weights"]
                .map(|w| dir.join(w).join("jam_paper_f16.safetensors"))
                .into_iter()
                .find(|p| p.exists())?;
            Predictor::load(&path, &candle_core::Device::Cpu)
                .ok()
                .map(Arc::new)
        })
        .clone()
}

/// Two straight lanes, 40 m long, side by side, points every 0.5 m.
fn map() -> HdMap {
    let lane = |id: i64, y: f64| Lane {
        id,
        lane_type: 2,
        speed_limit_mph: 25.0,
        polyline: (0..=80)
            .map(|i| MapPoint {
                x: f64::from(i) * 0.5,
                y,
                z: 0.0,
            })
            .collect(),
        ..Lane::default()
    };
    HdMap {
        lanes: vec![lane(1, 0.0), lane(2, 3.5)],
        ..HdMap::default()
    }
}

/// Reads the input as little fields, one after another; zeros past the end.
struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl Bytes<'_> {
    fn left(&self) -> bool {
        self.at < self.data.len()
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    fn f32(&mut self) -> f32 {
        f32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    /// A number that is mostly a plausible one (a small value on the map) and sometimes any
    /// bit pattern (NaN, infinities, negatives, huge values).
    fn value(&mut self, scale: f32) -> f32 {
        let tag = self.u8();
        if tag < 32 {
            self.f32()
        } else {
            f32::from(tag) / 255.0 * scale - scale / 4.0
        }
    }
}

/// The frames of `data`: a flag byte, then per frame a time step, an object count and the
/// objects, a signal count and the signals.
fn frames(b: &mut Bytes<'_>) -> Vec<Frame> {
    let mut out = Vec::new();
    let mut time = 0.0f64;
    while b.left() && out.len() < FRAMES {
        let dt = b.u8();
        time += if dt < 8 {
            f64::from(b.f32())
        } else {
            0.1 * f64::from(dt / 64 + 1)
        };
        let n = usize::from(b.u8()) % (OBJECTS + 1);
        let objects = (0..n)
            .map(|_| Object {
                id: i64::from(b.u8() % 12),
                object_type: i32::from(b.u8() % 7),
                x: f64::from(b.value(40.0)),
                y: f64::from(b.value(8.0)),
                z: 0.0,
                heading: b.value(6.3),
                vx: b.value(20.0),
                vy: b.value(4.0),
                length: b.value(6.0),
                width: b.value(2.5),
                height: b.value(2.0),
            })
            .collect();
        let s = usize::from(b.u8()) % (SIGNALS + 1);
        let signals = (0..s)
            .map(|_| TrafficSignal {
                lane: i64::from(b.u8() % 4),
                state: i32::from(b.u8() % 10),
                stop_point: MapPoint {
                    x: f64::from(b.value(40.0)),
                    y: 0.0,
                    z: 0.0,
                },
            })
            .collect();
        out.push(Frame {
            time,
            objects,
            signals,
        });
    }
    out
}

/// `session_frames`: the frames of `data` observed one by one; after each, the pairs around
/// the first object; after the last, when the flag byte asks, a prediction around it (the
/// network runs: kept to one per input).
pub fn session_frames(data: &[u8]) {
    let Some(predictor) = predictor() else {
        return;
    };
    let Ok(mut session) = Session::new(predictor, &map(), SessionOptions::default()) else {
        return;
    };
    let mut b = Bytes { data, at: 0 };
    let flags = b.u8();
    let policy = AroundPolicy {
        k: usize::from(flags % 4),
        max_distance: f64::from(b.value(80.0)),
        horizon: f64::from(b.value(10.0)),
    };
    let mut ego = None;
    for frame in frames(&mut b) {
        if session.observe(&frame).is_err() {
            continue;
        }
        ego = frame.objects.first().map(|o| o.id).or(ego);
        if let Some(ego) = ego {
            let _ = session.pairs_around(ego, &policy);
        }
    }
    if flags & 0x80 != 0
        && let Some(ego) = ego
    {
        let _ = session.predict_around(ego, &policy);
    }
}
