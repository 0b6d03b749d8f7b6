#![no_main]

#[path = "../../tests/fuzz_support/lanelet2.rs"]
mod lanelet2;

libfuzzer_sys::fuzz_target!(|data: &[u8]| lanelet2::interaction(data));
