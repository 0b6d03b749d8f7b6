//! Python values ↔ the crate's frames, shared by the classes that take or give frames
//! (`Session.observe`, `Scenario.frames()`, `Tracks.frames()`, `read_tracks`), and the lock
//! they all use. Errors name the item, the key and the Python type found, never a Rust type.

use crate::errors::invalid;
use jam::scene::input::{MapPoint, TrafficSignal};
use jam::scene::{Frame, Object};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::{Mutex, MutexGuard};

/// Locks `m`. A panic elsewhere while it was held leaves nothing half-done here (the guarded
/// iterators and accumulators change state only in whole steps), so poisoning is ignored.
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The keys of an object dict.
const OBJECT_KEYS: [&str; 11] = [
    "id",
    "object_type",
    "x",
    "y",
    "z",
    "heading",
    "vx",
    "vy",
    "length",
    "width",
    "height",
];

/// The keys of a signal dict.
const SIGNAL_KEYS: [&str; 3] = ["lane", "state", "stop_point"];

/// A value a frame's field holds, with what it is called in Python for error messages.
pub(crate) trait Expected<'py>: Sized {
    /// What the field takes, in Python's words ("a number (float or int)").
    const EXPECTED: &'static str;
    /// `v` as `Self`, or `None` when it is not one.
    fn from_py(v: &Bound<'py, PyAny>) -> Option<Self>;
}

impl<'py> Expected<'py> for f64 {
    const EXPECTED: &'static str = "a number (float or int)";
    fn from_py(v: &Bound<'py, PyAny>) -> Option<Self> {
        // A str would convert through `float()`; only numbers are taken.
        if v.is_instance_of::<pyo3::types::PyString>() {
            return None;
        }
        v.extract().ok()
    }
}

impl<'py> Expected<'py> for i64 {
    const EXPECTED: &'static str = "an integer (int)";
    fn from_py(v: &Bound<'py, PyAny>) -> Option<Self> {
        v.extract().ok()
    }
}

impl<'py> Expected<'py> for i32 {
    const EXPECTED: &'static str = "an integer (int) in the 32-bit range";
    fn from_py(v: &Bound<'py, PyAny>) -> Option<Self> {
        v.extract().ok()
    }
}

impl<'py> Expected<'py> for Vec<f64> {
    const EXPECTED: &'static str = "a sequence of numbers";
    fn from_py(v: &Bound<'py, PyAny>) -> Option<Self> {
        if v.is_instance_of::<pyo3::types::PyString>() {
            return None;
        }
        let items: Vec<Bound<'py, PyAny>> = v.extract().ok()?;
        items.iter().map(f64::from_py).collect()
    }
}

/// The name of `v`'s Python type (`str`, `float`, `NoneType`, ...).
pub(crate) fn type_label(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

/// `v` as `T`; the error names `what` (the argument, or the item and key), what it takes and
/// the Python type it got.
pub(crate) fn value<'py, T: Expected<'py>>(v: &Bound<'py, PyAny>, what: &str) -> PyResult<T> {
    T::from_py(v).ok_or_else(|| {
        invalid(
            v.py(),
            format!("{what}: expected {}, got {}", T::EXPECTED, type_label(v)),
        )
    })
}

/// `d[key]` converted, or `None` when the key is absent; errors read `what['key']: ...`.
fn field<'py, T: Expected<'py>>(
    d: &Bound<'py, PyDict>,
    key: &str,
    what: &str,
) -> PyResult<Option<T>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) => value(&v, &format!("{what}['{key}']")).map(Some),
    }
}

/// `d[key]` converted; a missing key is an error.
fn required<'py, T: Expected<'py>>(d: &Bound<'py, PyDict>, key: &str, what: &str) -> PyResult<T> {
    field(d, key, what)?
        .ok_or_else(|| invalid(d.py(), format!("{what}: the key '{key}' is missing")))
}

