//! Streaming reader of a SUMO network (`.net.xml`): edges with their lanes, connections,
//! traffic-light programs and the location, every count checked against [`crate::limits`]
//! before it grows.

use super::signals::signal_state_of;
use super::xml::{self, Element, Step};
use crate::error::{Error, Result};
use crate::limits::{
    SUMO_MAX_CONNECTIONS, SUMO_MAX_EDGES, SUMO_MAX_LANES, SUMO_MAX_SHAPE_POINTS,
    SUMO_MAX_TLS_LINKS, SUMO_MAX_TLS_PHASES, check,
};
use crate::sources::lanelet2::geometry::P3;
use std::io::BufRead;

/// SUMO's default lane width (m), netconvert's `default.lanewidth`, for a lane without
/// `width`.
pub const DEFAULT_LANE_WIDTH: f64 = 3.2;

/// What an edge is (its `function`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Function {
    Normal,
    Internal,
    Crossing,
    WalkingArea,
    /// `connector` (district connections) and anything else.
    Other,
}

/// A lane as the file gives it.
#[derive(Clone, Debug)]
pub(crate) struct RawLane {
    pub id: String,
    pub index: u64,
    pub speed: f64,
    pub width: f64,
    pub allow: Option<String>,
    pub disallow: Option<String>,
    pub change_left: Option<String>,
    pub change_right: Option<String>,
    pub shape: Vec<P3>,
}

/// An edge and its lanes.
#[derive(Clone, Debug)]
pub(crate) struct RawEdge {
    pub id: String,
    pub function: Function,
    pub from: Option<String>,
    pub to: Option<String>,
    pub edge_type: Option<String>,
    pub lanes: Vec<RawLane>,
}

/// A `<connection>`.
#[derive(Clone, Debug)]
pub(crate) struct RawConnection {
    pub from: String,
    pub to: String,
    pub from_lane: u64,
    pub to_lane: u64,
    pub via: Option<String>,
    pub tl: Option<String>,
    pub link_index: Option<u64>,
    pub state: Option<String>,
}

impl RawConnection {
    /// How messages name it: `from_lane → to_lane (via …)`.
    pub fn label(&self) -> String {
        let via = self
            .via
            .as_ref()
            .map(|v| format!(" via {v}"))
            .unwrap_or_default();
        format!(
            "connection {}_{} → {}_{}{via}",
            self.from, self.from_lane, self.to, self.to_lane
        )
    }
}

/// A `<phase>` of a traffic-light program.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Duration (s).
    pub duration: f64,
    /// The state string: one character per link index (`G g y r u s o O`).
    pub state: String,
}

/// A `<tlLogic>`: one program of one traffic light.
#[derive(Clone, Debug, PartialEq)]
pub struct TlsProgram {
    /// The traffic light's id (what connections name in `tl`).
    pub id: String,
    /// `programID`.
    pub program_id: String,
    /// `type` (`static`, `actuated`, `delay_based`, ...).
    pub kind: String,
    /// `offset` (s).
    pub offset: f64,
    /// The phases in order.
    pub phases: Vec<Phase>,
}

impl TlsProgram {
    /// The state string of a `static` program at simulation time `time` (s): the phase at
    /// `(time − offset)` modulo the cycle (SUMO starts phase 0 at `offset`: with offset 3 the
    /// light is in its last phase from 0 to 3 s). `None` for other program types (their
    /// phases depend on the traffic), a program without phases or a cycle of zero length, and
    /// a non-finite time.
    pub fn state_at(&self, time: f64) -> Option<&str> {
        if self.kind != "static" || !time.is_finite() {
            return None;
        }
        let cycle: f64 = self.phases.iter().map(|p| p.duration).sum();
        if !(cycle > 0.0 && cycle.is_finite()) {
            return None;
        }
        // A millisecond of slack: a frame at a switch's time sees the new phase.
        let pos = (time - self.offset).rem_euclid(cycle) + 1e-3;
        let mut end = 0.0;
        for p in &self.phases {
            end += p.duration;
            if pos < end {
                return Some(&p.state);
            }
        }
        self.phases.first().map(|p| p.state.as_str())
    }
}

/// Everything read from the network.
#[derive(Debug, Default)]
pub(crate) struct RawNet {
    pub edges: Vec<RawEdge>,
    pub connections: Vec<RawConnection>,
    pub programs: Vec<TlsProgram>,
    pub net_offset: [f64; 2],
    pub warnings: Vec<String>,
}

/// Parses a shape `x,y[,z] x,y[,z] …` (`item` names its owner in errors).
pub(crate) fn parse_shape(text: &str, item: &str, name: &str) -> Result<Vec<P3>> {
    let mut points = Vec::new();
    for (k, token) in text.split_whitespace().enumerate() {
        check(
            "SUMO_MAX_SHAPE_POINTS",
            SUMO_MAX_SHAPE_POINTS,
            "shape points",
            format_args!("{name}: {item}"),
            points.len() as u64 + 1,
        )?;
        let bad = || {
            Error::format(
                name,
                format!("{item}: shape point {k} `{token}` is not x,y or x,y,z in finite numbers"),
            )
        };
        let mut p = [0.0; 3];
        let mut n = 0;
        for (i, c) in token.split(',').enumerate() {
            if i >= 3 {
                return Err(bad());
            }
            p[i] = c
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(bad)?;
            n = i + 1;
        }
        if n < 2 {
            return Err(bad());
        }
        points.push(p);
    }
    Ok(points)
}

