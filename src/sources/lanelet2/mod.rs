//! Lanelet2 maps (OSM XML, as Autoware and the INTERACTION dataset ship them) → [`HdMap`],
//! the map part of a [`crate::scene::ScenarioInput`], read as WOMD's maps read.
//!
//! ```no_run
//! use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
//! let l2 = Lanelet2Map::read("mapping_example.osm", Some(GeoOrigin { lat: 49.0, lon: 8.4 }))?;
//! println!("{} lanes, {} traffic lights", l2.map.lanes.len(), l2.traffic_lights.len());
//! let scenario = l2.map.clone().into_scenario("karlsruhe"); // add tracks, then SceneBuilder
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! # How the file is read
//!
//! Streaming (`quick-xml` events, no DOM); file size, nodes, ways, relations, members, node
//! references, tags and nesting depth are checked against [`crate::limits`] as they are met.
//! An empty file, or an XML file whose root element is not `<osm>`, is an [`Error::Format`]
//! naming the file. A reference to an element that is not in the file (a node of a way, a
//! bound of a lanelet, a regulatory element) is skipped with a warning
//! ([`Lanelet2Map::warnings`]), and so is a member of the wrong kind for its role (a
//! lanelet's `left` that is a node, a regulatory element's `refers` or `ref_line` that is not
//! a way, ...), a member that is its relation itself, a role read once that appears twice
//! (the first is used), a repeated relation id (the first is used; a repeated node or way:
//! the later), and a `<tag>` without `k` or `v`.
//!
//! # Mapping decisions
//!
//! - **Coordinates.** A node's `local_x`/`local_y` (and `ele`) tags when it has them
//!   (Autoware); otherwise its lat/lon projected as Lanelet2's `UtmProjector` does about the
//!   caller's origin (UTM of the origin's zone minus the origin's UTM coordinates; z = `ele`
//!   or 0). A node that needs the origin when none is given is an error. A node is skipped,
//!   with a warning naming it and the value, when its `local_x` or `local_y` is there but not
//!   a finite number (its lat/lon would place it in another frame than its neighbours), when
//!   it has only one of them, or when it needs its lat/lon and they are not finite numbers
//!   or out of range; an `ele` that is not a finite number is warned of and z = 0 is used.
//! - **Bounds** are aligned as Lanelet2's loader does (`geometry::align`); the left bound's
//!   direction is the direction of travel.
//! - **Lanes.** Every lanelet vehicles or bicycles may use becomes a lane: `highway` →
//!   freeway, `road` (and `play_street`, `bus_lane`, `emergency_lane`) → surface street,
//!   `bicycle_lane`, or a road open by its `participant:*` tags to bicycles but not vehicles →
//!   bike lane. `walkway`, `stairs`, `rail`, `tram` lanelets are not lanes; `crosswalk` lanelets
//!   are crosswalks. `location` does not change the type. A lane keeps its lanelet id; a
//!   two-way lanelet (`one_way=no`) gives a second lane for the other direction with the
//!   negated id (bounds swapped, centre line reversed).
//! - **Centre lines**: the lanelet's `centerline` member when present, else the midpoints of
//!   the bounds at equal fractions of their lengths; resampled every 0.5 m at most (WOMD's
//!   spacing).
//! - **Speed limits**: a `speed_limit` regulatory element (its `sign_type`/`speed_limit` tag
//!   or its sign's subtype, German sign codes as Lanelet2 reads them) first, then the lanelet's
//!   `speed_limit` tag; the unit as Lanelet2 parses it (km/h when none, `mph`, `mps`, ...),
//!   converted to mph (WOMD's unit). None → 0, WOMD's "unknown". A speed tag that does not
//!   read as a speed (`fast`, `50 parsecs`, `-5`) is warned of, naming the lanelet or element
//!   and the value, and is not used (the element's limit, else 0).
//! - **Graph**: exit lanes are the lanes that start at both end points of a lane's bounds
//!   (Lanelet2's `follows`), entry lanes the reverse. Left/right neighbours share the bound in
//!   the same direction (Lanelet2's `leftOf`/`rightOf`, whether or not a lane change is
//!   allowed), over the whole of both lanes (index ranges `0..=len-1` on both sides).
//!   Boundaries name the road line or edge the bound is (none for a virtual bound). A lane
//!   whose two bounds are virtual is `interpolating` (WOMD's lanes through intersections).
//! - **Lines**: `line_thin`/`line_thick` by `subtype` and `color` (see `tags.rs`),
//!   `bike_marking` → broken white, `zig-zag` → unknown-type line; `road_border`, `curbstone`,
//!   `guard_rail`, `wall`, `fence` → road edges (boundary); `virtual`, `pedestrian_marking`,
//!   signs and lights → neither.
//! - **Crosswalks**: `crosswalk` lanelets (left bound, then right bound reversed), crosswalk
//!   areas (outer ring) and zebra markings that bound no crosswalk lanelet (their points).
//! - **Stop signs**: every stop line no traffic light uses (at its middle; lanes: those whose
//!   regulatory elements name it, and those whose centre line crosses it), and stop-sign
//!   regulatory elements (`de206`, `R1-1`) without a stop line (at the sign).
//! - **Traffic lights** are not in the static map: [`Lanelet2Map::traffic_lights`] gives each
//!   light's lanes and stop points, and [`Lanelet2Map::signals`] turns the states a stack
//!   observes into the `TrafficSignal`s of a step.