/// Refuses keys outside `allowed` (a typo would otherwise be a silently missing field).
fn check_keys(d: &Bound<'_, PyDict>, allowed: &[&str], what: &str) -> PyResult<()> {
    for key in d.keys() {
        let name: String = key.str()?.extract()?;
        if !allowed.contains(&name.as_str()) {
            return Err(invalid(
                d.py(),
                format!(
                    "{what}: unknown key '{name}' (the keys are {})",
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// `items` as a list of dicts; errors name `what[i]` and the Python type found.
fn dict_items<'py>(items: &Bound<'py, PyAny>, what: &str) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let py = items.py();
    let iter = items.try_iter().map_err(|_| {
        invalid(
            py,
            format!(
                "{what}: expected a list of dicts, got {}",
                type_label(items)
            ),
        )
    })?;
    iter.enumerate()
        .map(|(i, item)| {
            let item = item?;
            item.cast_into::<PyDict>().map_err(|e| {
                invalid(
                    py,
                    format!(
                        "{what}[{i}]: expected a dict, got {}",
                        type_label(&e.into_inner())
                    ),
                )
            })
        })
        .collect()
}

/// One object dict of a frame (`what` names it: `objects[i]`).
fn read_object(d: &Bound<'_, PyDict>, what: &str) -> PyResult<Object> {
    check_keys(d, &OBJECT_KEYS, what)?;
    let f32_of = |key: &str| -> PyResult<f32> { Ok(required::<f64>(d, key, what)? as f32) };
    Ok(Object {
        id: required(d, "id", what)?,
        object_type: required(d, "object_type", what)?,
        x: required(d, "x", what)?,
        y: required(d, "y", what)?,
        z: field(d, "z", what)?.unwrap_or(0.0),
        heading: f32_of("heading")?,
        vx: f32_of("vx")?,
        vy: f32_of("vy")?,
        length: f32_of("length")?,
        width: f32_of("width")?,
        height: f32_of("height")?,
    })
}

/// One signal dict of a frame (`what` names it: `signals[i]`).
fn read_signal(d: &Bound<'_, PyDict>, what: &str) -> PyResult<TrafficSignal> {
    check_keys(d, &SIGNAL_KEYS, what)?;
    let point: Vec<f64> = required(d, "stop_point", what)?;
    if !(2..=3).contains(&point.len()) {
        return Err(invalid(
            d.py(),
            format!(
                "{what}['stop_point']: has {} values, not (x, y) or (x, y, z)",
                point.len()
            ),
        ));
    }
    Ok(TrafficSignal {
        lane: required(d, "lane", what)?,
        state: required(d, "state", what)?,
        stop_point: MapPoint {
            x: point[0],
            y: point[1],
            z: point.get(2).copied().unwrap_or(0.0),
        },
    })
}

/// The frame of `Session.observe`'s arguments.
pub(crate) fn read_frame(
    time: &Bound<'_, PyAny>,
    objects: &Bound<'_, PyAny>,
    signals: Option<&Bound<'_, PyAny>>,
) -> PyResult<Frame> {
    let mut frame = Frame {
        time: value(time, "time")?,
        objects: Vec::new(),
        signals: Vec::new(),
    };
    for (i, d) in dict_items(objects, "objects")?.iter().enumerate() {
        frame
            .objects
            .push(read_object(d, &format!("objects[{i}]"))?);
    }
    if let Some(signals) = signals.filter(|s| !s.is_none()) {
        for (i, d) in dict_items(signals, "signals")?.iter().enumerate() {
            frame
                .signals
                .push(read_signal(d, &format!("signals[{i}]"))?);
        }
    }
    Ok(frame)
}

/// A frame as `Session.observe` takes it: `{time, objects, signals}`.
pub(crate) fn frame_dict<'py>(py: Python<'py>, f: &Frame) -> PyResult<Bound<'py, PyDict>> {
    let objects = PyList::empty(py);
    for o in &f.objects {
        let d = PyDict::new(py);
        d.set_item("id", o.id)?;
        d.set_item("object_type", o.object_type)?;
        d.set_item("x", o.x)?;
        d.set_item("y", o.y)?;
        d.set_item("z", o.z)?;
        d.set_item("heading", f64::from(o.heading))?;
        d.set_item("vx", f64::from(o.vx))?;
        d.set_item("vy", f64::from(o.vy))?;
        d.set_item("length", f64::from(o.length))?;
        d.set_item("width", f64::from(o.width))?;
        d.set_item("height", f64::from(o.height))?;
        objects.append(d)?;
    }
    let signals = PyList::empty(py);
    for s in &f.signals {
        let d = PyDict::new(py);
        d.set_item("lane", s.lane)?;
        d.set_item("state", s.state)?;
        let p = &s.stop_point;
        d.set_item("stop_point", (p.x, p.y, p.z))?;
        signals.append(d)?;
    }
    let d = PyDict::new(py);
    d.set_item("time", f.time)?;
    d.set_item("objects", objects)?;
    d.set_item("signals", signals)?;
    Ok(d)
}
