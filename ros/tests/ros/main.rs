//! jam-ros's integration tests: one binary, a module per part (`tests/ros/<part>.rs`).
//!
//! Tests against the Python oracles (`tests/oracle/`, run by [`oracle`]) are ignored unless
//! `JAM_ROS_PYTHON` (else `python3`) imports rosbags, mcap and cyclonedds (`build.rs`).

mod bag;
mod cdr;
mod dds;
mod hostile;
mod node;
mod oracle;
mod schema;
