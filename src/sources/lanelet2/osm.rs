//! Streaming OSM XML reader: the nodes, ways and relations of a Lanelet2 file, with their tags,
//! read event by event (no DOM), every count checked against [`crate::limits`] before it grows.

use crate::error::{Error, Result};
use crate::limits::{
    LANELET2_MAX_DEPTH, LANELET2_MAX_MEMBERS, LANELET2_MAX_NODES, LANELET2_MAX_RELATIONS,
    LANELET2_MAX_TAGS, LANELET2_MAX_WAY_NODES, LANELET2_MAX_WAYS, check,
};
use quick_xml::events::{BytesStart, Event};
use std::collections::{HashMap, HashSet};
use std::io::BufRead;

/// A node: WGS84 position and the Autoware local-coordinate tags when present. A coordinate
/// that is not a finite number is `None`, with a warning naming the node and the value.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Node {
    pub lat: Option<f64>,
    pub lon: Option<f64>,
    pub local_x: Option<f64>,
    pub local_y: Option<f64>,
    pub ele: Option<f64>,
    /// Whether a `local_x` or `local_y` tag is there but not a finite number: the node cannot
    /// be placed (its lat/lon may be in another frame than its neighbours' local coordinates).
    pub bad_local: bool,
}

/// Tags of a way or relation, in file order.
pub(crate) type Tags = Vec<(String, String)>;

/// The value of tag `key`, if present (the last one wins, as in Lanelet2's attribute map).
pub(crate) fn tag<'t>(tags: &'t Tags, key: &str) -> Option<&'t str> {
    tags.iter()
        .rev()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

/// A way: its node references and tags.
#[derive(Clone, Debug, Default)]
pub(crate) struct Way {
    pub nodes: Vec<i64>,
    pub tags: Tags,
}

/// What a relation member refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MemberKind {
    Node,
    Way,
    Relation,
}

/// One member of a relation.
#[derive(Clone, Debug)]
pub(crate) struct Member {
    pub kind: MemberKind,
    pub id: i64,
    pub role: String,
}

/// A relation (lanelet, multipolygon area, regulatory element).
#[derive(Clone, Debug, Default)]
pub(crate) struct Relation {
    pub id: i64,
    pub members: Vec<Member>,
    pub tags: Tags,
}

/// Everything read from the file. Relations keep file order (the map order of lanes and
/// crosswalks); nodes and ways are looked up by id.
#[derive(Debug, Default)]
pub(crate) struct OsmData {
    pub nodes: HashMap<i64, Node>,
    pub ways: HashMap<i64, Way>,
    /// Way ids in file order.
    pub way_order: Vec<i64>,
    pub relations: Vec<Relation>,
    /// Problems that did not stop the reading (a repeated id, an element without an id, ...).
    pub warnings: Vec<String>,
    /// The ids of `relations` (a repeated relation is dropped).
    relation_ids: HashSet<i64>,
}

/// Where the reader stands with the document's root element.
enum Root {
    /// No element yet.
    NotSeen,
    /// Inside `<osm>`.
    Osm,
    /// `<osm>` was closed.
    Closed,
    /// The root is another element (the name): not an OSM file.
    Other(String),
}

/// The element being filled between its start and end tags.
enum Open {
    None,
    Node(i64, Node),
    Way(i64, Way),
    Relation(Relation),
}

