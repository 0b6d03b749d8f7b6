//! One way to load a map file, whatever its format: [`MapFile::read`], which the `jam`
//! commands, the C API and the Python package all call.
//!
//! ```no_run
//! use jam::sources::map::{MapFile, MapOptions};
//!
//! let file = MapFile::read("map.osm", &MapOptions::default())?;
//! for warning in file.warnings() {
//!     eprintln!("warning: {warning}");
//! }
//! let map = file.into_hd_map();
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! The format follows the file name:
//!
//! | name | format | what is read |
//! |---|---|---|
//! | `*.json` | a `ScenarioInput` JSON (what `jam map` writes) or an `HdMap` JSON | the map part; tracks, signals and targets are ignored |
//! | `*.tfrecord`, `*.tfrecord-NNNNN-of-NNNNN` | WOMD `Scenario` records | the first scenario's map |
//! | `*.osm` | a Lanelet2 map ([`crate::sources::lanelet2`]) | projected with [`MapOptions::origin`] where nodes lack local coordinates |
//! | `*.net.xml` | a SUMO network ([`crate::sources::sumo`]) | lanes, crossings and traffic lights |

use crate::error::{Error, Result};
use crate::scene::HdMap;
use crate::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use crate::sources::sumo::SumoMap;
use std::path::Path;

/// The map formats [`MapFile::read`] knows, by file name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapFormat {
    /// `*.json`: a `ScenarioInput` or an `HdMap` as JSON.
    Json,
    /// `*.tfrecord` (also sharded names): WOMD `Scenario` records.
    Womd,
    /// `*.osm`: a Lanelet2 map.
    Lanelet2,
    /// `*.net.xml`: a SUMO network.
    Sumo,
}

impl MapFormat {
    /// The format `path`'s name says, or `None` for a name none of them has.
    pub fn of(path: &Path) -> Option<MapFormat> {
        let name = path.file_name()?.to_str()?;
        if name.ends_with(".net.xml") {
            Some(MapFormat::Sumo)
        } else if name.ends_with(".json") {
            Some(MapFormat::Json)
        } else if name.ends_with(".osm") {
            Some(MapFormat::Lanelet2)
        } else if name.ends_with(".tfrecord") || name.contains(".tfrecord-") {
            Some(MapFormat::Womd)
        } else {
            None
        }
    }
}

/// How to read a map file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MapOptions {
    /// The origin that projects a Lanelet2 map's nodes without `local_x`/`local_y` tags
    /// (Lanelet2's `UtmProjector(Origin(lat, lon))`). Only Lanelet2 maps take one: given for
    /// another format, it is an error rather than ignored.
    pub origin: Option<GeoOrigin>,
}

/// A map file as read: the map, and for Lanelet2 and SUMO what else their readers give
/// (traffic lights, lane names, warnings).
#[derive(Clone, Debug, PartialEq)]
pub enum MapFile {
    /// A `ScenarioInput` or `HdMap` JSON file's map.
    Json(HdMap),
    /// A WOMD file's first scenario's map.
    Womd(HdMap),
    /// A Lanelet2 map.
    Lanelet2(Lanelet2Map),
    /// A SUMO network.
    Sumo(SumoMap),
}

impl MapFile {
    /// Reads the map file `path` in the format its name says ([`MapFormat::of`]).
    ///
    /// Errors: a name of no known format, an origin for a format other than Lanelet2, a
    /// missing or unreadable file, a JSON or TFRecord file without a map (a WOMD file without
    /// a scenario), and whatever the format's reader refuses.
    pub fn read(path: impl AsRef<Path>, options: &MapOptions) -> Result<MapFile> {
        let path = path.as_ref();
        let format = MapFormat::of(path).ok_or_else(|| {
            Error::Invalid(format!(
                "{}: a map file is `.json` (ScenarioInput or HdMap JSON), `.tfrecord` (WOMD \
                 Scenarios: the first one's map), `.osm` (Lanelet2) or `.net.xml` (SUMO)",
                path.display()
            ))
        })?;
        if options.origin.is_some() && format != MapFormat::Lanelet2 {
            return Err(Error::Invalid(format!(
                "{}: an origin applies to Lanelet2 maps (.osm) only",
                path.display()
            )));
        }
        match format {
            MapFormat::Json => crate::formats::json::read(
                path,
                "HD_MAP_JSON_MAX_BYTES",
                crate::limits::HD_MAP_JSON_MAX_BYTES,
            )
            .map(MapFile::Json),
            MapFormat::Womd => {
                let first = crate::sources::womd::read_scenarios(path)?
                    .next()
                    .ok_or_else(|| {
                        Error::Invalid(format!("{}: the file holds no scenario", path.display()))
                    })??;
                Ok(MapFile::Womd(HdMap::from_scenario(&first)))
            }
            MapFormat::Lanelet2 => Lanelet2Map::read(path, options.origin).map(MapFile::Lanelet2),
            MapFormat::Sumo => SumoMap::read(path).map(MapFile::Sumo),
        }
    }

    /// The format the file was read as.
    pub fn format(&self) -> MapFormat {
        match self {
            MapFile::Json(_) => MapFormat::Json,
            MapFile::Womd(_) => MapFormat::Womd,
            MapFile::Lanelet2(_) => MapFormat::Lanelet2,
            MapFile::Sumo(_) => MapFormat::Sumo,
        }
    }

    /// The static map.
    pub fn hd_map(&self) -> &HdMap {
        match self {
            MapFile::Json(map) | MapFile::Womd(map) => map,
            MapFile::Lanelet2(l2) => &l2.map,
            MapFile::Sumo(sumo) => &sumo.map,
        }
    }

    /// The static map, without the rest.
    pub fn into_hd_map(self) -> HdMap {
        match self {
            MapFile::Json(map) | MapFile::Womd(map) => map,
            MapFile::Lanelet2(l2) => l2.map,
            MapFile::Sumo(sumo) => sumo.map,
        }
    }

    /// What did not convert cleanly (Lanelet2 and SUMO; JSON and WOMD maps have none).
    pub fn warnings(&self) -> &[String] {
        match self {
            MapFile::Json(_) | MapFile::Womd(_) => &[],
            MapFile::Lanelet2(l2) => &l2.warnings,
            MapFile::Sumo(sumo) => &sumo.warnings,
        }
    }
}
