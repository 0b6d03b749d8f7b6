//! Tells the tests whether the shared golden fixtures are present (`build_support/test_cfg.rs`):
//! tests that read them are marked
//! `#[cfg_attr(not(jam_fixtures), ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)")]`;
//! tests that need Chromium on PATH (the HTML viewer's) are ignored unless `jam_tool_chromium`.

include!("build_support/test_cfg.rs");

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=build_support/test_cfg.rs");
    let root = std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    fixtures_cfg(&root);
    // The HTML viewer's tests run it in headless Chromium (`tests/render/render_motion.rs`).
    tool_cfg("chromium");
}
