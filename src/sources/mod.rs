//! Sources: the readers that turn files and feeds into the scene model — a
//! [`ScenarioInput`](crate::scene::ScenarioInput) (tracks, signals and map), an
//! [`HdMap`](crate::scene::HdMap) (the map alone), [`Frame`](crate::scene::Frame)s (what a
//! tracker reports) or a ready [`Scene`](crate::Scene).
//!
//! | source | module | gives |
//! |---|---|---|
//! | WOMD `Scenario` TFRecords | [`womd`] | `ScenarioInput` |
//! | Lanelet2 OSM maps | [`lanelet2`] | `HdMap` |
//! | INTERACTION track CSVs | [`interaction`] | `Frame`s |
//! | SUMO networks and FCD traces | [`sumo`] | `HdMap`, `Frame`s, `ScenarioInput`s |
//! | scene JSON and `.npz` | [`scene_file`] | `Scene` |
//!
//! [`map`] loads a map file of any of these formats by its name.

pub mod interaction;
pub mod lanelet2;
pub mod map;
pub mod scene_file;
pub mod sumo;
pub mod womd;
