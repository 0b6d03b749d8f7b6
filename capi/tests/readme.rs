//! The C example in `README.md` is `tests/c/readme.c`, and it compiles and runs.

mod common;

use std::process::Command;

#[test]
fn readme_example_compiles_and_runs() {
    let capi = env!("CARGO_MANIFEST_DIR");
    let example = std::fs::read_to_string(format!("{capi}/tests/c/readme.c")).unwrap();
    let readme = std::fs::read_to_string(format!("{capi}/README.md")).unwrap();
    assert!(
        readme.contains(&format!("```c\n{example}```")),
        "capi/README.md does not show tests/c/readme.c verbatim"
    );
    let dir = tempfile::tempdir().unwrap();
    let exe = dir.path().join("readme");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(cc)
        .args(["-std=c99", "-O1"])
        .args(common::WARNINGS)
        .arg("-I")
        .arg(common::include_dir())
        .arg(format!("{capi}/tests/c/readme.c"))
        .arg(common::lib_dir().join("libjam.a"))
        .args(common::NATIVE_STATIC_LIBS)
        .arg("-o")
        .arg(&exe)
        .status()
        .unwrap();
    assert!(status.success(), "compiling the README example");
    // The example's paths are relative to the repository root.
    let out = Command::new(&exe)
        .current_dir(common::workspace_root())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.starts_with("p = 0."), "{stdout}");
}
