//! Tells the tests whether the shared golden fixtures are present.
//!
//! Tests that read `../shared` (or `$JAM_FIXTURES`) are marked
//! `#[cfg_attr(not(jam_fixtures), ignore = "...")]`, so on a clone without the fixtures the test
//! runner reports them as *ignored* — never as a pass. Under CI (`CI=true`) they always run, and
//! a missing fixture fails.

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(jam_fixtures)");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=JAM_FIXTURES");
    println!("cargo::rerun-if-env-changed=CI");
    let root = match std::env::var_os("JAM_FIXTURES") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default())
            .join("../shared"),
    };
    // Re-run when the fixtures change. Where they are absent, cargo treats the missing path as
    // changed and re-runs this script on every build, so they are picked up once they appear.
    println!("cargo::rerun-if-changed={}", root.display());
    let present = root.join("golden").is_dir() && root.join("womd").is_dir();
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    if present || ci {
        println!("cargo::rustc-cfg=jam_fixtures");
    }
}
