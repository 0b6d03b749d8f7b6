//! The C ABI of `jam`: `libjam.so` / `libjam.a` with the header `include/jam.h` (generated
//! from this crate by cbindgen; `tests/header.rs` keeps it current) and the C++17 wrapper
//! `include/jam.hpp`. The header is the user documentation; `README.md` beside it covers
//! building and linking.
//!
//! Every exported function runs its body in [`status::boundary`]: panics are caught there
//! and become `JAM_ERROR_INTERNAL`, failures set the thread-local last error, and
//! out-parameters are written only once everything has succeeded. All `unsafe` of the
//! project's C boundary lives in this crate; the core crate has none for it.

// The modules in the order their functions appear in the header (cbindgen reads them in
// declaration order); blank lines keep rustfmt from sorting them.

/// Status codes, the last error, the panic boundary.
pub mod status;

/// Loading a predictor.
pub mod predictor;

/// Building a scenario.
pub mod scenario;

/// Predicting.
pub mod predict;

/// Reading a result.
pub mod result;

/// The 10 Hz loop: a tracker session.
pub mod session;

/// Recorded tracks (INTERACTION) for a session.
pub mod tracks;

/// Pointer checks.
pub mod ffi;

use std::ffi::{CStr, c_char};

/// Major version of the header; compare with `jam_version()` for the library's.
pub const JAM_VERSION_MAJOR: u32 = 0;
/// Minor version of the header.
pub const JAM_VERSION_MINOR: u32 = 1;
/// Patch version of the header.
pub const JAM_VERSION_PATCH: u32 = 0;

// The thread-safety the header promises, checked by the compiler: a predictor, a scenario and
// a result may be shared by threads (the C side reaches them through raw pointers, which
// would not check it).
const _: () = {
    const fn shared_across_threads<T: Send + Sync>() {}
    shared_across_threads::<predictor::JamPredictor>();
    shared_across_threads::<scenario::JamScenario>();
    shared_across_threads::<result::JamResult>();
    shared_across_threads::<session::JamSessionResult>();
    shared_across_threads::<tracks::JamTracks>();
    // A session is driven by one thread at a time, and may move between threads.
    const fn movable_across_threads<T: Send>() {}
    movable_across_threads::<session::JamSession>();
};

const VERSION: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the package version contains a NUL"),
    };

/// The library's version, "MAJOR.MINOR.PATCH" (the jam crate's version). A static string;
/// never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn jam_version() -> *const c_char {
    VERSION.as_ptr()
}

#[cfg(test)]
mod tests {
    /// The version macros and `jam_version()` are the package's version, and the C library's
    /// version is the core crate's (read from the workspace's root `Cargo.toml`).
    #[test]
    fn version_matches_cargo_toml() {
        let macros = format!(
            "{}.{}.{}",
            super::JAM_VERSION_MAJOR,
            super::JAM_VERSION_MINOR,
            super::JAM_VERSION_PATCH
        );
        assert_eq!(macros, env!("CARGO_PKG_VERSION"));
        // SAFETY: `jam_version` returns a static NUL-terminated string.
        let version = unsafe { std::ffi::CStr::from_ptr(super::jam_version()) };
        assert_eq!(version.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
        let root =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../Cargo.toml")).unwrap();
        let core_version = root
            .lines()
            .skip_while(|l| l.trim() != "[package]")
            .take_while(|l| !l.starts_with('[') || l.trim() == "[package]")
            .find_map(|l| l.trim().strip_prefix("version = "))
            .map(|v| v.trim_matches('"'))
            .expect("version in the root package");
        assert_eq!(core_version, env!("CARGO_PKG_VERSION"));
    }
}
