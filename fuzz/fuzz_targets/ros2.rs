#![no_main]

#[path = "../bodies/ros2.rs"]
mod ros2;

libfuzzer_sys::fuzz_target!(|data: &[u8]| ros2::ros2(data));
