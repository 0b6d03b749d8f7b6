//! The streaming XML walk the SUMO readers share: one call per element (its name and
//! attributes) and per end tag, with the file size, the nesting depth, an empty file, the root
//! element and a truncated file checked here.

use crate::error::{Error, Result};
use crate::limits::{SUMO_MAX_DEPTH, SUMO_MAX_FILE_BYTES, check};
use quick_xml::events::{BytesStart, Event};
use std::io::BufRead;
use std::path::Path;

/// One element's start: its name and attributes (file order, values unescaped).
pub(crate) struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
}

impl Element {
    /// The value of attribute `key`, if present.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// What the walk reports.
pub(crate) enum Step<'e> {
    /// An element starts (depth 1 is the root).
    Start(&'e Element, u64),
    /// An element ends (its name).
    End(&'e str),
}

/// Opens `path` for [`walk`], checking its size against [`SUMO_MAX_FILE_BYTES`].
pub(crate) fn open(path: &Path) -> Result<(impl BufRead + use<>, String)> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
    let name = path.display().to_string();
    check(
        "SUMO_MAX_FILE_BYTES",
        SUMO_MAX_FILE_BYTES,
        "file size",
        &name,
        len,
    )?;
    Ok((std::io::BufReader::with_capacity(1 << 16, file), name))
}

fn attributes(e: &BytesStart<'_>, name: &str) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for attr in e.attributes() {
        let attr = attr.map_err(|err| Error::format(name, format!("XML attribute: {err}")))?;
        let key = attr.key.as_ref().to_string();
        let value = attr
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| Error::format(name, format!("XML attribute value: {err}")))?;
        out.push((key, value.into_owned()));
    }
    Ok(out)
}

/// Walks the XML of `input` (at most [`SUMO_MAX_FILE_BYTES`] are read; `name` names it in
/// errors), calling `visit` for every element start and end. The root element must be one
/// of `roots` (`what` says what the file should be); an empty file, XML errors, nesting
/// deeper than [`SUMO_MAX_DEPTH`] and a file that ends inside an element are errors.
pub(crate) fn walk(
    input: impl BufRead,
    name: &str,
    roots: &[&str],
    what: &str,
    mut visit: impl FnMut(Step<'_>) -> Result<()>,
) -> Result<()> {
    let mut limited = input.take(SUMO_MAX_FILE_BYTES + 1);
    let mut reader = quick_xml::Reader::from_reader(&mut limited);
    let mut buf = Vec::new();
    let mut open: Vec<String> = Vec::new();
    let mut seen_root = false;
    loop {
        let event = reader.read_event_into(&mut buf).map_err(|e| {
            Error::format(
                name,
                format!("XML error at byte {}: {e}", reader.error_position()),
            )
        })?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(event, Event::Empty(_));
                let element = Element {
                    name: e.name().as_ref().to_string(),
                    attributes: attributes(e, name)?,
                };
                let depth = open.len() as u64 + 1;
                check(
                    "SUMO_MAX_DEPTH",
                    SUMO_MAX_DEPTH,
                    "XML nesting depth",
                    name,
                    depth,
                )?;
                if depth == 1 {
                    if seen_root {
                        return Err(Error::format(
                            name,
                            format!("a second root element <{}>", element.name),
                        ));
                    }
                    seen_root = true;
                    if !roots.contains(&element.name.as_str()) {
                        return Err(Error::format(
                            name,
                            format!(
                                "not {what}: the root element is <{}>, not <{}>",
                                element.name,
                                roots.join("> or <")
                            ),
                        ));
                    }
                }
                visit(Step::Start(&element, depth))?;
                if empty {
                    visit(Step::End(&element.name))?;
                } else {
                    open.push(element.name);
                }
            }
            Event::End(e) => {
                let closed = open.pop().ok_or_else(|| {
                    Error::format(name, "an end tag without its start tag".to_string())
                })?;
                if closed != e.name().as_ref() {
                    return Err(Error::format(
                        name,
                        format!("XML error: </{}> closes <{closed}>", e.name().as_ref()),
                    ));
                }
                visit(Step::End(&closed))?;
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    drop(reader);
    if limited.limit() == 0 {
        return Err(Error::Limit {
            name: "SUMO_MAX_FILE_BYTES",
            what: "file size".into(),
            input: name.into(),
            value: SUMO_MAX_FILE_BYTES + 1,
            limit: SUMO_MAX_FILE_BYTES,
        });
    }
    if !seen_root {
        return Err(Error::format(
            name,
            format!("empty file: no XML element (expected {what})"),
        ));
    }
    if let Some(inner) = open.last() {
        return Err(Error::format(
            name,
            format!("truncated: the file ends inside <{inner}>"),
        ));
    }
    Ok(())
}

/// A finite number from attribute `key` of `e`: `Ok(None)` when absent, an error naming
/// `item` when it is not a finite number.
pub(crate) fn number(
    e: &Element,
    key: &str,
    item: &dyn std::fmt::Display,
    name: &str,
) -> Result<Option<f64>> {
    match e.get(key) {
        None => Ok(None),
        Some(text) => match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(Error::format(
                name,
                format!("{item}: {key}=\"{text}\" is not a finite number"),
            )),
        },
    }
}

/// As [`number`], and the attribute must be there.
pub(crate) fn required(
    e: &Element,
    key: &str,
    item: &dyn std::fmt::Display,
    name: &str,
) -> Result<f64> {
    number(e, key, item, name)?
        .ok_or_else(|| Error::format(name, format!("{item}: no {key} attribute")))
}

/// As [`number`], and the value must not be negative (a size, a speed, a duration).
pub(crate) fn size(
    e: &Element,
    key: &str,
    item: &dyn std::fmt::Display,
    name: &str,
) -> Result<Option<f64>> {
    match number(e, key, item, name)? {
        Some(v) if v < 0.0 => Err(Error::format(
            name,
            format!("{item}: {key}=\"{v}\" is negative"),
        )),
        other => Ok(other),
    }
}

/// A non-negative integer from attribute `key`: `Ok(None)` when absent.
pub(crate) fn index(
    e: &Element,
    key: &str,
    item: &dyn std::fmt::Display,
    name: &str,
) -> Result<Option<u64>> {
    match e.get(key) {
        None => Ok(None),
        Some(text) => text.trim().parse::<u64>().map(Some).map_err(|_| {
            Error::format(
                name,
                format!("{item}: {key}=\"{text}\" is not a non-negative integer"),
            )
        }),
    }
}