/// The element being filled.
#[derive(Default)]
struct Open {
    edge: Option<RawEdge>,
    program: Option<TlsProgram>,
}

fn text(e: &Element, key: &str) -> Option<String> {
    e.get(key).map(str::to_string)
}

/// Reads a network from `input` (`name` names it in errors).
pub(crate) fn read(input: impl BufRead, name: &str) -> Result<RawNet> {
    let mut net = RawNet::default();
    let mut open = Open::default();
    let mut lanes = 0u64;
    xml::walk(input, name, &["net"], "a SUMO network", |step| {
        match step {
            Step::Start(e, depth) => start(e, depth, &mut open, &mut net, &mut lanes, name)?,
            Step::End(tag) => match tag {
                "edge" => {
                    if let Some(edge) = open.edge.take() {
                        check(
                            "SUMO_MAX_EDGES",
                            SUMO_MAX_EDGES,
                            "edges",
                            name,
                            net.edges.len() as u64 + 1,
                        )?;
                        net.edges.push(edge);
                    }
                }
                "tlLogic" => {
                    if let Some(p) = open.program.take() {
                        net.programs.push(p);
                    }
                }
                _ => {}
            },
        }
        Ok(())
    })?;
    Ok(net)
}

/// One element's start: what it is decides which step reads it.
fn start(
    e: &Element,
    depth: u64,
    open: &mut Open,
    net: &mut RawNet,
    lanes: &mut u64,
    name: &str,
) -> Result<()> {
    match (e.name.as_str(), depth) {
        ("location", 2) => net.net_offset = location(e, name)?,
        ("edge", 2) => open.edge = Some(edge(e, &mut net.warnings, name)?),
        ("lane", 3) => {
            if let Some(edge) = open.edge.as_mut() {
                *lanes += 1;
                check("SUMO_MAX_LANES", SUMO_MAX_LANES, "lanes", name, *lanes)?;
                let lane = lane(e, edge, name)?;
                edge.lanes.push(lane);
            }
        }
        ("connection", 2) => {
            check(
                "SUMO_MAX_CONNECTIONS",
                SUMO_MAX_CONNECTIONS,
                "connections",
                name,
                net.connections.len() as u64 + 1,
            )?;
            if let Some(c) = connection(e, &mut net.warnings, name)? {
                net.connections.push(c);
            }
        }
        ("tlLogic", 2) => open.program = Some(program(e, name)?),
        ("phase", 3) => {
            if let Some(p) = open.program.as_mut() {
                let phase = phase(e, p, name)?;
                p.phases.push(phase);
            }
        }
        _ => {}
    }
    Ok(())
}

/// `<location netOffset="x,y">`: the offset (0, 0 without the attribute); anything but one
/// point is an error.
fn location(e: &Element, name: &str) -> Result<[f64; 2]> {
    let Some(offset) = e.get("netOffset") else {
        return Ok([0.0; 2]);
    };
    match parse_shape(offset, "location netOffset", name)?[..] {
        [p] => Ok([p[0], p[1]]),
        _ => Err(Error::format(
            name,
            format!("location netOffset=\"{offset}\" is not one point x,y"),
        )),
    }
}

/// An `<edge>` without its lanes; a `function` SUMO does not define is kept as
/// [`Function::Other`] (left out of the map) with a warning naming the edge.
fn edge(e: &Element, warnings: &mut Vec<String>, name: &str) -> Result<RawEdge> {
    let id = e
        .get("id")
        .ok_or_else(|| Error::format(name, "an <edge> has no id"))?;
    let function = match e.get("function") {
        None | Some("normal") => Function::Normal,
        Some("internal") => Function::Internal,
        Some("crossing") => Function::Crossing,
        Some("walkingarea") => Function::WalkingArea,
        Some("connector") => Function::Other,
        Some(other) => {
            warnings.push(format!(
                "edge {id}: unknown function `{other}`; left out of the map"
            ));
            Function::Other
        }
    };
    Ok(RawEdge {
        id: id.to_string(),
        function,
        from: text(e, "from"),
        to: text(e, "to"),
        edge_type: text(e, "type"),
        lanes: Vec::new(),
    })
}

