//! The tests that run the `jam` command (feature `cli`), one binary.
//!
//! Each file is one module: a group of tests as it was one binary, linked once here.

#[path = "../common/mod.rs"]
mod common;

mod bench_cli;
mod eval_cli;
mod eval_shards;
mod formats;
mod metrics_cli;
mod pipeline_golden;
mod submit_cli;
mod sumo_cli;
mod womd_cli;
