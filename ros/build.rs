//! Tells the tests whether the Python oracles are there (`../build_support/test_cfg.rs`):
//! `jam_ros_oracles` when `$JAM_ROS_PYTHON` (else `python3`) imports `rosbags`, `mcap` and
//! `cyclonedds`, or under CI, where a missing oracle fails the tests instead.

include!("../build_support/test_cfg.rs");

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=../build_support/test_cfg.rs");
    println!("cargo::rerun-if-env-changed=JAM_ROS_PYTHON");
    println!("cargo::rustc-check-cfg=cfg(jam_ros_oracles)");
    let python = std::env::var("JAM_ROS_PYTHON").unwrap_or_else(|_| "python3".into());
    let found = std::process::Command::new(python)
        .args(["-c", "import rosbags, mcap, cyclonedds"])
        .output()
        .is_ok_and(|o| o.status.success());
    if under_ci() || found {
        println!("cargo::rustc-cfg=jam_ros_oracles");
    }
}