/// A `<lane>` of `edge`: id, speed and shape are required; speed and width must be finite
/// and not negative.
fn lane(e: &Element, edge: &RawEdge, name: &str) -> Result<RawLane> {
    let id = e
        .get("id")
        .ok_or_else(|| Error::format(name, format!("a <lane> of edge {} has no id", edge.id)))?;
    let item = format!("lane {id}");
    let index = xml::index(e, "index", &item, name)?.unwrap_or(edge.lanes.len() as u64);
    let speed = xml::size(e, "speed", &item, name)?
        .ok_or_else(|| Error::format(name, format!("{item}: no speed attribute")))?;
    let width = xml::size(e, "width", &item, name)?.unwrap_or(DEFAULT_LANE_WIDTH);
    let shape = e
        .get("shape")
        .ok_or_else(|| Error::format(name, format!("{item}: no shape attribute")))?;
    let shape = parse_shape(shape, &item, name)?;
    Ok(RawLane {
        id: id.to_string(),
        index,
        speed,
        width,
        allow: text(e, "allow"),
        disallow: text(e, "disallow"),
        change_left: text(e, "changeLeft"),
        change_right: text(e, "changeRight"),
        shape,
    })
}

/// A `<connection>`, or none (with a warning) without its edges or lanes; a `tl` without a
/// `linkIndex` is dropped with a warning (the link cannot be found in the state strings).
fn connection(
    e: &Element,
    warnings: &mut Vec<String>,
    name: &str,
) -> Result<Option<RawConnection>> {
    let (Some(from), Some(to)) = (e.get("from"), e.get("to")) else {
        warnings.push(format!(
            "a <connection> without from or to (from={:?}, to={:?}); skipped",
            e.get("from"),
            e.get("to")
        ));
        return Ok(None);
    };
    let item = format!("connection {from} → {to}");
    let from_lane = xml::index(e, "fromLane", &item, name)?;
    let to_lane = xml::index(e, "toLane", &item, name)?;
    let (Some(from_lane), Some(to_lane)) = (from_lane, to_lane) else {
        warnings.push(format!("{item}: no fromLane or toLane; skipped"));
        return Ok(None);
    };
    let link_index = xml::index(e, "linkIndex", &item, name)?;
    if let Some(i) = link_index {
        check(
            "SUMO_MAX_TLS_LINKS",
            SUMO_MAX_TLS_LINKS,
            "linkIndex + 1",
            format_args!("{name}: {item}"),
            i.saturating_add(1),
        )?;
    }
    let mut tl = text(e, "tl");
    if let (Some(light), None) = (&tl, link_index) {
        warnings.push(format!(
            "{item}: tl=\"{light}\" without a linkIndex; not a traffic-light link"
        ));
        tl = None;
    }
    Ok(Some(RawConnection {
        from: from.to_string(),
        to: to.to_string(),
        from_lane,
        to_lane,
        via: text(e, "via"),
        tl,
        link_index,
        state: text(e, "state"),
    }))
}

/// A `<tlLogic>` without its phases.
fn program(e: &Element, name: &str) -> Result<TlsProgram> {
    let id = e
        .get("id")
        .ok_or_else(|| Error::format(name, "a <tlLogic> has no id"))?;
    let item = format!("tlLogic {id}");
    Ok(TlsProgram {
        id: id.to_string(),
        program_id: e.get("programID").unwrap_or("0").to_string(),
        kind: e.get("type").unwrap_or("static").to_string(),
        offset: xml::number(e, "offset", &item, name)?.unwrap_or(0.0),
        phases: Vec::new(),
    })
}

/// A `<phase>` of program `p`: `duration` (finite, not negative) and `state` are required,
/// and every character of the state must be a SUMO signal state ([`signal_state_of`]).
fn phase(e: &Element, p: &TlsProgram, name: &str) -> Result<Phase> {
    let item = format!("tlLogic {} phase {}", p.id, p.phases.len());
    check(
        "SUMO_MAX_TLS_PHASES",
        SUMO_MAX_TLS_PHASES,
        "phases",
        format_args!("{name}: tlLogic {}", p.id),
        p.phases.len() as u64 + 1,
    )?;
    let duration = xml::size(e, "duration", &item, name)?
        .ok_or_else(|| Error::format(name, format!("{item}: no duration attribute")))?;
    let state = e
        .get("state")
        .ok_or_else(|| Error::format(name, format!("{item}: no state attribute")))?;
    check_state(state, &item, name)?;
    Ok(Phase {
        duration,
        state: state.to_string(),
    })
}

/// A state string (one character per link index): at most [`SUMO_MAX_TLS_LINKS`] characters,
/// each a SUMO signal state ([`signal_state_of`]); an error naming `item` and the character
/// otherwise.
pub(crate) fn check_state(state: &str, item: &str, name: &str) -> Result<()> {
    check(
        "SUMO_MAX_TLS_LINKS",
        SUMO_MAX_TLS_LINKS,
        "state length",
        format_args!("{name}: {item}"),
        state.chars().count() as u64,
    )?;
    if let Some((i, c)) = state
        .chars()
        .enumerate()
        .find(|(_, c)| signal_state_of(*c).is_none())
    {
        return Err(Error::format(
            name,
            format!(
                "{item}: state \"{state}\" has `{c}` at link {i}, not a SUMO signal state \
                 (G g y r u s o O)"
            ),
        ));
    }
    Ok(())
}
