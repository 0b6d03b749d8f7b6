//! The mapping tables: Lanelet2 tags → WOMD map types. Each decision is documented at its line.

use super::osm::{Tags, tag};
use crate::scene::input::{lane_type, road_edge_type, road_line_type};

/// What a way (line string) becomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum WayKind {
    /// A painted road line of this WOMD type.
    RoadLine(i32),
    /// A road edge of this WOMD type.
    RoadEdge(i32),
    /// A stop line: a stop sign, or a traffic light's stop line when a light refers to it.
    StopLine,
    /// A zebra marking: a crosswalk polygon (unless it bounds a crosswalk lanelet).
    Zebra,
    /// Nothing in the WOMD map; the reason is counted in the summary.
    Skipped(&'static str),
}

/// The kind of a way from its `type`, `subtype` and `color` tags.
pub(crate) fn way_kind(tags: &Tags) -> WayKind {
    use road_line_type::*;
    // `area=yes` ways are polygons (areas' outlines), never lines.
    if tag(tags, "area").is_some_and(is_true) {
        return WayKind::Skipped("way with area=yes (a polygon)");
    }
    let subtype = tag(tags, "subtype").unwrap_or("");
    let yellow = tag(tags, "color").is_some_and(|c| c.eq_ignore_ascii_case("yellow"));
    match tag(tags, "type").unwrap_or("") {
        // Painted lines: thin and thick are one class in WOMD. The dash pattern and colour
        // (white unless `color=yellow`) pick the type; WOMD has no broken double white and no
        // white passing line, so those become the nearest stricter white type.
        "line_thin" | "line_thick" => WayKind::RoadLine(match (subtype, yellow) {
            ("dashed", false) => BROKEN_SINGLE_WHITE,
            ("solid", false) => SOLID_SINGLE_WHITE,
            ("solid_solid", false) => SOLID_DOUBLE_WHITE,
            // One solid and one broken line: WOMD's white has no passing type; a solid part
            // forbids crossing from one side, so the double solid stands for it.
            ("solid_dashed" | "dashed_solid", false) => SOLID_DOUBLE_WHITE,
            ("dashed_dashed", false) => BROKEN_SINGLE_WHITE,
            ("dashed", true) => BROKEN_SINGLE_YELLOW,
            ("solid", true) => SOLID_SINGLE_YELLOW,
            ("solid_solid", true) => SOLID_DOUBLE_YELLOW,
            ("solid_dashed" | "dashed_solid", true) => PASSING_DOUBLE_YELLOW,
            ("dashed_dashed", true) => BROKEN_DOUBLE_YELLOW,
            // A painted line of unknown pattern.
            _ => UNKNOWN,
        }),
        // The dashed line that separates a bike lane from the road.
        "bike_marking" => WayKind::RoadLine(BROKEN_SINGLE_WHITE),
        // Zig-zag no-parking markings: painted, but no WOMD line type describes them.
        "zig-zag" => WayKind::RoadLine(UNKNOWN),
        // Physical borders of the drivable area: WOMD road edges (boundary, not median: a
        // Lanelet2 line does not say which side the road is on).
        "road_border" | "curbstone" | "guard_rail" | "wall" | "fence" => {
            WayKind::RoadEdge(road_edge_type::BOUNDARY)
        }
        "stop_line" => WayKind::StopLine,
        "zebra_marking" => WayKind::Zebra,
        // A lane border with no marking (e.g. through an intersection): neither line nor edge.
        "virtual" => WayKind::Skipped("virtual line (neither road line nor edge)"),
        // The dashed outline of a pedestrian crossing: the crosswalk comes from its lanelet.
        "pedestrian_marking" => {
            WayKind::Skipped("pedestrian_marking (the crosswalk comes from its lanelet)")
        }
        "traffic_light" | "traffic_sign" | "light_bulbs" | "symbol" => {
            WayKind::Skipped("traffic light, sign or symbol (not a line)")
        }
        "" => WayKind::Skipped("way without a type (an area outline or helper)"),
        _ => WayKind::Skipped("way of another type (rail, keepout, ...)"),
    }
}

