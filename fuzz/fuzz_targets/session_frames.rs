#![no_main]

#[path = "../bodies/session_frames.rs"]
mod session_frames;

libfuzzer_sys::fuzz_target!(|data: &[u8]| session_frames::session_frames(data));
