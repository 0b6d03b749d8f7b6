// Shared by the workspace's build scripts (`include!`d): the cfgs that turn tests needing
// something the machine may lack into *ignored* tests, so the test runner reports them as
// ignored, never as passed. Under CI (`CI=true`) every cfg is set: the tests run, and what is
// missing fails them.

/// Whether we build under CI.
fn under_ci() -> bool {
    println!("cargo::rerun-if-env-changed=CI");
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// Sets `jam_fixtures` when the shared fixtures (`$JAM_FIXTURES`, else `../shared` beside the
/// workspace root `root`) are present, or under CI. (Not every build script that includes
/// this file uses the fixtures.)
#[allow(dead_code)]
fn fixtures_cfg(root: &std::path::Path) {
    println!("cargo::rustc-check-cfg=cfg(jam_fixtures)");
    println!("cargo::rerun-if-env-changed=JAM_FIXTURES");
    let fixtures = match std::env::var_os("JAM_FIXTURES") {
        Some(p) => std::path::PathBuf::from(p),
        None => root.join("../shared"),
    };
    let present = fixtures.join("golden").is_dir() && fixtures.join("womd").is_dir();
    // Re-run when the fixtures change. Where they are absent nothing is watched: cargo treats a
    // missing path as changed, which would re-run this script and rebuild the crate on every
    // build (also for a crate that depends on this one). Fixtures added later are picked up by
    // setting JAM_FIXTURES or touching build.rs.
    if present {
        println!("cargo::rerun-if-changed={}", fixtures.display());
    }
    if under_ci() || present {
        println!("cargo::rustc-cfg=jam_fixtures");
    }
}

/// Sets `jam_tool_<name>` (`-` as `_`) when `<tool> --version` runs, or under CI. (Not every
/// build script that includes this file checks tools.)
#[allow(dead_code)]
fn tool_cfg(tool: &str) {
    let cfg = format!("jam_tool_{}", tool.replace('-', "_"));
    println!("cargo::rustc-check-cfg=cfg({cfg})");
    let found = std::process::Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if under_ci() || found {
        println!("cargo::rustc-cfg={cfg}");
    }
}
