//! One way to load a map file, whatever its format.

use crate::error::{Error, Result};
use crate::scene::HdMap;
use std::path::Path;

impl HdMap {
    /// Reads a map file: by its extension, `.json` — a `ScenarioInput` JSON (the map part is
    /// read; tracks, signals and targets are ignored) or an `HdMap` JSON, at most
    /// [`crate::limits::HD_MAP_JSON_MAX_BYTES`] — or `.tfrecord` (also `.tfrecord-NNNNN-of-NNNNN`)
    /// — a WOMD Scenario file, whose first scenario's map is taken.
    pub fn read(path: impl AsRef<Path>) -> Result<HdMap> {
        let path = path.as_ref();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.ends_with(".json") {
            crate::formats::json::read(
                path,
                "HD_MAP_JSON_MAX_BYTES",
                crate::limits::HD_MAP_JSON_MAX_BYTES,
            )
        } else if name.ends_with(".tfrecord") || name.contains(".tfrecord-") {
            let first = crate::sources::womd::read_scenarios(path)?
                .next()
                .ok_or_else(|| {
                    Error::Invalid(format!("{}: the file holds no scenario", path.display()))
                })??;
            Ok(HdMap::from_scenario(&first))
        } else {
            Err(Error::Invalid(format!(
                "{}: a map file is `.json` (ScenarioInput or HdMap JSON) or `.tfrecord` (WOMD \
                 Scenarios: the first one's map)",
                path.display()
            )))
        }
    }
}
