//! The committed header is current (cbindgen's output for this crate, at the pinned version),
//! and it and the C++ wrapper compile cleanly as C99 and C++17.

mod common;

use std::path::Path;
use std::process::Command;

const REGENERATE: &str = "JAM_BLESS=1 cargo test --release -p jam-capi --test header";

fn generate() -> String {
    let dir = env!("CARGO_MANIFEST_DIR");
    let config = cbindgen::Config::from_file(format!("{dir}/cbindgen.toml"))
        .unwrap_or_else(|e| panic!("cbindgen.toml: {e}"));
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen: {e}"))
        .write(&mut out);
    String::from_utf8(out).expect("cbindgen writes UTF-8")
}

/// Regenerates `include/jam.h` in memory and compares it with the committed file; with
/// `JAM_BLESS=1` writes it instead.
#[test]
fn header_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/jam.h");
    let generated = generate();
    if std::env::var("JAM_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(&path, &generated).unwrap();
        eprintln!("wrote {}", path.display());
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != generated {
        let line = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| committed.lines().count().min(generated.lines().count()));
        let show = |text: &str| {
            text.lines()
                .nth(line)
                .unwrap_or("(end of file)")
                .to_string()
        };
        panic!(
            "{} is stale: it differs from cbindgen's output at line {}:\n  committed: {}\n  \
             generated: {}\nregenerate it with `{REGENERATE}` and commit it",
            path.display(),
            line + 1,
            show(&committed),
            show(&generated),
        );
    }
}

/// Compiles `source` (a one-line program including the headers) with `compiler` and `args`.
fn compile(compiler: &str, args: &[&str], source: &str, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(name);
    std::fs::write(&file, source).unwrap();
    let out = Command::new(compiler)
        .args(args)
        .args(common::WARNINGS)
        .arg("-fsyntax-only")
        .arg("-I")
        .arg(common::include_dir())
        .arg(&file)
        .output()
        .unwrap_or_else(|e| panic!("running {compiler}: {e}"));
    assert!(
        out.status.success(),
        "{compiler} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// jam.h compiles as C99 and C11 and as C++17; jam.hpp as C++17; all under -Wall -Wextra
/// -Wpedantic -Werror.
#[test]
fn headers_compile_cleanly() {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".into());
    let c = "#include \"jam.h\"\nint main(void) { return JAM_OK; }\n";
    compile(&cc, &["-std=c99"], c, "c99.c");
    compile(&cc, &["-std=c11"], c, "c11.c");
    let cpp = "#include \"jam.h\"\nint main() { return JAM_OK; }\n";
    compile(&cxx, &["-std=c++17"], cpp, "cxx17.cpp");
    let hpp = "#include \"jam.hpp\"\nint main() { return jam::version().empty(); }\n";
    compile(&cxx, &["-std=c++17"], hpp, "hpp17.cpp");
}
