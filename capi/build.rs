//! Gives the shared library the soname `libjam.so` on Linux, so that programs record that name
//! (not the path they were linked with) however they link it; and tells the C-side tests what
//! this machine has (`../build_support/test_cfg.rs`: the shared fixtures, valgrind, cmake,
//! pkg-config), so that a test needing what is missing is reported as ignored.

include!("../build_support/test_cfg.rs");

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=../build_support/test_cfg.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo::rustc-cdylib-link-arg=-Wl,-soname,libjam.so");
    }
    let capi = std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    fixtures_cfg(capi.parent().unwrap_or(&capi));
    for tool in ["valgrind", "cmake", "pkg-config"] {
        tool_cfg(tool);
    }
}
