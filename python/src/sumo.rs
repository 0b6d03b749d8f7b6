//! `jam.sumo`: SUMO networks (`.net.xml`) as maps a `jam.Session` takes, and SUMO's
//! floating-car data (`--fcd-output`) as the frames its `observe` takes (`jam::sources::sumo`).

use crate::errors::{IntoPy, invalid};
use jam::scene::HdMap;
use jam::sources::sumo::{SumoMap, SumoObject, SumoTracks, TlsStates, VehicleTypes};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

/// A converted SUMO network: its map (what `jam.Session(predictor, network)` indexes), the
/// SUMO id of each map lane and crosswalk, and what did not convert cleanly (`warnings`) or was
/// left out on purpose (`skipped`). Made by `jam.sumo.read_network`.
#[pyclass(module = "jam.sumo", name = "Network", frozen)]
pub struct PyNetwork {
    net: Arc<SumoMap>,
}

impl PyNetwork {
    /// The network's map, for a session.
    pub(crate) fn map(&self) -> HdMap {
        self.net.map.clone()
    }
}

#[pymethods]
impl PyNetwork {
    /// What did not convert cleanly (dangling references, unknown vehicle classes, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.net.warnings.clone()
    }

    /// Elements left out on purpose (sidewalks, walking areas, ...), counted by reason.
    #[getter]
    fn skipped(&self) -> BTreeMap<String, usize> {
        self.net.skipped.clone()
    }

    /// The SUMO lane id of each map lane, in map order: map lane id `k + 1` is
    /// `lane_names[k]`.
    #[getter]
    fn lane_names(&self) -> Vec<String> {
        self.net.lane_names.clone()
    }

    /// The SUMO lane id (a pedestrian crossing's lane) of each crosswalk, in map order.
    #[getter]
    fn crosswalk_names(&self) -> Vec<String> {
        self.net.crosswalk_names.clone()
    }

    /// The ids of the network's traffic lights (`tlLogic` ids), in file order.
    #[getter]
    fn traffic_lights(&self) -> Vec<String> {
        self.net
            .traffic_lights
            .iter()
            .map(|l| l.id.clone())
            .collect()
    }

    /// The `netOffset` of the network's `<location>` (x, y): what netconvert added to the
    /// source's coordinates. The map keeps the network's own coordinates.
    #[getter]
    fn net_offset(&self) -> (f64, f64) {
        let [x, y] = self.net.net_offset;
        (x, y)
    }

    /// How many features of each kind the map holds: `{"lanes", "road_lines", "road_edges",
    /// "crosswalks", "stop_signs"}`.
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.net.map;
        let d = PyDict::new(py);
        d.set_item("lanes", m.lanes.len())?;
        d.set_item("road_lines", m.road_lines.len())?;
        d.set_item("road_edges", m.road_edges.len())?;
        d.set_item("crosswalks", m.crosswalks.len())?;
        d.set_item("stop_signs", m.stop_signs.len())?;
        Ok(d)
    }

    /// The map lane id of SUMO lane `name`, or None when it is not a map lane (a sidewalk, a
    /// rail track, a name not in the network).
    fn lane_id(&self, name: &str) -> Option<i64> {
        self.net.lane_id(name)
    }

    /// The SUMO lane id of map lane `id`, or None when there is no such lane.
    fn lane_name(&self, id: i64) -> Option<String> {
        self.net.lane_name(id).map(str::to_string)
    }

    /// The number of map lanes.
    fn __len__(&self) -> usize {
        self.net.map.lanes.len()
    }

    /// `jam.sumo.Network(N lanes, N crosswalks, N traffic lights, N warnings)`.
    fn __repr__(&self) -> String {
        let m = &self.net.map;
        format!(
            "jam.sumo.Network({} lanes, {} crosswalks, {} traffic lights, {} warnings)",
            m.lanes.len(),
            m.crosswalks.len(),
            self.net.traffic_lights.len(),
            self.net.warnings.len()
        )
    }
}

/// A SUMO FCD file read into frames, with their traffic-signal states when read with a
/// network. Made by `jam.sumo.read_fcd`.
#[pyclass(module = "jam.sumo", name = "Tracks", frozen)]
pub struct PyTracks {
    tracks: Arc<SumoTracks>,
    /// The vehicle types' warnings, then the FCD's.
    warnings: Vec<String>,
}

