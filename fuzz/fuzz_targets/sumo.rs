#![no_main]

#[path = "../../tests/fuzz_support/sumo.rs"]
mod sumo;

libfuzzer_sys::fuzz_target!(|data: &[u8]| sumo::sumo(data));
