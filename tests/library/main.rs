//! The library's tests, one binary: the layering, the golden model and shipped-weight parity, the
//! predictor, the session, the Lanelet2 maps,
//! the input formats and their hardening, WOMD decoding and pairs, metrics and submissions.
//!
//! Each file is one module: a group of tests as it was one binary, linked once here.

#[path = "../common/mod.rs"]
mod common;
#[path = "../fuzz_support/formats.rs"]
mod fuzz_formats;
#[path = "../fuzz_support/lanelet2.rs"]
mod fuzz_lanelet2;
#[path = "../fuzz_support/sumo.rs"]
mod fuzz_sumo;
#[path = "../../fuzz/bodies/womd.rs"]
mod fuzz_womd;
#[path = "../metrics_support/mod.rs"]
mod metrics_support;

mod architecture;
mod concurrency;
mod dependencies;
mod errors;
mod format_mutations;
mod fuzz_replay_formats;
mod fuzz_replay_womd;
mod golden_model;
mod golden_shipped;
mod golden_trained;
mod hostile_lanelet2;
mod hostile_readers;
mod lanelet2;
mod metrics_api;
mod metrics_scoring;
mod metrics_waymo_cases;
mod predictor;
mod scenario_input_synthetic;
mod session;
mod submit_bytes;
mod submit_rules;
mod sumo;
mod sumo_scenarios;
mod womd_bad_input;
mod womd_decode;
mod womd_golden;
mod womd_pairs;
mod womd_properties;