#[pymethods]
impl PyTracks {
    /// The frames as `jam.Session.observe` takes them: one dict per `<timestep>`, in time
    /// order, with `time` (s), `objects` (the timestep's rows in file order, as `observe`'s
    /// object dicts) and `signals` (as `observe`'s signal dicts; empty without a network).
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.tracks
            .frames
            .iter()
            .map(|f| crate::convert::frame_dict(py, f))
            .collect()
    }

    /// The time of each frame (s).
    #[getter]
    fn times(&self) -> Vec<f64> {
        self.tracks.frames.iter().map(|f| f.time).collect()
    }

    /// What each track was in SUMO: track id `k + 1` is `objects[k]`, a tuple (`"vehicle"` or
    /// `"person"`, SUMO id), in order of first appearance.
    #[getter]
    fn objects(&self) -> Vec<(&'static str, String)> {
        self.tracks
            .objects
            .iter()
            .map(|o| match o {
                SumoObject::Vehicle(id) => ("vehicle", id.clone()),
                SumoObject::Person(id) => ("person", id.clone()),
            })
            .collect()
    }

    /// The track id of SUMO vehicle `sumo_id` (of person `sumo_id` with `person=True`), or
    /// None when the file does not have it.
    #[pyo3(signature = (sumo_id, person = false))]
    fn id_of(&self, sumo_id: &str, person: bool) -> Option<i64> {
        let key = if person {
            SumoObject::Person(sumo_id.to_string())
        } else {
            SumoObject::Vehicle(sumo_id.to_string())
        };
        self.tracks.id_of(&key)
    }

    /// What did not read cleanly: the vehicle types' warnings (unknown classes, repeated ids),
    /// then the FCD's (undefined types, timesteps not 0.1 s apart, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Rows left out on purpose (containers, persons riding a vehicle), counted by reason.
    #[getter]
    fn skipped(&self) -> BTreeMap<String, usize> {
        self.tracks.skipped.clone()
    }

    /// The number of frames.
    fn __len__(&self) -> usize {
        self.tracks.frames.len()
    }

    /// `jam.sumo.Tracks(N frames, T0 s to T1 s, N objects, N warnings)`.
    fn __repr__(&self) -> String {
        let frames = &self.tracks.frames;
        let span = match (frames.first(), frames.last()) {
            (Some(a), Some(b)) => format!(", {} s to {} s", a.time, b.time),
            _ => String::new(),
        };
        format!(
            "jam.sumo.Tracks({} frames{span}, {} objects, {} warnings)",
            frames.len(),
            self.tracks.objects.len(),
            self.warnings.len()
        )
    }
}

/// Reads the SUMO network `path` (`.net.xml`). A file that cannot be read raises
/// `jam.FileError`; one that is not a SUMO network, is malformed or holds a bad value raises
/// `jam.FormatError` (over a limit: `jam.LimitError`), naming the item.
#[pyfunction]
pub fn read_network(py: Python<'_>, path: PathBuf) -> PyResult<PyNetwork> {
    let net = py.detach(move || SumoMap::read(path)).py(py)?;
    Ok(PyNetwork { net: Arc::new(net) })
}

/// Reads the SUMO FCD file `path` into frames, the vehicle types from the route or additional
/// files `types`. With `network`, the frames get its signals: the states of the TLS state file
/// `tls` (SUMO's `--tls-output` / `SaveTLSStates`) or, without one, those of the network's own
/// static programs. `tls` without `network` is an error (its lights' links name the
/// network's lanes). Errors as `read_network`'s.
#[pyfunction]
#[pyo3(signature = (path, network = None, types = Vec::new(), tls = None))]
pub fn read_fcd(
    py: Python<'_>,
    path: PathBuf,
    network: Option<&Bound<'_, PyNetwork>>,
    types: Vec<PathBuf>,
    tls: Option<PathBuf>,
) -> PyResult<PyTracks> {
    let net = network.map(|n| Arc::clone(&n.get().net));
    if net.is_none() && tls.is_some() {
        return Err(invalid(
            py,
            "tls: a TLS state file needs the network (network=...): its lights' links name \
             the network's lanes",
        ));
    }
    let (tracks, warnings) = py
        .detach(move || -> jam::Result<_> {
            let types = VehicleTypes::read(&types)?;
            let mut tracks = jam::sources::sumo::read_fcd(path, &types)?;
            if let Some(net) = &net {
                match tls {
                    Some(tls) => net.add_signals(&mut tracks.frames, &TlsStates::read(tls)?),
                    None => net.add_program_signals(&mut tracks.frames),
                }
            }
            let mut warnings = types.warnings;
            warnings.extend(tracks.warnings.iter().cloned());
            Ok((tracks, warnings))
        })
        .py(py)?;
    Ok(PyTracks {
        tracks: Arc::new(tracks),
        warnings,
    })
}