/// Reads OSM XML from `input` (`name` names it in errors).
pub(crate) fn read(input: impl BufRead, name: &str) -> Result<OsmData> {
    let mut reader = quick_xml::Reader::from_reader(input);
    let mut data = OsmData::default();
    let mut buf = Vec::new();
    let mut depth: u64 = 0;
    let mut open = Open::None;
    let mut root = Root::NotSeen;
    loop {
        let event = reader.read_event_into(&mut buf).map_err(|e| {
            Error::format(
                name,
                format!("XML error at byte {}: {e}", reader.error_position()),
            )
        })?;
        let at = reader.buffer_position();
        match event {
            Event::Start(e) => {
                if depth == 0 {
                    enter_root(&mut root, &e, name)?;
                }
                depth += 1;
                check(
                    "LANELET2_MAX_DEPTH",
                    LANELET2_MAX_DEPTH,
                    "XML nesting depth",
                    name,
                    depth,
                )?;
                if matches!(root, Root::Osm) {
                    start(&e, &mut open, &mut data, name, false, at)?;
                }
            }
            Event::Empty(e) => {
                if depth == 0 {
                    enter_root(&mut root, &e, name)?;
                    if matches!(root, Root::Osm) {
                        root = Root::Closed;
                    }
                }
                check(
                    "LANELET2_MAX_DEPTH",
                    LANELET2_MAX_DEPTH,
                    "XML nesting depth",
                    name,
                    depth + 1,
                )?;
                if matches!(root, Root::Osm) {
                    start(&e, &mut open, &mut data, name, true, at)?;
                }
            }
            Event::End(e) => {
                depth = depth.saturating_sub(1);
                if matches!(root, Root::Osm) {
                    if matches!(e.name().as_ref(), "node" | "way" | "relation") {
                        close(&mut open, &mut data, name)?;
                    }
                    if depth == 0 {
                        close(&mut open, &mut data, name)?;
                        root = Root::Closed;
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    match root {
        Root::NotSeen => Err(Error::format(
            name,
            "empty file: no <osm> element (not a Lanelet2 map)",
        )),
        Root::Other(other) => Err(Error::format(
            name,
            format!("the root element is <{other}>, not <osm>: not a Lanelet2 (OSM) map"),
        )),
        Root::Osm | Root::Closed => {
            close(&mut open, &mut data, name)?;
            Ok(data)
        }
    }
}

/// Notes the document's root element `e`: `<osm>`, or another (which makes the file an error
/// at its end); a second root element after `</osm>` is an error at once.
fn enter_root(root: &mut Root, e: &BytesStart<'_>, name: &str) -> Result<()> {
    let element = e.name().as_ref().to_owned();
    match root {
        Root::NotSeen if element == "osm" => *root = Root::Osm,
        Root::NotSeen => *root = Root::Other(element),
        Root::Closed => {
            return Err(Error::format(
                name,
                format!("a second root element <{element}> after </osm>"),
            ));
        }
        Root::Osm | Root::Other(_) => {}
    }
    Ok(())
}

/// The attributes `keys` of `e`, as strings (absent → `None`).
fn attributes<const N: usize>(
    e: &BytesStart<'_>,
    keys: [&str; N],
    name: &str,
) -> Result<[Option<String>; N]> {
    let mut out: [Option<String>; N] = std::array::from_fn(|_| None);
    for attr in e.attributes() {
        let attr = attr.map_err(|err| Error::format(name, format!("XML attribute: {err}")))?;
        if let Some(i) = keys.iter().position(|k| *k == attr.key.as_ref()) {
            let value = attr
                .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .map_err(|err| Error::format(name, format!("XML attribute value: {err}")))?;
            out[i] = Some(value.into_owned());
        }
    }
    Ok(out)
}

fn parse_id(value: Option<String>, what: &str, name: &str) -> Result<i64> {
    let value = value.ok_or_else(|| Error::format(name, format!("a <{what}> has no id")))?;
    value
        .trim()
        .parse()
        .map_err(|_| Error::format(name, format!("<{what}> id `{value}` is not an integer")))
}

/// A finite number, or `None` (absent, unparsable or non-finite values are treated alike).
fn parse_f64(value: Option<&str>) -> Option<f64> {
    value
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|v| v.is_finite())
}

/// Coordinate `key` of node `id`: a finite number, or `None` with a warning naming the node,
/// the key, the value and what follows (`then`) when the value is there but not a number.
fn coordinate(
    value: Option<&str>,
    id: i64,
    key: &str,
    then: &str,
    warnings: &mut Vec<String>,
) -> Option<f64> {
    let v = value?;
    let parsed = parse_f64(Some(v));
    if parsed.is_none() {
        warnings.push(format!(
            "node {id}: {key} `{v}` is not a finite number; {then}"
        ));
    }
    parsed
}

/// What follows from a node's unusable lat/lon.
const BAD_LAT_LON: &str = "only local_x/local_y can place the node";

impl Open {
    /// The element being filled, for messages.
    fn what(&self) -> String {
        match self {
            Open::None => "the file".into(),
            Open::Node(id, _) => format!("node {id}"),
            Open::Way(id, _) => format!("way {id}"),
            Open::Relation(rel) => format!("relation {}", rel.id),
        }
    }
}

fn start(
    e: &BytesStart<'_>,
    open: &mut Open,
    data: &mut OsmData,
    name: &str,
    empty: bool,
    position: u64,
) -> Result<()> {
    match e.name().as_ref() {
        "node" => {
            close(open, data, name)?;
            let [id, lat, lon] = attributes(e, ["id", "lat", "lon"], name)?;
            let id = parse_id(id, "node", name)?;
            let w = &mut data.warnings;
            let node = Node {
                lat: coordinate(lat.as_deref(), id, "lat", BAD_LAT_LON, w),
                lon: coordinate(lon.as_deref(), id, "lon", BAD_LAT_LON, w),
                ..Node::default()
            };
            *open = Open::Node(id, node);
        }
        "way" => {
            close(open, data, name)?;
            let [id] = attributes(e, ["id"], name)?;
            *open = Open::Way(parse_id(id, "way", name)?, Way::default());
        }
        "relation" => {
            close(open, data, name)?;
            let [id] = attributes(e, ["id"], name)?;
            *open = Open::Relation(Relation {
                id: parse_id(id, "relation", name)?,
                ..Relation::default()
            });
        }
        "nd" => {
            if !matches!(open, Open::Way(..)) {
                data.warnings.push(format!(
                    "an <nd> outside a <way> (at byte {}); ignored",
                    position
                ));
            }
            if let Open::Way(id, way) = open {
                let [r] = attributes(e, ["ref"], name)?;
                let r = parse_id(r, "nd", name)?;
                check(
                    "LANELET2_MAX_WAY_NODES",
                    LANELET2_MAX_WAY_NODES,
                    "node references",
                    format_args!("{name}: way {id}"),
                    way.nodes.len() as u64 + 1,
                )?;
                way.nodes.push(r);
            }
        }
        "member" => {
            if !matches!(open, Open::Relation(_)) {
                data.warnings.push(format!(
                    "a <member> outside a <relation> (at byte {}); ignored",
                    position
                ));
            }
            if let Open::Relation(rel) = open {
                let [kind, r, role] = attributes(e, ["type", "ref", "role"], name)?;
                let kind = match kind.as_deref() {
                    Some("node") => MemberKind::Node,
                    Some("way") => MemberKind::Way,
                    Some("relation") => MemberKind::Relation,
                    other => {
                        data.warnings.push(format!(
                            "relation {}: member of unknown type {other:?} skipped",
                            rel.id
                        ));
                        return Ok(());
                    }
                };
                let r = parse_id(r, "member", name)?;
                let role = role.unwrap_or_default();
                if kind == MemberKind::Relation && r == rel.id {
                    data.warnings.push(format!(
                        "relation {}: member `{role}` is the relation itself; ignored",
                        rel.id
                    ));
                    return Ok(());
                }
                check(
                    "LANELET2_MAX_MEMBERS",
                    LANELET2_MAX_MEMBERS,
                    "members",
                    format_args!("{name}: relation {}", rel.id),
                    rel.members.len() as u64 + 1,
                )?;
                rel.members.push(Member { kind, id: r, role });
            }
        }
        "tag" => {
            let [k, v] = attributes(e, ["k", "v"], name)?;
            let (Some(k), Some(v)) = (k, v) else {
                data.warnings.push(format!(
                    "{}: a <tag> without k or v (at byte {}); ignored",
                    open.what(),
                    position
                ));
                return Ok(());
            };
            match open {
                Open::Node(id, node) => {
                    let (id, w) = (*id, &mut data.warnings);
                    match k.as_str() {
                        "local_x" | "local_y" => {
                            let value = coordinate(Some(&v), id, &k, "the node is skipped", w);
                            node.bad_local |= value.is_none();
                            if k == "local_x" {
                                node.local_x = value;
                            } else {
                                node.local_y = value;
                            }
                        }
                        "ele" => node.ele = coordinate(Some(&v), id, "ele", "z = 0 is used", w),
                        _ => {}
                    }
                }
                Open::Way(id, Way { tags, .. }) | Open::Relation(Relation { id, tags, .. }) => {
                    check(
                        "LANELET2_MAX_TAGS",
                        LANELET2_MAX_TAGS,
                        "tags",
                        format_args!("{name}: element {id}"),
                        tags.len() as u64 + 1,
                    )?;
                    tags.push((k, v));
                }
                Open::None => {}
            }
        }
        _ => {}
    }
    if empty && matches!(e.name().as_ref(), "node" | "way" | "relation") {
        close(open, data, name)?;
    }
    Ok(())
}

/// Stores the element being filled, if any (a repeated id: the later element wins, with a
/// warning).
fn close(open: &mut Open, data: &mut OsmData, name: &str) -> Result<()> {
    match std::mem::replace(open, Open::None) {
        Open::None => {}
        Open::Node(id, node) => {
            check(
                "LANELET2_MAX_NODES",
                LANELET2_MAX_NODES,
                "nodes",
                name,
                data.nodes.len() as u64 + 1,
            )?;
            if data.nodes.insert(id, node).is_some() {
                data.warnings
                    .push(format!("node {id} appears twice; the later one is used"));
            }
        }
        Open::Way(id, way) => {
            check(
                "LANELET2_MAX_WAYS",
                LANELET2_MAX_WAYS,
                "ways",
                name,
                data.ways.len() as u64 + 1,
            )?;
            if data.ways.insert(id, way).is_some() {
                data.warnings
                    .push(format!("way {id} appears twice; the later one is used"));
            } else {
                data.way_order.push(id);
            }
        }
        Open::Relation(rel) => {
            check(
                "LANELET2_MAX_RELATIONS",
                LANELET2_MAX_RELATIONS,
                "relations",
                name,
                data.relations.len() as u64 + 1,
            )?;
            if data.relation_ids.insert(rel.id) {
                data.relations.push(rel);
            } else {
                data.warnings.push(format!(
                    "relation {} appears twice; the first is used",
                    rel.id
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nodes_ways_relations_and_tags() {
        let xml = r#"<?xml version="1.0"?>
<osm version="0.6">
  <node id="1" lat="49.0" lon="8.4"><tag k="ele" v="1.5"/><tag k="local_x" v="10"/></node>
  <node id="2" lat="49.001" lon="8.4"/>
  <way id="10"><nd ref="1"/><nd ref="2"/><tag k="type" v="line_thin"/><tag k="subtype" v="dashed"/></way>
  <relation id="100"><member type="way" ref="10" role="left"/><tag k="type" v="lanelet"/></relation>
</osm>"#;
        let d = read(xml.as_bytes(), "t").unwrap();
        assert_eq!(d.nodes.len(), 2);
        let n1 = d.nodes[&1];
        assert_eq!(
            (n1.lat, n1.lon, n1.ele, n1.local_x, n1.local_y),
            (Some(49.0), Some(8.4), Some(1.5), Some(10.0), None)
        );
        assert_eq!(d.ways[&10].nodes, vec![1, 2]);
        assert_eq!(tag(&d.ways[&10].tags, "subtype"), Some("dashed"));
        assert_eq!(d.relations.len(), 1);
        assert_eq!(d.relations[0].members[0].kind, MemberKind::Way);
        assert_eq!(d.relations[0].members[0].role, "left");
    }

    #[test]
    fn depth_and_counts_are_limited() {
        let deep = "<a>".repeat(100);
        let err = read(deep.as_bytes(), "deep").unwrap_err();
        assert!(err.to_string().contains("LANELET2_MAX_DEPTH"), "{err}");
        let bad = read("<osm><node lat='1'/></osm>".as_bytes(), "noid").unwrap_err();
        assert!(bad.to_string().contains("has no id"), "{bad}");
        let broken = read(
            "<osm><node id='1' lat='1' lon='2'></way></osm>".as_bytes(),
            "x",
        );
        assert!(broken.is_err());
    }
}