mod convert;
pub(crate) mod geometry;
mod members;
mod osm;
mod projection;
mod tags;

pub use projection::{GeoOrigin, UtmProjector, utm_zone};

use crate::error::{Error, Result};
use crate::limits::{LANELET2_MAX_FILE_BYTES, check};
use crate::scene::HdMap;
use crate::scene::input::{MapPoint, TrafficSignal};
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// A converted Lanelet2 map.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lanelet2Map {
    /// The static map (lanes keep their lanelet ids).
    pub map: HdMap,
    /// Traffic-light regulatory elements: the lanes each controls and their stop points.
    pub traffic_lights: Vec<TrafficLight>,
    /// What did not convert cleanly (dangling references, degenerate geometry, ...).
    pub warnings: Vec<String>,
    /// Elements deliberately left out, counted by reason (virtual lines, walkways, ...).
    pub skipped: BTreeMap<String, usize>,
}

/// A traffic light (a `traffic_light` regulatory element).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrafficLight {
    /// The regulatory element's id (what a stack's perception reports the state of).
    pub id: i64,
    /// Its stop line (empty when it has none).
    pub stop_line: Vec<MapPoint>,
    /// The lanes it controls, each with the point where it stops.
    pub lanes: Vec<ControlledLane>,
}

/// A lane controlled by a traffic light.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlledLane {
    /// Lane id.
    pub lane: i64,
    /// Where the lane's centre line crosses the stop line (or the lane's end without one).
    pub stop_point: MapPoint,
}

impl Lanelet2Map {
    /// Reads the Lanelet2 file `path`; `origin` projects nodes without local coordinates.
    pub fn read(path: impl AsRef<Path>, origin: Option<GeoOrigin>) -> Result<Self> {
        let path = path.as_ref();
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
        let name = path.display().to_string();
        check(
            "LANELET2_MAX_FILE_BYTES",
            LANELET2_MAX_FILE_BYTES,
            "file size",
            &name,
            len,
        )?;
        Self::from_reader(BufReader::with_capacity(1 << 16, file), origin, &name)
    }

    /// Reads a Lanelet2 map from `bytes` (`name` names it in messages).
    pub fn from_bytes(bytes: &[u8], origin: Option<GeoOrigin>, name: &str) -> Result<Self> {
        check(
            "LANELET2_MAX_FILE_BYTES",
            LANELET2_MAX_FILE_BYTES,
            "file size",
            name,
            bytes.len() as u64,
        )?;
        Self::from_reader(bytes, origin, name)
    }

    /// Reads a Lanelet2 map from a stream; at most [`LANELET2_MAX_FILE_BYTES`] are read.
    pub fn from_reader(
        reader: impl BufRead,
        origin: Option<GeoOrigin>,
        name: &str,
    ) -> Result<Self> {
        let mut limited = reader.take(LANELET2_MAX_FILE_BYTES + 1);
        let data = osm::read(&mut limited, name)?;
        if limited.limit() == 0 {
            return Err(Error::Limit {
                name: "LANELET2_MAX_FILE_BYTES",
                what: "file size".into(),
                input: name.into(),
                value: LANELET2_MAX_FILE_BYTES + 1,
                limit: LANELET2_MAX_FILE_BYTES,
            });
        }
        convert::convert(&data, origin, name)
    }

    /// The signal states of one step: for every light whose state `state_of(light id)` knows
    /// (a WOMD `signal_state` value), one [`TrafficSignal`] per controlled lane.
    pub fn signals(&self, mut state_of: impl FnMut(i64) -> Option<i32>) -> Vec<TrafficSignal> {
        let mut out = Vec::new();
        for light in &self.traffic_lights {
            if let Some(state) = state_of(light.id) {
                out.extend(light.lanes.iter().map(|l| TrafficSignal {
                    lane: l.lane,
                    state,
                    stop_point: l.stop_point,
                }));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests;