/// Lanelet2's boolean attribute values.
pub(crate) fn is_true(v: &str) -> bool {
    matches!(v.trim().to_ascii_lowercase().as_str(), "yes" | "true" | "1")
}

fn is_false(v: &str) -> bool {
    matches!(v.trim().to_ascii_lowercase().as_str(), "no" | "false" | "0")
}

/// What a lanelet becomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LaneletKind {
    /// A lane of this WOMD lane type.
    Lane(i32),
    /// A crosswalk polygon.
    Crosswalk,
    /// Nothing (walkways, rails, ...); the reason is counted in the summary.
    Skipped(&'static str),
}

/// Whether `participant` may use the lanelet by its `participant:*` tags (Lanelet2's
/// override rule: once any `participant:` tag is present, only those set to yes may), or
/// `None` when no such tag is present.
fn participant_override(tags: &Tags, participant: &str) -> Option<bool> {
    let key = format!("participant:{participant}");
    if let Some(v) = tag(tags, &key) {
        return Some(is_true(v));
    }
    tags.iter()
        .any(|(k, _)| k.starts_with("participant:"))
        .then_some(false)
}

/// The kind of a lanelet from its `subtype` and `participant:*` tags. The `location` tag
/// (urban, nonurban) does not change the type: WOMD's types say what the lane is, not where.
pub(crate) fn lanelet_kind(tags: &Tags) -> LaneletKind {
    let subtype = tag(tags, "subtype").unwrap_or("road");
    match subtype {
        "crosswalk" => return LaneletKind::Crosswalk,
        "walkway" | "stairs" => return LaneletKind::Skipped("walkway lanelet (pedestrians only)"),
        "rail" | "tram" => return LaneletKind::Skipped("rail or tram lanelet"),
        _ => {}
    }
    let default_vehicle = matches!(
        subtype,
        "road" | "highway" | "play_street" | "bus_lane" | "emergency_lane" | "exit"
    );
    let vehicles = participant_override(tags, "vehicle").unwrap_or(default_vehicle);
    let bicycles = participant_override(tags, "bicycle").unwrap_or(subtype == "bicycle_lane");
    if vehicles {
        // `highway` (motorway-like) lanelets are WOMD freeways; every other lanelet vehicles
        // may use is a surface street.
        LaneletKind::Lane(if subtype == "highway" {
            lane_type::FREEWAY
        } else {
            lane_type::SURFACE_STREET
        })
    } else if bicycles {
        // Bicycle lanes, and road lanelets open to bicycles but not to vehicles.
        LaneletKind::Lane(lane_type::BIKE_LANE)
    } else {
        LaneletKind::Skipped("lanelet that neither vehicles nor bicycles may use")
    }
}

/// Whether the lanelet may be driven against its bounds' direction too: `one_way=no`
/// (or `one_way:vehicle` / `one_way:bicycle` for its users). Lanelet2's default is one way.
pub(crate) fn two_way(tags: &Tags, lane_type_value: i32) -> bool {
    let participant = if lane_type_value == lane_type::BIKE_LANE {
        "one_way:bicycle"
    } else {
        "one_way:vehicle"
    };
    tag(tags, participant)
        .or_else(|| tag(tags, "one_way"))
        .is_some_and(is_false)
}

/// km/h per mph.
const KMH_PER_MPH: f64 = 1.609_344;

/// A speed as Lanelet2 writes it, in mph: a number with an optional unit, km/h when it has
/// none (Lanelet2's `Attribute::asVelocity`): `50`, `50 km/h`, `50kmh`, `30 mph`, `13.9 mps`,
/// `13.9 m/s`. `None` when it is not a finite, non-negative speed.
pub(crate) fn speed_mph(text: &str) -> Option<f64> {
    let text = text.trim();
    let split = text
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+'))
        .unwrap_or(text.len());
    let (number, unit) = text.split_at(split);
    let value: f64 = number.trim().parse().ok()?;
    let mph = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "kmh" | "km/h" | "kph" => value / KMH_PER_MPH,
        "mph" | "mi/h" => value,
        "mps" | "m/s" => value * 3600.0 / 1609.344,
        _ => return None,
    };
    (mph.is_finite() && mph >= 0.0).then_some(mph)
}

