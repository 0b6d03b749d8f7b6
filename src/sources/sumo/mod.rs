//! SUMO as a scenario source: a SUMO network (`.net.xml`) → [`HdMap`], SUMO's floating-car
//! data (`--fcd-output`) → [`Frame`]s, and SUMO's traffic-light states (`tlLogic` phases or
//! the TLS state output) → WOMD [`TrafficSignal`]s.
//!
//! ```no_run
//! use jam::sources::sumo::{SumoMap, TlsStates, VehicleTypes, read_fcd};
//! let net = SumoMap::read("jam.net.xml")?;
//! let types = VehicleTypes::read(&["types.add.xml", "bikes.trips.xml"])?;
//! let mut tracks = read_fcd("fcd.xml", &types)?;            // one frame per timestep
//! net.add_signals(&mut tracks.frames, &TlsStates::read("tls.xml")?);
//! let scenario = jam::sources::interaction::scenario_at(&net.map, &tracks.frames, 5.0, "at_5s")?;
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! # How the network is read
//!
//! Streaming (`quick-xml` events, no DOM); file size, nesting, edges, lanes, connections,
//! shape points, link indices, phases and generated lane points are checked against
//! [`crate::limits`] (`SUMO_*`). An empty file, a root other than `<net>`, a truncated file, a
//! shape point that is not finite `x,y[,z]`, and a negative or non-finite speed or width are
//! errors naming the item; a connection to an edge or lane that is not in the file and an
//! unknown vehicle class are skipped with a warning ([`SumoMap::warnings`]).
//!
//! # Mapping decisions
//!
//! - **Coordinates**: the network's own (local metres after netconvert's `netOffset`, kept as
//!   they are; [`SumoMap::net_offset`] says what was subtracted from the source's).
//! - **Lanes**: every lane of a normal or internal (`:junction_…`) edge that a road vehicle
//!   may use, so that connections run through junctions. A lane's `allow`/`disallow` decide:
//!   a lane for any motor vehicle but mopeds is a driving lane — freeway when its speed is at
//!   least [`FREEWAY_MIN_SPEED`] (80 km/h) or its edge type is OSM's `highway.motorway`/`trunk`
//!   (and `_link`), surface street otherwise; a lane for bicycles, e-scooters or mopeds only is
//!   a bike lane; sidewalks (pedestrians only), walking areas and lanes for no road vehicle
//!   (rail, tram, ship) are not lanes (counted in [`SumoMap::skipped`]). Lane ids are 1, 2, …
//!   in file order; [`SumoMap::lane_names`] gives the SUMO lane id of each.
//! - **Centre lines**: SUMO's lane `shape` is the centre line, resampled every 0.5 m at most
//!   (WOMD's spacing). Internal lanes are `interpolating` (WOMD's lanes through
//!   intersections).
//! - **Speed limits**: the lane's `speed` (m/s) × 2.237 → mph (WOMD's unit).
//! - **Graph**: each `<connection from to fromLane toLane via>` links `from_lane → via` and the
//!   via lane's own connection continues the chain (`via → next via → to_lane`; a via lane
//!   without one links straight to `to_lane`); without a via, `from_lane → to_lane`. Entry
//!   lanes are the reverse. Neighbours: adjacent lane indices of one edge (index 0 is the
//!   rightmost lane), over the whole of both lanes.
//! - **Boundaries** (normal edges; lanes offset by half their `width`, 3.2 m when unset): a
//!   road edge right of the rightmost lane; between two lanes a road line, broken white, or
//!   solid white next to a bike lane or where `changeLeft`/`changeRight` forbid passenger cars
//!   to change; left of the leftmost lane the centre line of a two-way road (an edge between
//!   the same junctions the other way; solid double yellow, one line shared by both
//!   directions), else a road edge.
//! - **Crosswalks**: the lanes of pedestrian crossings (`function="crossing"` edges): the
//!   shape offset by half the width on both sides.
//! - **Stop signs**: a connection in state `s` (a `priority_stop` junction's minor link) or
//!   `w` (`allway_stop`) puts a stop sign at the end of its incoming lane.
//! - **Traffic lights**: a connection with `tl` and `linkIndex` controls its via lane (the
//!   incoming lane without one), stopping where that lane starts; links of pedestrian
//!   crossings are not lanes and are left out. A state string (one character per link index)
//!   becomes signals by [`signal_state_of`] ([`SumoMap::signals`]); the states over time
//!   come from SUMO's TLS state output ([`TlsStates`], [`SumoMap::add_signals`]) or, for
//!   fixed-time lights, from the network's `tlLogic` programs ([`SumoMap::programs`],
//!   [`SumoMap::add_program_signals`]).
//!
//! # Floating-car data
//!
//! See [`read_fcd_from`]: front bumper → box centre, SUMO's angle → heading, speed → velocity,
//! classes from the vehicle types ([`VehicleTypes`]).
//!
//! # Scenarios
//!
//! [`scenarios`] cuts a simulation into WOMD-style 9.1 s scenarios with an interacting pair
//! each, which [`crate::sinks::womd`] writes as `Scenario` TFRecords.

