//! `jam map`: a Lanelet2 map or a SUMO network → `ScenarioInput` JSON, with a summary of what
//! it became. Also the helpers the other commands use to read a Lanelet2 map and INTERACTION
//! tracks, or a SUMO network with its floating-car data.

use jam::scene::input::{lane_type, road_line_type};
use jam::scene::{HISTORY, HdMap};
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use jam::sources::map::{MapFile, MapFormat, MapOptions};
use jam::sources::sumo::SumoMap;
use jam::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `jam map`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The map: a Lanelet2 map (.osm), a SUMO network (.net.xml), a WOMD file (.tfrecord) or
    /// map JSON (.json).
    pub map: PathBuf,
    /// Origin LAT,LON (degrees) for nodes without local_x/local_y tags (Lanelet2's
    /// `UtmProjector(Origin(lat, lon))`).
    #[arg(long, value_parser = parse_origin)]
    pub origin: Option<GeoOrigin>,
    /// Write the map as ScenarioInput JSON here; default: stdout (the summary then goes to
    /// stderr).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `--origin LAT,LON`.
pub fn parse_origin(text: &str) -> std::result::Result<GeoOrigin, String> {
    GeoOrigin::parse(text).map_err(|e| e.to_string())
}

/// Reads a map file ([`MapFile::read`]: the one loader of every front end), printing its
/// warnings on stderr.
pub fn read(path: &Path, origin: Option<GeoOrigin>) -> Result<MapFile> {
    let file = MapFile::read(path, &MapOptions { origin })?;
    for w in file.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(file)
}

/// Reads a Lanelet2 map, printing its warnings on stderr.
pub fn load(path: &Path, origin: Option<GeoOrigin>) -> Result<Lanelet2Map> {
    match read(path, origin)? {
        MapFile::Lanelet2(l2) => Ok(l2),
        other => Err(wrong_format(path, "a Lanelet2 map (.osm)", other.format())),
    }
}

/// Reads a SUMO network, printing its warnings on stderr.
pub fn load_sumo(path: &Path) -> Result<SumoMap> {
    match read(path, None)? {
        MapFile::Sumo(sumo) => Ok(sumo),
        other => Err(wrong_format(
            path,
            "a SUMO network (.net.xml)",
            other.format(),
        )),
    }
}

fn wrong_format(path: &Path, wanted: &str, got: MapFormat) -> Error {
    Error::Invalid(format!(
        "{}: expected {wanted}, not a {got:?} map",
        path.display()
    ))
}

/// The frames of the SUMO FCD file `fcd` (vehicle types from `types`), with the signals of
/// the TLS state file `tls` when given (else those of the network's static programs),
/// printing the warnings on stderr.
pub fn sumo_frames(
    net: &SumoMap,
    fcd: &Path,
    tls: Option<&Path>,
    types: &[PathBuf],
) -> Result<Vec<jam::session::Frame>> {
    use jam::sources::sumo::{TlsStates, VehicleTypes, read_fcd};
    let types = VehicleTypes::read(types)?;
    let mut tracks = read_fcd(fcd, &types)?;
    for w in types.warnings.iter().chain(&tracks.warnings) {
        eprintln!("warning: {w}");
    }
    match tls {
        Some(tls) => net.add_signals(&mut tracks.frames, &TlsStates::read(tls)?),
        None => net.add_program_signals(&mut tracks.frames),
    }
    Ok(tracks.frames)
}

/// The scenario of the SUMO network `net` with the FCD `fcd` at `at_ms` (named
/// `<network stem>_<t>ms`) and its pairs, as [`lanelet2_scenario_at`] does.
#[cfg(feature = "render")]
pub fn sumo_scenario_at(
    net: &Path,
    fcd: &Path,
    tls: Option<&Path>,
    types: &[PathBuf],
    at_ms: i64,
) -> Result<(jam::scene::ScenarioInput, Vec<[usize; 2]>)> {
    use jam::sources::interaction;
    let sumo = load_sumo(net)?;
    let frames = sumo_frames(&sumo, fcd, tls, types)?;
    let id = format!("{}_{at_ms}ms", sumo_stem(net));
    let scenario = interaction::scenario_at(&sumo.map, &frames, at_ms as f64 / 1000.0, &id)?;
    let pairs = interaction::full_history_pairs(&scenario);
    if pairs.is_empty() {
        return Err(jam::Error::Invalid(format!(
            "at {at_ms} ms no two agents have {HISTORY} steps of history (100 ms apart) in the FCD"
        )));
    }
    Ok((scenario, pairs))
}

/// A SUMO network's name: its file name without `.net.xml` (or its extension).
pub fn sumo_stem(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "net".into());
    match name.strip_suffix(".net.xml") {
        Some(stem) => stem.to_string(),
        None => path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or(name),
    }
}

/// A file's name without its extension, or "map".
fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map".into())
}

/// The scenario of the Lanelet2 map `path` with the INTERACTION `tracks` at `at_ms` (named
/// `<map stem>_<t>ms`) and its pairs ([`jam::sources::interaction::full_history_pairs`]); an error
/// when no two agents have the 11 steps of history.
pub fn lanelet2_scenario_at(
    path: &Path,
    origin: Option<GeoOrigin>,
    tracks: &[std::path::PathBuf],
    at_ms: i64,
) -> Result<(jam::scene::ScenarioInput, Vec<[usize; 2]>)> {
    use jam::sources::interaction;
    let l2 = load(path, origin)?;
    let frames = interaction::read_tracks(tracks)?;
    let id = format!("{}_{at_ms}ms", file_stem(path));
    let scenario = interaction::scenario_at(&l2.map, &frames, at_ms as f64 / 1000.0, &id)?;
    let pairs = interaction::full_history_pairs(&scenario);
    if pairs.is_empty() {
        return Err(jam::Error::Invalid(format!(
            "at {at_ms} ms no two agents have {HISTORY} steps of history (100 ms apart) in the tracks"
        )));
    }
    Ok((scenario, pairs))
}

