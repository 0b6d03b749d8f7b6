//! Sinks: the writers that turn predictions (and the inputs behind them) into files.
//!
//! | sink | module | writes |
//! |---|---|---|
//! | `jam predict` | [`predictions`] | the prediction JSON and the raw-tensor file |
//! | `jam replay` | [`replay`] | one JSON line per frame |
//! | Waymo submissions | [`submit`] | `MotionChallengeSubmission` shards and their archive |
//! | WOMD `Scenario` TFRecords | [`womd`] | `ScenarioInput`s as WOMD files |
//! | pictures (feature `render`) | `render` | PNG, SVG, GIF and the HTML viewer |

pub mod predictions;
#[cfg(feature = "render")]
pub mod render;
pub mod replay;
pub mod submit;
pub mod womd;