mod convert;
mod fcd;
mod net;
pub mod scenarios;
mod signals;
mod vclass;
mod xml;

pub use convert::FREEWAY_MIN_SPEED;
pub use fcd::{
    SumoObject, SumoTracks, VehicleType, VehicleTypes, heading_of_angle, read_fcd, read_fcd_from,
};
pub use net::{DEFAULT_LANE_WIDTH, Phase, TlsProgram};
pub use signals::{TlsStates, signal_state_of};
pub use vclass::object_type_of;

use crate::error::Result;
use crate::scene::Frame;
use crate::scene::HdMap;
use crate::scene::input::{MapPoint, TrafficSignal};
use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::Path;

/// A converted SUMO network.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SumoMap {
    /// The static map (lane `k + 1` is SUMO lane `lane_names[k]`).
    pub map: HdMap,
    /// The SUMO id of each lane, in map order.
    pub lane_names: Vec<String>,
    /// The SUMO lane id of each crosswalk (its crossing lane), in map order.
    pub crosswalk_names: Vec<String>,
    /// The traffic lights and the lanes their links control.
    pub traffic_lights: Vec<SumoTrafficLight>,
    /// The network's `tlLogic` programs.
    pub programs: Vec<TlsProgram>,
    /// The `netOffset` of `<location>`: what netconvert added to the source's coordinates
    /// (the map keeps the network's coordinates).
    pub net_offset: [f64; 2],
    /// What did not convert cleanly (dangling references, unknown classes, ...).
    pub warnings: Vec<String>,
    /// Elements deliberately left out, counted by reason (sidewalks, walking areas, ...).
    pub skipped: BTreeMap<String, usize>,
}

/// A traffic light: the lanes its links control.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SumoTrafficLight {
    /// The light's id (a `tlLogic` id, what connections name in `tl`).
    pub id: String,
    /// Its links that control map lanes, in file order (a link index may control several).
    pub links: Vec<TlsLink>,
}

/// One link of a traffic light.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TlsLink {
    /// The link index: the position of its character in the light's state string.
    pub link_index: usize,
    /// The lane it controls (the connection's via lane, or its incoming lane without one).
    pub lane: i64,
    /// Where that lane starts (the stop line), or the incoming lane's end.
    pub stop_point: MapPoint,
}

impl SumoMap {
    /// Reads the SUMO network `path`.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let (input, name) = xml::open(path.as_ref())?;
        Self::from_reader(input, &name)
    }

    /// Reads a SUMO network from `bytes` (`name` names it in messages).
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self> {
        Self::from_reader(bytes, name)
    }

    /// Reads a SUMO network from a stream; at most
    /// [`crate::limits::SUMO_MAX_FILE_BYTES`] are read.
    pub fn from_reader(input: impl BufRead, name: &str) -> Result<Self> {
        let raw = net::read(input, name)?;
        convert::convert(raw, name)
    }

    /// The map's id of SUMO lane `name`, if it is a map lane.
    pub fn lane_id(&self, name: &str) -> Option<i64> {
        self.lane_names
            .iter()
            .position(|n| n == name)
            .map(|k| k as i64 + 1)
    }

    /// The SUMO id of map lane `id`.
    pub fn lane_name(&self, id: i64) -> Option<&str> {
        let k = usize::try_from(id.checked_sub(1)?).ok()?;
        self.lane_names.get(k).map(String::as_str)
    }

    /// The signals of one instant: for every light whose state string `state_of(light id)`
    /// knows, one [`TrafficSignal`] per link that controls a map lane, its state by
    /// [`signal_state_of`] (a link beyond the string's end, or an unknown character, gives
    /// none).
    pub fn signals<'s>(
        &self,
        mut state_of: impl FnMut(&str) -> Option<&'s str>,
    ) -> Vec<TrafficSignal> {
        let mut out = Vec::new();
        for light in &self.traffic_lights {
            let Some(state) = state_of(&light.id) else {
                continue;
            };
            let chars: Vec<char> = state.chars().collect();
            for link in &light.links {
                if let Some(s) = chars
                    .get(link.link_index)
                    .copied()
                    .and_then(signal_state_of)
                {
                    out.push(TrafficSignal {
                        lane: link.lane,
                        state: s,
                        stop_point: link.stop_point,
                    });
                }
            }
        }
        out
    }

    /// Sets every frame's signals to the states `tls` records at its time.
    pub fn add_signals(&self, frames: &mut [Frame], tls: &TlsStates) {
        for f in frames {
            f.signals = self.signals(|id| tls.state_at(id, f.time));
        }
    }

    /// Sets every frame's signals to the states of the network's own `static` programs at its
    /// time ([`TlsProgram::state_at`]; a light with several programs follows the first one in
    /// the file, actuated lights give none): what SUMO shows when nothing switches programs.
    pub fn add_program_signals(&self, frames: &mut [Frame]) {
        for f in frames {
            f.signals = self.signals(|id| {
                self.programs
                    .iter()
                    .find(|p| p.id == id)
                    .and_then(|p| p.state_at(f.time))
            });
        }
    }
}

#[cfg(test)]
mod tests;
