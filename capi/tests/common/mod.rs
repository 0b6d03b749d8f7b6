//! What the C-side tests share: the fixtures, the built C library, and compiling and running
//! C and C++ programs with the system's compilers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The workspace root (the core crate's folder).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("capi/ has a parent")
        .to_path_buf()
}

/// The fixture `rel` by the rule of the core's `tests/common/mod.rs`: under `JAM_FIXTURES` if
/// set, else in `../shared` beside the workspace; a missing fixture fails the test. (It returns
/// `Some` whenever it returns, so that helpers can forward it with `?`.) Tests that call it are
/// marked `#[cfg_attr(not(jam_fixtures), ignore = "...")]` (`build.rs`), so without the
/// fixtures the runner lists them as ignored.
pub fn fixture(rel: &str) -> Option<PathBuf> {
    let root = match std::env::var_os("JAM_FIXTURES") {
        Some(p) => PathBuf::from(p),
        None => workspace_root().join("../shared"),
    };
    let path = root.join(rel);
    assert!(
        path.exists(),
        "fixture {} not found: set JAM_FIXTURES to the folder holding golden/ and womd/ \
         (the project's shared fixtures), or place it at ../shared beside the workspace",
        path.display()
    );
    Some(path)
}

/// A file shipped with the repository (present on a fresh clone).
pub fn shipped(rel: &str) -> PathBuf {
    let path = workspace_root().join(rel);
    assert!(path.exists(), "{} is missing", path.display());
    path
}

/// Whether `tool` runs (`tool --version`).
pub fn tool(tool: &str) -> bool {
    Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Fails the test unless `tool` is installed. Tests that call it are marked
/// `#[cfg_attr(not(jam_tool_<tool>), ignore = "...")]` (`build.rs`), so where the tool is
/// missing the runner lists them as ignored; under CI the tool must be there.
pub fn require_tool(name: &str, why: &str) {
    assert!(tool(name), "`{name}` is not installed, needed for {why}");
}

/// The folder holding `libjam.a` and `libjam.so` of this test's profile, built on first use.
///
/// Cargo does not build a package's `cdylib`/`staticlib` for its integration tests (they are
/// not linkable from Rust), so the first call builds them in the same target folder and
/// profile (cargo holds no lock while tests run). It selects what the workspace's
/// `cargo test` selects (both packages, their test targets too), so the features resolve as
/// there and everything but the C library itself is that build's, already compiled: the
/// library built alone (`cargo build -p jam-capi`) is the same code without the core crate's
/// `cli` and `render` modules, which the C API does not reach.
pub fn lib_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable path");
        // target/<profile>/deps/<test>-<hash>
        let profile_dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("target/<profile>/deps")
            .to_path_buf();
        let target_dir = profile_dir.parent().expect("target folder");
        let profile = profile_dir
            .file_name()
            .and_then(|p| p.to_str())
            .expect("profile folder name");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.current_dir(workspace_root())
            .args([
                "build",
                "--lib",
                "--tests",
                "-p",
                "jam-motion",
                "-p",
                "jam-capi",
            ])
            .arg("--target-dir")
            .arg(target_dir);
        match profile {
            "debug" => {}
            "release" => {
                cmd.arg("--release");
            }
            other => {
                cmd.args(["--profile", other]);
            }
        }
        let status = cmd.status().expect("running cargo build");
        assert!(status.success(), "cargo build of the C library failed");
        for lib in ["libjam.a", "libjam.so"] {
            assert!(profile_dir.join(lib).exists(), "{lib} was not built");
        }
        profile_dir
    })
}

/// The system libraries a program linking `libjam.a` needs, as
/// `cargo rustc -p jam-capi -- --print native-static-libs` prints them on Linux.
pub const NATIVE_STATIC_LIBS: [&str; 7] = [
    "-lgcc_s",
    "-lutil",
    "-lrt",
    "-lpthread",
    "-lm",
    "-ldl",
    "-lc",
];

