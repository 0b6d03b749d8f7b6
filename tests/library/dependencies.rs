//! The library without its default features (`default-features = false`) depends on the
//! network, the file formats and nothing else: no command-line or rendering crates.

use std::collections::BTreeSet;
use std::process::Command;

/// The library's direct dependencies without default features.
const DIRECT: [&str; 14] = [
    "candle-core",
    "candle-nn",
    "crc32c",
    "flate2",
    "gemm",
    "prost",
    "pulp",
    "quick-xml",
    "rayon",
    "safetensors",
    "serde",
    "serde_json",
    "tar",
    "thiserror",
];

/// Crates only the `cli` and `render` features may bring in, at any depth.
const FEATURE_ONLY: [&str; 9] = [
    "clap",
    "gif",
    "indicatif",
    "plotters",
    "png",
    "epaint_default_fonts",
    "glam",
    "ab_glyph",
    "console",
];

/// `cargo tree -e normal` of the library without default features, at `depth`: the package
/// names, the root (`jam`) left out.
fn tree(depth: &str) -> BTreeSet<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
    let out = Command::new(cargo)
        .args(["tree", "-e", "normal", "--prefix", "none", "--locked"])
        .args(["--no-default-features", "-p", env!("CARGO_PKG_NAME")])
        .args(["--depth", depth, "--manifest-path", manifest])
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .skip(1)
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect()
}

#[test]
fn the_library_alone_has_only_its_own_dependencies() {
    let direct = tree("1");
    let want: BTreeSet<String> = DIRECT.iter().map(|s| s.to_string()).collect();
    assert_eq!(direct, want, "direct dependencies without default features");
    let all = tree("100");
    let leaked: Vec<&str> = FEATURE_ONLY
        .iter()
        .copied()
        .filter(|name| all.contains(*name))
        .collect();
    assert!(leaked.is_empty(), "without default features: {leaked:?}");
}
