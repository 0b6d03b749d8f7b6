#![no_main]

#[path = "../bodies/womd.rs"]
mod womd;

libfuzzer_sys::fuzz_target!(|data: &[u8]| womd::scenario(data));
