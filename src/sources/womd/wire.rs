//! A pre-scan of a serialized `Scenario` proto: counts the entries of every repeated field that
//! [`super::proto`] decodes, and checks them against the limits in [`crate::limits`], before
//! `prost` decodes (and allocates) anything.
//!
//! `prost` decodes a whole message at once, and an entry can cost far more decoded than encoded
//! (an empty `ObjectState` is 2 bytes in the record and 56 bytes decoded), so the record length
//! alone does not bound what decoding allocates. The scan walks the protobuf wire format with
//! the schema of [`super::proto`] — the same fields `prost` will read, packed and unpacked
//! encodings of repeated scalars alike, repeated occurrences of a sub-message summed (an upper
//! bound of what `prost` merges) — in one pass without allocating. Unknown fields are skipped
//! as `prost` skips them; a malformed wire format is reported as not being a Scenario.

use crate::error::{Error, Result};
use crate::limits::{
    MAX_DYNAMIC_MAP_STATES, MAX_LANE_LINKS, MAX_MAP_FEATURES, MAX_MAP_POINTS,
    MAX_OBJECTS_OF_INTEREST, MAX_POLYLINE_POINTS, MAX_SCENARIO_ELEMENTS, MAX_SCENARIO_STATES,
    MAX_SIGNALS_PER_STEP, MAX_TRACK_STATES, MAX_TRACKS, MAX_TRACKS_TO_PREDICT, check,
};

/// One field's value on the wire.
enum Value<'a> {
    /// Wire type 0.
    Varint,
    /// Wire type 2: the payload.
    Len(&'a [u8]),
    /// Wire types 1 and 5, and skipped groups (3 .. 4).
    Other,
}

/// A cursor over one message's bytes.
struct Wire<'a> {
    buf: &'a [u8],
    pos: usize,
}

type Malformed = &'static str;

impl<'a> Wire<'a> {
    fn new(buf: &'a [u8]) -> Self {
        Wire { buf, pos: 0 }
    }

    fn varint(&mut self) -> Result<u64, Malformed> {
        let mut value = 0u64;
        for i in 0..10 {
            let Some(&byte) = self.buf.get(self.pos) else {
                return Err("truncated varint");
            };
            self.pos += 1;
            value |= u64::from(byte & 0x7f) << (7 * i);
            if byte & 0x80 == 0 {
                return Ok(value);
            }
        }
        Err("varint longer than 10 bytes")
    }

    fn bytes(&mut self, n: u64) -> Result<&'a [u8], Malformed> {
        let rest = self.buf.len() - self.pos;
        let n = usize::try_from(n)
            .ok()
            .filter(|&n| n <= rest)
            .ok_or("length past the end of the message")?;
        let out = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(out)
    }

    /// A field key: (field number, wire type).
    fn key(&mut self) -> Result<(u32, u8), Malformed> {
        let key = self.varint()?;
        let field = u32::try_from(key >> 3).map_err(|_| "field number out of range")?;
        if field == 0 {
            return Err("field number 0");
        }
        Ok((field, (key & 7) as u8))
    }

    /// Skips the rest of a group started by `field` (nested groups included).
    fn skip_group(&mut self, field: u32) -> Result<(), Malformed> {
        let mut open = vec![field];
        while let Some(&top) = open.last() {
            if self.pos >= self.buf.len() {
                return Err("unterminated group");
            }
            let (f, wire) = self.key()?;
            match wire {
                0 => {
                    self.varint()?;
                }
                1 => {
                    self.bytes(8)?;
                }
                2 => {
                    let n = self.varint()?;
                    self.bytes(n)?;
                }
                3 => open.push(f),
                4 if f == top => {
                    open.pop();
                }
                4 => return Err("mismatched end of group"),
                5 => {
                    self.bytes(4)?;
                }
                _ => return Err("invalid wire type"),
            }
        }
        Ok(())
    }

    /// The next field, `None` at the end of the message.
    fn field(&mut self) -> Result<Option<(u32, Value<'a>)>, Malformed> {
        if self.pos >= self.buf.len() {
            return Ok(None);
        }
        let (field, wire) = self.key()?;
        let value = match wire {
            0 => {
                self.varint()?;
                Value::Varint
            }
            1 => {
                self.bytes(8)?;
                Value::Other
            }
            2 => {
                let n = self.varint()?;
                Value::Len(self.bytes(n)?)
            }
            3 => {
                self.skip_group(field)?;
                Value::Other
            }
            4 => return Err("end of group without a start"),
            5 => {
                self.bytes(4)?;
                Value::Other
            }
            _ => return Err("invalid wire type"),
        };
        Ok(Some((field, value)))
    }
}

