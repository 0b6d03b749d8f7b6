//! Relation members checked against their roles: a member of the wrong kind for its role (a
//! lanelet's `left` that is a node, a regulatory element's `refers` that is a relation, ...)
//! is ignored by the conversion, and named here with a warning; so is a role the conversion
//! reads once but that appears several times.

use super::osm::{Member, MemberKind, OsmData, Relation, tag};

/// The kind each role the conversion reads must have, by relation type (and regulatory
/// subtype); roles not listed are not read.
fn expected_kind(rel: &Relation, role: &str) -> Option<MemberKind> {
    match (tag(&rel.tags, "type"), role) {
        (Some("lanelet"), "left" | "right" | "centerline") => Some(MemberKind::Way),
        (Some("lanelet"), "regulatory_element") => Some(MemberKind::Relation),
        (Some("multipolygon"), "outer" | "inner") => Some(MemberKind::Way),
        (Some("regulatory_element"), "ref_line") => Some(MemberKind::Way),
        (Some("regulatory_element"), "refers") => matches!(
            tag(&rel.tags, "subtype"),
            Some("traffic_light" | "traffic_sign" | "speed_limit")
        )
        .then_some(MemberKind::Way),
        _ => None,
    }
}

/// The roles of a lanelet that the conversion takes once (the first).
const SINGLE_ROLES: [&str; 3] = ["left", "right", "centerline"];

/// What a relation is called in messages (`lanelet 5`, `regulatory element 7`, ...).
pub(crate) fn describe(rel: &Relation) -> String {
    match tag(&rel.tags, "type") {
        Some("lanelet") => format!("lanelet {}", rel.id),
        Some("regulatory_element") => format!("regulatory element {}", rel.id),
        Some("multipolygon") => format!("area {}", rel.id),
        _ => format!("relation {}", rel.id),
    }
}

fn kind_name(kind: MemberKind) -> &'static str {
    match kind {
        MemberKind::Node => "node",
        MemberKind::Way => "way",
        MemberKind::Relation => "relation",
    }
}

/// Warnings for the members of every relation that the conversion will ignore.
pub(crate) fn check(data: &OsmData) -> Vec<String> {
    let mut warnings = Vec::new();
    for rel in &data.relations {
        for Member { kind, id, role } in &rel.members {
            if let Some(expected) = expected_kind(rel, role)
                && expected != *kind
            {
                warnings.push(format!(
                    "{}: member `{role}` is {} {id}, not a {}; ignored",
                    describe(rel),
                    kind_name(*kind),
                    kind_name(expected)
                ));
            }
        }
        if tag(&rel.tags, "type") != Some("lanelet") {
            continue;
        }
        for role in SINGLE_ROLES {
            let ways: Vec<i64> = rel
                .members
                .iter()
                .filter(|m| m.kind == MemberKind::Way && m.role == role)
                .map(|m| m.id)
                .collect();
            if ways.len() > 1 {
                warnings.push(format!(
                    "lanelet {}: {} `{role}` ways ({ways:?}); the first, way {}, is used",
                    rel.id,
                    ways.len(),
                    ways[0]
                ));
            }
        }
    }
    warnings
}
