//! What the `lanelet2` fuzz target does with its input, shared by the `cargo fuzz` target
//! (`fuzz/fuzz_targets/lanelet2.rs`) and the stable replay in `tests/lanelet2.rs`. Any bytes are
//! accepted; `Ok` or `Err` is fine, a panic is the bug.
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
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(frames) = interaction::parse_tracks(text, "fuzz")
        && let Some(last) = frames.last()
    {
        let _ = interaction::scenario_at(&jam::scene::HdMap::default(), &frames, last.time, "fuzz");
    }
}
