//! What the `lanelet2` and `interaction` fuzz targets do with their input, shared by the
//! `cargo fuzz` targets (`fuzz/fuzz_targets/lanelet2.rs`, `fuzz/fuzz_targets/interaction.rs`)
//! and the stable replays (`tests/library/lanelet2.rs`, `tests/library/hostile_lanelet2.rs`).
//! Any bytes are accepted; `Ok` or `Err` is fine, a panic is the bug.
#![allow(dead_code)]

use jam::sources::interaction;
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};

/// A Lanelet2 map from the bytes, with and without an origin; what converts goes through the
/// scene builder's map index, and the bytes are also read as an INTERACTION track file.
pub fn lanelet2(data: &[u8]) {
    for origin in [
        None,
        Some(GeoOrigin {
            lat: 49.0,
            lon: 8.4,
        }),
    ] {
        if let Ok(m) = Lanelet2Map::from_bytes(data, origin, "fuzz") {
            let scenario = m.map.into_scenario("fuzz");
            let _ = jam::scene::SceneBuilder::new(&scenario);
        }
    }
    interaction(data);
}

/// INTERACTION track CSV bytes: the frames, checked as the session checks them, and the
/// scenarios at the first and the last frame's time.
pub fn interaction(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(frames) = interaction::parse_tracks(text, "fuzz") else {
        return;
    };
    for frame in &frames {
        assert!(
            frame.check("fuzz").is_ok(),
            "parse_tracks gave a frame Frame::check refuses"
        );
    }
    for frame in [frames.first(), frames.last()].into_iter().flatten() {
        if let Ok(s) =
            interaction::scenario_at(&jam::scene::HdMap::default(), &frames, frame.time, "fuzz")
        {
            let _ = interaction::full_history_pairs(&s);
        }
    }
}