/// The speed (mph) a German speed-limit sign type names, as Lanelet2's German traffic rules
/// read them (`de274-60` is 60 km/h, `de274` and the zone sign `de274_1` 30 km/h, `de310` the
/// town sign 50 km/h), else the sign type read as a speed (`50 km/h`).
pub(crate) fn sign_speed_mph(sign: &str) -> Option<f64> {
    let kmh = match sign {
        "de274" | "de274_1" => Some(30.0),
        "de274_1-20" => Some(20.0),
        "de310" => Some(50.0),
        _ => sign
            .strip_prefix("de274-")
            .and_then(|v| v.parse::<f64>().ok()),
    };
    match kmh {
        Some(kmh) => Some(kmh / KMH_PER_MPH),
        None => speed_mph(sign),
    }
}

/// Whether a traffic-sign type is a stop sign (German `de206`, US `R1-1`, or plain `stop`).
pub(crate) fn is_stop_sign(sign: &str) -> bool {
    let s = sign.to_ascii_lowercase();
    matches!(
        s.as_str(),
        "de206" | "usr1-1" | "us_r1-1" | "r1-1" | "stop" | "stop_sign"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tags(pairs: &[(&str, &str)]) -> Tags {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn line_types() {
        use road_line_type::*;
        let k = |t: &[(&str, &str)]| way_kind(&tags(t));
        assert_eq!(
            k(&[("type", "line_thin"), ("subtype", "dashed")]),
            WayKind::RoadLine(BROKEN_SINGLE_WHITE)
        );
        assert_eq!(
            k(&[("type", "line_thick"), ("subtype", "solid")]),
            WayKind::RoadLine(SOLID_SINGLE_WHITE)
        );
        assert_eq!(
            k(&[
                ("type", "line_thin"),
                ("subtype", "solid_solid"),
                ("color", "yellow")
            ]),
            WayKind::RoadLine(SOLID_DOUBLE_YELLOW)
        );
        assert_eq!(
            k(&[("type", "curbstone"), ("subtype", "high")]),
            WayKind::RoadEdge(1)
        );
        assert!(matches!(k(&[("type", "virtual")]), WayKind::Skipped(_)));
        assert_eq!(k(&[("type", "stop_line")]), WayKind::StopLine);
    }

    #[test]
    fn lanelet_types_and_direction() {
        let k = |t: &[(&str, &str)]| lanelet_kind(&tags(t));
        assert_eq!(
            k(&[("subtype", "highway")]),
            LaneletKind::Lane(lane_type::FREEWAY)
        );
        assert_eq!(
            k(&[("subtype", "road")]),
            LaneletKind::Lane(lane_type::SURFACE_STREET)
        );
        assert_eq!(
            k(&[("subtype", "bicycle_lane")]),
            LaneletKind::Lane(lane_type::BIKE_LANE)
        );
        assert_eq!(
            k(&[("subtype", "road"), ("participant:bicycle", "yes")]),
            LaneletKind::Lane(lane_type::BIKE_LANE)
        );
        assert_eq!(k(&[("subtype", "crosswalk")]), LaneletKind::Crosswalk);
        assert!(matches!(
            k(&[("subtype", "walkway")]),
            LaneletKind::Skipped(_)
        ));
        assert!(two_way(&tags(&[("one_way", "no")]), 2));
        assert!(!two_way(&tags(&[]), 2));
    }

    #[test]
    fn speeds_with_units() {
        let close = |a: Option<f64>, b: f64| a.is_some_and(|a| (a - b).abs() < 1e-9);
        assert!(close(speed_mph("50"), 50.0 / 1.609344));
        assert!(close(speed_mph("50 km/h"), 50.0 / 1.609344));
        assert!(close(speed_mph("30mph"), 30.0));
        assert!(close(speed_mph("10 mps"), 36.0 / 1.609344));
        assert!(speed_mph("fast").is_none());
        assert!(speed_mph("-5").is_none());
        assert!(close(sign_speed_mph("de274-60"), 60.0 / 1.609344));
        assert!(close(sign_speed_mph("de274_1"), 30.0 / 1.609344));
        assert!(is_stop_sign("de206"));
    }
}
