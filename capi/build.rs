//! Gives the shared library the soname `libjam.so` on Linux, so that programs record that name
//! (not the path they were linked with) however they link it.
fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo::rustc-cdylib-link-arg=-Wl,-soname,libjam.so");
    }
}
