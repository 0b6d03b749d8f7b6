//! Streaming reader of a SUMO network (`.net.xml`): edges with their lanes, connections,
//! traffic-light programs and the location, every count checked against [`crate::limits`]
//! before it grows.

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

fn start(
    e: &Element,
    depth: u64,
    open: &mut Open,
    net: &mut RawNet,
    lanes: &mut u64,
    name: &str,
) -> Result<()> {
    match (e.name.as_str(), depth) {
        ("location", 2) => {
            if let Some(offset) = e.get("netOffset") {
                let p = parse_shape(offset, "location netOffset", name)?;
                if let Some(p) = p.first() {
                    net.net_offset = [p[0], p[1]];
                }
            }
        }
        ("edge", 2) => {
            let id = e
                .get("id")
                .ok_or_else(|| Error::format(name, "an <edge> has no id"))?;
            let function = match e.get("function") {
                None | Some("normal") => Function::Normal,
                Some("internal") => Function::Internal,
                Some("crossing") => Function::Crossing,
                Some("walkingarea") => Function::WalkingArea,
                Some(_) => Function::Other,
            };
            open.edge = Some(RawEdge {
                id: id.to_string(),
                function,
                from: text(e, "from"),
                to: text(e, "to"),
                edge_type: text(e, "type"),
                lanes: Vec::new(),
            });
        }
        ("lane", 3) => {
            let Some(edge) = open.edge.as_mut() else {
                return Ok(());
            };
            let id = e.get("id").ok_or_else(|| {
                Error::format(name, format!("a <lane> of edge {} has no id", edge.id))
            })?;
            *lanes += 1;
            check("SUMO_MAX_LANES", SUMO_MAX_LANES, "lanes", name, *lanes)?;
            let item = format!("lane {id}");
            let index = xml::index(e, "index", &item, name)?.unwrap_or(edge.lanes.len() as u64);
            let speed = xml::size(e, "speed", &item, name)?
                .ok_or_else(|| Error::format(name, format!("{item}: no speed attribute")))?;
            let width = xml::size(e, "width", &item, name)?.unwrap_or(DEFAULT_LANE_WIDTH);
            let shape = e
                .get("shape")
                .ok_or_else(|| Error::format(name, format!("{item}: no shape attribute")))?;
            let shape = parse_shape(shape, &item, name)?;
            edge.lanes.push(RawLane {
                id: id.to_string(),
                index,
                speed,
                width,
                allow: text(e, "allow"),
                disallow: text(e, "disallow"),
                change_left: text(e, "changeLeft"),
                change_right: text(e, "changeRight"),
                shape,
            });
        }
        ("connection", 2) => {
            check(
                "SUMO_MAX_CONNECTIONS",
                SUMO_MAX_CONNECTIONS,
                "connections",
                name,
                net.connections.len() as u64 + 1,
            )?;
            let (Some(from), Some(to)) = (e.get("from"), e.get("to")) else {
                net.warnings.push(format!(
                    "a <connection> without from or to (from={:?}, to={:?}); skipped",
                    e.get("from"),
                    e.get("to")
                ));
                return Ok(());
            };
            let item = format!("connection {from} → {to}");
            let from_lane = xml::index(e, "fromLane", &item, name)?;
            let to_lane = xml::index(e, "toLane", &item, name)?;
            let (Some(from_lane), Some(to_lane)) = (from_lane, to_lane) else {
                net.warnings
                    .push(format!("{item}: no fromLane or toLane; skipped"));
                return Ok(());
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
            net.connections.push(RawConnection {
                from: from.to_string(),
                to: to.to_string(),
                from_lane,
                to_lane,
                via: text(e, "via"),
                tl: text(e, "tl"),
                link_index,
                state: text(e, "state"),
            });
        }
        ("tlLogic", 2) => {
            let id = e
                .get("id")
                .ok_or_else(|| Error::format(name, "a <tlLogic> has no id"))?;
            let item = format!("tlLogic {id}");
            open.program = Some(TlsProgram {
                id: id.to_string(),
                program_id: e.get("programID").unwrap_or("0").to_string(),
                kind: e.get("type").unwrap_or("static").to_string(),
                offset: xml::number(e, "offset", &item, name)?.unwrap_or(0.0),
                phases: Vec::new(),
            });
        }
        ("phase", 3) => {
            let Some(p) = open.program.as_mut() else {
                return Ok(());
            };
            let item = format!("tlLogic {} phase {}", p.id, p.phases.len());
            check(
                "SUMO_MAX_TLS_PHASES",
                SUMO_MAX_TLS_PHASES,
                "phases",
                format_args!("{name}: tlLogic {}", p.id),
                p.phases.len() as u64 + 1,
            )?;
            let duration = xml::size(e, "duration", &item, name)?.unwrap_or(0.0);
            let state = e.get("state").unwrap_or("").to_string();
            check(
                "SUMO_MAX_TLS_LINKS",
                SUMO_MAX_TLS_LINKS,
                "state length",
                format_args!("{name}: {item}"),
                state.chars().count() as u64,
            )?;
            p.phases.push(Phase { duration, state });
        }
        _ => {}
    }
    Ok(())
}