fn lane_type_name(t: i32) -> &'static str {
    match t {
        lane_type::FREEWAY => "freeway",
        lane_type::SURFACE_STREET => "surface street",
        lane_type::BIKE_LANE => "bike lane",
        _ => "undefined",
    }
}

fn line_type_name(t: i32) -> &'static str {
    use road_line_type::*;
    match t {
        BROKEN_SINGLE_WHITE => "broken single white",
        SOLID_SINGLE_WHITE => "solid single white",
        SOLID_DOUBLE_WHITE => "solid double white",
        BROKEN_SINGLE_YELLOW => "broken single yellow",
        BROKEN_DOUBLE_YELLOW => "broken double yellow",
        SOLID_SINGLE_YELLOW => "solid single yellow",
        SOLID_DOUBLE_YELLOW => "solid double yellow",
        PASSING_DOUBLE_YELLOW => "passing double yellow",
        _ => "unknown",
    }
}

fn count(items: &mut dyn Iterator<Item = &'static str>) -> String {
    let mut c: BTreeMap<&str, usize> = BTreeMap::new();
    for i in items {
        *c.entry(i).or_default() += 1;
    }
    c.iter()
        .map(|(k, v)| format!("{v} {k}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a converted map holds besides its [`HdMap`], for [`map_summary`].
struct MapExtras<'a> {
    /// What the lanes line says after the lane types.
    lanes: String,
    traffic_lights: usize,
    controlled_lanes: usize,
    warnings: usize,
    skipped: &'a BTreeMap<String, usize>,
}

/// Counts by kind and type, and what was skipped and why.
fn map_summary(map: &HdMap, extras: MapExtras<'_>) -> String {
    let mut out = format!(
        "lanes: {} ({}; {})\n",
        map.lanes.len(),
        count(&mut map.lanes.iter().map(|l| lane_type_name(l.lane_type))),
        extras.lanes
    );
    out += &format!(
        "road lines: {} ({})\n",
        map.road_lines.len(),
        count(&mut map.road_lines.iter().map(|l| line_type_name(l.line_type)))
    );
    out += &format!("road edges: {}\n", map.road_edges.len());
    out += &format!("crosswalks: {}\n", map.crosswalks.len());
    out += &format!("stop signs: {}\n", map.stop_signs.len());
    out += &format!(
        "traffic lights: {} (controlling {} lanes)\n",
        extras.traffic_lights, extras.controlled_lanes
    );
    out += &format!("warnings: {}\n", extras.warnings);
    if !extras.skipped.is_empty() {
        out += "skipped:\n";
        for (reason, n) in extras.skipped {
            out += &format!("  {n} {reason}\n");
        }
    }
    out
}

/// The summary `jam map` prints for a SUMO network.
pub fn sumo_summary(m: &SumoMap) -> String {
    let lanes = &m.map.lanes;
    map_summary(
        &m.map,
        MapExtras {
            lanes: format!(
                "{} of them through junctions",
                lanes.iter().filter(|l| l.interpolating).count()
            ),
            traffic_lights: m.traffic_lights.len(),
            controlled_lanes: m.traffic_lights.iter().map(|t| t.links.len()).sum(),
            warnings: m.warnings.len(),
            skipped: &m.skipped,
        },
    )
}

/// The summary `jam map` prints for a Lanelet2 map.
pub fn summary(m: &Lanelet2Map) -> String {
    let lanes = &m.map.lanes;
    map_summary(
        &m.map,
        MapExtras {
            lanes: format!(
                "{} of them the reverse direction of a two-way lanelet, {} interpolating",
                lanes.iter().filter(|l| l.id < 0).count(),
                lanes.iter().filter(|l| l.interpolating).count()
            ),
            traffic_lights: m.traffic_lights.len(),
            controlled_lanes: m.traffic_lights.iter().map(|t| t.lanes.len()).sum(),
            warnings: m.warnings.len(),
            skipped: &m.skipped,
        },
    )
}

/// Runs `jam map`.
pub fn run(args: Args) -> Result<()> {
    let (map, summary, id) = match read(&args.map, args.origin)? {
        MapFile::Sumo(m) => {
            let summary = sumo_summary(&m);
            (m.map, summary, sumo_stem(&args.map))
        }
        MapFile::Lanelet2(m) => {
            let summary = summary(&m);
            (m.map, summary, file_stem(&args.map))
        }
        MapFile::Json(map) | MapFile::Womd(map) => {
            let skipped = BTreeMap::new();
            let extras = MapExtras {
                lanes: "read as it is".into(),
                traffic_lights: 0,
                controlled_lanes: 0,
                warnings: 0,
                skipped: &skipped,
            };
            let summary = map_summary(&map, extras);
            (map, summary, file_stem(&args.map))
        }
    };
    let json = serde_json::to_string(&map.into_scenario(id))?;
    match &args.out {
        Some(out) => {
            std::fs::write(out, json).map_err(|e| Error::io(out, e))?;
            print!("{summary}");
            println!("written: {}", out.display());
        }
        None => {
            println!("{json}");
            eprint!("{summary}");
        }
    }
    Ok(())
}