/// The folder of the C test sources.
pub fn c_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c")
}

/// The folder of the public headers.
pub fn include_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("include")
}

/// How a test program links the library.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Link {
    /// `libjam.a` and its native libraries.
    Static,
    /// `-ljam` (the shared library), found at run time through an rpath.
    Shared,
}

/// The warnings every test program compiles under.
pub const WARNINGS: [&str; 4] = ["-Wall", "-Wextra", "-Wpedantic", "-Werror"];

fn run_checked(cmd: &mut Command, what: &str) -> Output {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run {cmd:?}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    print!("{stdout}");
    eprint!("{stderr}");
    assert!(
        out.status.success(),
        "{what} failed ({}): {cmd:?}\n{stdout}\n{stderr}",
        out.status
    );
    out
}

/// Compiles and links the C programs `sources` (in `tests/c`, with `support.c`) into
/// `dir/name`, C99 under [`WARNINGS`], with `flags` added.
pub fn build_c(name: &str, sources: &[&str], link: Link, flags: &[&str], dir: &Path) -> PathBuf {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let exe = dir.join(name);
    let mut cmd = Command::new(cc);
    cmd.args(["-std=c99", "-D_POSIX_C_SOURCE=200809L", "-O1", "-g"])
        .args(WARNINGS)
        .args(flags)
        .arg("-I")
        .arg(include_dir());
    for s in sources.iter().chain(&["support.c"]) {
        cmd.arg(c_dir().join(s));
    }
    cmd.arg("-o").arg(&exe);
    link_args(&mut cmd, link);
    run_checked(&mut cmd, &format!("compiling {name}"));
    exe
}

/// Compiles the C++ program `source` (in `tests/c`) with `support.c` (compiled as C) into
/// `dir/name`, C++17 under [`WARNINGS`].
pub fn build_cxx(name: &str, source: &str, link: Link, dir: &Path) -> PathBuf {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".into());
    let support = dir.join(format!("{name}-support.o"));
    let mut cmd = Command::new(cc);
    cmd.args(["-std=c99", "-O1", "-g", "-c"])
        .args(WARNINGS)
        .arg("-I")
        .arg(include_dir())
        .arg(c_dir().join("support.c"))
        .arg("-o")
        .arg(&support);
    run_checked(&mut cmd, "compiling support.c");
    let exe = dir.join(name);
    let mut cmd = Command::new(cxx);
    cmd.args(["-std=c++17", "-O1", "-g"])
        .args(WARNINGS)
        .arg("-I")
        .arg(include_dir())
        .arg(c_dir().join(source))
        .arg(&support)
        .arg("-o")
        .arg(&exe);
    link_args(&mut cmd, link);
    run_checked(&mut cmd, &format!("compiling {name}"));
    exe
}

fn link_args(cmd: &mut Command, link: Link) {
    let lib = lib_dir();
    match link {
        Link::Static => {
            cmd.arg(lib.join("libjam.a")).args(NATIVE_STATIC_LIBS);
        }
        Link::Shared => {
            cmd.arg("-L")
                .arg(lib)
                .arg("-ljam")
                .arg(format!("-Wl,-rpath,{}", lib.display()))
                .arg("-lm");
        }
    }
}

/// Runs `exe` with `args` (under `wrapper`, e.g. valgrind, when given) and `env`, and fails
/// the test unless it exits with 0. Its output is printed.
pub fn run(exe: &Path, args: &[&std::ffi::OsStr], wrapper: &[&str], env: &[(&str, &str)]) {
    let mut cmd = match wrapper.split_first() {
        Some((tool, rest)) => {
            let mut c = Command::new(tool);
            c.args(rest).arg(exe);
            c
        }
        None => Command::new(exe),
    };
    cmd.args(args).envs(env.iter().copied());
    run_checked(&mut cmd, &exe.display().to_string());
}
