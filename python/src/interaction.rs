//! `jam.read_tracks`: INTERACTION-dataset track files as the frames `jam.Session.observe`
//! takes.

use crate::convert::{frame_dict, type_label};
use crate::errors::{IntoPy, invalid};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// `paths`: one path, or a sequence of paths.
fn track_paths(paths: &Bound<'_, PyAny>) -> PyResult<Vec<PathBuf>> {
    if let Ok(path) = paths.extract::<PathBuf>() {
        return Ok(vec![path]);
    }
    let expected = || {
        invalid(
            paths.py(),
            format!(
                "paths: expected a path (str or os.PathLike) or a list of paths, got {}",
                type_label(paths)
            ),
        )
    };
    let items = paths.try_iter().map_err(|_| expected())?;
    items
        .enumerate()
        .map(|(i, item)| {
            let item = item?;
            item.extract::<PathBuf>().map_err(|_| {
                invalid(
                    paths.py(),
                    format!(
                        "paths[{i}]: expected a path (str or os.PathLike), got {}",
                        type_label(&item)
                    ),
                )
            })
        })
        .collect()
}

/// Reads INTERACTION track files (`vehicle_tracks_*.csv`, `pedestrian_tracks_*.csv`; one path
/// or a list) into frames: a list of dicts `{time, objects, signals}` as `Session.observe`
/// takes them (`session.observe(**frame)`), one per timestamp, every file merged, in time
/// order. Time is `timestamp_ms / 1000` s; track ids as they are, a pedestrian file's `P<n>`
/// → -n; `car`, `truck`, `bus` → vehicle (1), `bicycle` → cyclist (3), `pedestrian` and
/// `pedestrian/bicycle` → pedestrian (2), others → other (4); a heading from the velocity where the
/// file has none; default boxes where it has none; heights 1.5 m (vehicles) or 1.75 m; z = 0.
/// The INTERACTION maps are read with `origin=(0, 0)`.
#[pyfunction]
pub fn read_tracks<'py>(
    py: Python<'py>,
    paths: &Bound<'py, PyAny>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let paths = track_paths(paths)?;
    if paths.is_empty() {
        return Err(invalid(py, "paths: no track file given"));
    }
    let frames = py
        .detach(|| jam::sources::interaction::read_tracks(&paths))
        .py(py)?;
    frames.iter().map(|f| frame_dict(py, f)).collect()
}