/// Entries of a repeated scalar field in one occurrence: 1 unpacked, or the varints of a packed
/// payload.
fn scalar_entries(value: &Value<'_>) -> u64 {
    match value {
        Value::Varint => 1,
        Value::Len(payload) => payload.iter().filter(|&&b| b & 0x80 == 0).count() as u64,
        Value::Other => 0,
    }
}

/// The running counts of one scenario, checked as they grow.
struct Scan<'s> {
    source: &'s str,
    elements: u64,
    states: u64,
    map_points: u64,
}

/// Returns `Err(Malformed)` or `Err(Error)` from the scan functions.
enum Stop {
    Malformed(Malformed),
    Limit(Error),
}

impl From<Malformed> for Stop {
    fn from(m: Malformed) -> Self {
        Stop::Malformed(m)
    }
}

impl From<Error> for Stop {
    fn from(e: Error) -> Self {
        Stop::Limit(e)
    }
}

type Step = std::result::Result<(), Stop>;

impl Scan<'_> {
    fn limit(&self, name: &'static str, limit: u64, what: &str, place: &str, value: u64) -> Step {
        if value <= limit {
            return Ok(());
        }
        let input = if place.is_empty() {
            self.source.to_string()
        } else {
            format!("{}: {place}", self.source)
        };
        Ok(check(name, limit, what, input, value)?)
    }

    /// Counts `n` more entries of any repeated field.
    fn elements(&mut self, n: u64) -> Step {
        self.elements += n;
        self.limit(
            "MAX_SCENARIO_ELEMENTS",
            MAX_SCENARIO_ELEMENTS,
            "entries of repeated fields (all fields, all depths)",
            "",
            self.elements,
        )
    }

    fn scenario(&mut self, bytes: &[u8]) -> Step {
        let (mut tracks, mut steps, mut features, mut to_predict, mut interest) = (0, 0, 0, 0, 0);
        let mut wire = Wire::new(bytes);
        while let Some((field, value)) = wire.field()? {
            match (field, value) {
                (2, Value::Len(track)) => {
                    tracks += 1;
                    self.limit("MAX_TRACKS", MAX_TRACKS, "tracks", "", tracks)?;
                    self.elements(1)?;
                    self.track(track, tracks - 1)?;
                }
                (7, Value::Len(step)) => {
                    steps += 1;
                    self.limit(
                        "MAX_DYNAMIC_MAP_STATES",
                        MAX_DYNAMIC_MAP_STATES,
                        "dynamic_map_states",
                        "",
                        steps,
                    )?;
                    self.elements(1)?;
                    self.dynamic_state(step, steps - 1)?;
                }
                (8, Value::Len(feature)) => {
                    features += 1;
                    self.limit(
                        "MAX_MAP_FEATURES",
                        MAX_MAP_FEATURES,
                        "map_features",
                        "",
                        features,
                    )?;
                    self.elements(1)?;
                    self.map_feature(feature, features - 1)?;
                }
                (11, Value::Len(_)) => {
                    to_predict += 1;
                    self.limit(
                        "MAX_TRACKS_TO_PREDICT",
                        MAX_TRACKS_TO_PREDICT,
                        "tracks_to_predict",
                        "",
                        to_predict,
                    )?;
                    self.elements(1)?;
                }
                (4, value) => {
                    let n = scalar_entries(&value);
                    interest += n;
                    self.limit(
                        "MAX_OBJECTS_OF_INTEREST",
                        MAX_OBJECTS_OF_INTEREST,
                        "objects_of_interest",
                        "",
                        interest,
                    )?;
                    self.elements(n)?;
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn track(&mut self, bytes: &[u8], index: u64) -> Step {
        let mut states = 0;
        let mut wire = Wire::new(bytes);
        while let Some((field, value)) = wire.field()? {
            if let (3, Value::Len(_)) = (field, value) {
                states += 1;
                self.states += 1;
                if states > MAX_TRACK_STATES {
                    self.limit(
                        "MAX_TRACK_STATES",
                        MAX_TRACK_STATES,
                        "states",
                        &format!("track index {index}"),
                        states,
                    )?;
                }
                self.limit(
                    "MAX_SCENARIO_STATES",
                    MAX_SCENARIO_STATES,
                    "track states (all tracks)",
                    "",
                    self.states,
                )?;
                self.elements(1)?;
            }
        }
        Ok(())
    }

    fn dynamic_state(&mut self, bytes: &[u8], index: u64) -> Step {
        let mut lanes = 0;
        let mut wire = Wire::new(bytes);
        while let Some((field, value)) = wire.field()? {
            if let (1, Value::Len(_)) = (field, value) {
                lanes += 1;
                self.limit(
                    "MAX_SIGNALS_PER_STEP",
                    MAX_SIGNALS_PER_STEP,
                    "lane_states",
                    &format!("dynamic_map_states[{index}]"),
                    lanes,
                )?;
                self.elements(1)?;
            }
        }
        Ok(())
    }

    /// One map feature; the entries of every occurrence of its `feature_data` are summed.
    fn map_feature(&mut self, bytes: &[u8], index: u64) -> Step {
        // Points, then the link lists: entry, exit, left/right neighbours, left/right
        // boundaries, stop-sign lanes (indexed by field tag - 9 for lanes).
        let mut points = 0u64;
        let mut links = [0u64; 7];
        let place = format!("map feature index {index}");
        let mut wire = Wire::new(bytes);
        while let Some((field, value)) = wire.field()? {
            let Value::Len(data) = value else { continue };
            // (field of the points, whether the kind has lane links)
            let (points_field, kind) = match field {
                3 => (8, Kind::Lane),
                4 | 5 => (2, Kind::Plain),
                7 => (0, Kind::StopSign),
                8 => (1, Kind::Plain),
                _ => continue,
            };
            let mut inner = Wire::new(data);
            while let Some((f, v)) = inner.field()? {
                if f == points_field {
                    if let Value::Len(_) = v {
                        points += 1;
                        self.map_points += 1;
                        self.limit(
                            "MAX_POLYLINE_POINTS",
                            MAX_POLYLINE_POINTS,
                            "points",
                            &place,
                            points,
                        )?;
                        self.limit(
                            "MAX_MAP_POINTS",
                            MAX_MAP_POINTS,
                            "map points (all features)",
                            "",
                            self.map_points,
                        )?;
                        self.elements(1)?;
                    }
                    continue;
                }
                let (slot, n, what) = match (kind, f) {
                    (Kind::Lane, 9) => (0, scalar_entries(&v), "entry_lanes"),
                    (Kind::Lane, 10) => (1, scalar_entries(&v), "exit_lanes"),
                    (Kind::Lane, 11..=14) => (
                        (f - 9) as usize,
                        matches!(v, Value::Len(_)) as u64,
                        [
                            "left_neighbors",
                            "right_neighbors",
                            "left_boundaries",
                            "right_boundaries",
                        ][(f - 11) as usize],
                    ),
                    (Kind::StopSign, 1) => (6, scalar_entries(&v), "stop sign lanes"),
                    _ => continue,
                };
                links[slot] += n;
                self.limit("MAX_LANE_LINKS", MAX_LANE_LINKS, what, &place, links[slot])?;
                self.elements(n)?;
            }
        }
        Ok(())
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Lane,
    StopSign,
    Plain,
}

/// Checks the repeated-field counts of the serialized `Scenario` in `bytes` against the limits
/// (see the [module docs](self)). `source` names the record in errors.
pub fn check_scenario_counts(bytes: &[u8], source: &str) -> Result<()> {
    let mut scan = Scan {
        source,
        elements: 0,
        states: 0,
        map_points: 0,
    };
    match scan.scenario(bytes) {
        Ok(()) => Ok(()),
        Err(Stop::Limit(e)) => Err(e),
        Err(Stop::Malformed(m)) => Err(Error::Invalid(format!(
            "{source}: not a WOMD Scenario proto: {m}"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sources::womd::proto;
    use prost::Message;

    fn track(states: usize) -> proto::Track {
        proto::Track {
            id: 1,
            object_type: 1,
            states: vec![proto::ObjectState::default(); states],
        }
    }

    #[test]
    fn counts_match_what_prost_decodes() {
        let lane = proto::LaneCenter {
            polyline: vec![proto::MapPoint::default(); 5],
            entry_lanes: vec![1, 2, 3],
            exit_lanes: vec![4],
            left_boundaries: vec![proto::BoundarySegment::default(); 2],
            ..Default::default()
        };
        let scenario = proto::Scenario {
            scenario_id: "s".into(),
            tracks: vec![track(3), track(4)],
            map_features: vec![proto::MapFeature {
                id: 1,
                feature_data: Some(proto::FeatureData::Lane(lane)),
            }],
            objects_of_interest: vec![1, 2],
            tracks_to_predict: vec![proto::RequiredPrediction::default(); 2],
            ..Default::default()
        };
        let bytes = scenario.encode_to_vec();
        let mut scan = Scan {
            source: "test",
            elements: 0,
            states: 0,
            map_points: 0,
        };
        assert!(scan.scenario(&bytes).is_ok());
        assert_eq!(scan.states, 7);
        assert_eq!(scan.map_points, 5);
        // 2 tracks + 7 states + 1 feature + 5 points + 3 + 1 + 2 links + 2 + 2.
        assert_eq!(scan.elements, 25);
    }

    #[test]
    fn unpacked_and_packed_scalars_count_alike() {
        // objects_of_interest (field 4) as three unpacked varints and as one packed run.
        let unpacked = [0x20, 1, 0x20, 2, 0x20, 0x80, 0x01];
        let packed = [0x22, 4, 1, 2, 0x80, 0x01];
        for bytes in [&unpacked[..], &packed[..]] {
            let decoded = proto::Scenario::decode(bytes).unwrap();
            assert_eq!(decoded.objects_of_interest, [1, 2, 128]);
            let mut scan = Scan {
                source: "test",
                elements: 0,
                states: 0,
                map_points: 0,
            };
            assert!(scan.scenario(bytes).is_ok());
            assert_eq!(scan.elements, 3);
        }
    }

    #[test]
    fn malformed_wire_is_not_a_scenario() {
        for bytes in [&[0x0f, 0x00][..], &[0x12, 0x05, 0x00], &[0x80], &[0x00]] {
            let err = check_scenario_counts(bytes, "rec").unwrap_err().to_string();
            assert!(err.contains("not a WOMD Scenario proto"), "{err}");
        }
        // Unknown fields, groups included, are skipped as prost skips them.
        let group = [0xa3, 0x06, 0x08, 0x01, 0xa4, 0x06];
        assert!(proto::Scenario::decode(&group[..]).is_ok());
        assert!(check_scenario_counts(&group, "rec").is_ok());
    }
}
