//! The installed package: `install.sh` lays out the headers, libraries, pkg-config file and
//! CMake package; the C++ example builds against it with `find_package(jam)` (shared and
//! static) and prints the six modes; a C program builds with pkg-config's flags.

mod common;

use common::{lib_dir, require_tool};
use std::path::{Path, PathBuf};
use std::process::Command;

fn capi() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn output(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    print!("{stdout}");
    eprint!("{stderr}");
    assert!(out.status.success(), "{cmd:?} failed: {stdout}\n{stderr}");
    stdout
}

/// Installs the library built for this test's profile under `prefix`.
fn install(prefix: &Path) {
    output(
        Command::new("bash")
            .arg(capi().join("install.sh"))
            .arg(prefix)
            .arg(lib_dir()),
    );
    for f in [
        "include/jam.h",
        "include/jam.hpp",
        "lib/libjam.so",
        "lib/libjam.a",
        "lib/pkgconfig/jam.pc",
        "lib/cmake/jam/jam-config.cmake",
        "lib/cmake/jam/jam-config-version.cmake",
    ] {
        assert!(prefix.join(f).exists(), "{f} not installed");
    }
}

/// The example's table has a line per mode and agent; the mode lines start with the rank.
fn mode_lines(out: &str) -> usize {
    out.lines()
        .filter(|l| {
            let mut words = l.split_whitespace();
            words.next().is_some_and(|w| w.parse::<usize>().is_ok())
                && words.next().is_some_and(|w| w.parse::<f32>().is_ok())
        })
        .count()
}

#[test]
#[cfg_attr(not(jam_tool_cmake), ignore = "needs cmake (apt-get install cmake)")]
fn cmake_example_prints_six_modes() {
    require_tool("cmake", "building the CMake example");
    let tmp = tempfile::tempdir().unwrap();
    let prefix = tmp.path().join("prefix");
    install(&prefix);
    for (name, static_link) in [("shared", "OFF"), ("static", "ON")] {
        let build = tmp.path().join(name);
        output(
            Command::new("cmake")
                .arg("-S")
                .arg(capi().join("examples"))
                .arg("-B")
                .arg(&build)
                .arg(format!("-DCMAKE_PREFIX_PATH={}", prefix.display()))
                .arg("-DCMAKE_BUILD_TYPE=Release")
                .arg(format!("-DJAM_STATIC={static_link}")),
        );
        output(Command::new("cmake").arg("--build").arg(&build));
        let out = output(&mut Command::new(build.join("predict_scene")));
        assert!(out.contains("6 joint modes"), "{name}: {out}");
        assert_eq!(mode_lines(&out), 6, "{name}: six modes printed:\n{out}");
    }
    // The version file: 0.1 (the example's request) matches, 0.2 and 1.0 do not.
    for (request, found) in [("0.1", true), ("0.2", false), ("1.0", false)] {
        let project = tmp.path().join(format!("version-{request}"));
        std::fs::create_dir_all(&project).unwrap();
        std::fs::write(
            project.join("CMakeLists.txt"),
            format!(
                "cmake_minimum_required(VERSION 3.16)\nproject(v LANGUAGES C)\n\
                 find_package(jam {request} REQUIRED)\n"
            ),
        )
        .unwrap();
        let configured = Command::new("cmake")
            .arg("-S")
            .arg(&project)
            .arg("-B")
            .arg(project.join("build"))
            .arg(format!("-DCMAKE_PREFIX_PATH={}", prefix.display()))
            .output()
            .unwrap();
        assert_eq!(
            configured.status.success(),
            found,
            "find_package(jam {request}): {}",
            String::from_utf8_lossy(&configured.stderr)
        );
    }
}

#[test]
#[cfg_attr(
    not(jam_tool_pkg_config),
    ignore = "needs pkg-config (apt-get install pkg-config)"
)]
fn pkg_config_links_shared_and_static() {
    require_tool("pkg-config", "the pkg-config check");
    let tmp = tempfile::tempdir().unwrap();
    let prefix = tmp.path().join("prefix");
    install(&prefix);
    let pc = prefix.join("lib/pkgconfig");
    let pkg = |args: &[&str]| -> Vec<String> {
        output(
            Command::new("pkg-config")
                .env("PKG_CONFIG_PATH", &pc)
                .args(args),
        )
        .split_whitespace()
        .map(String::from)
        .collect()
    };
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let source = capi().join("tests/c/version.c");
    let version = pkg(&["--modversion", "jam"]);
    assert_eq!(version, [env!("CARGO_PKG_VERSION")]);

    let shared = tmp.path().join("version-shared");
    let libdir = pkg(&["--variable=libdir", "jam"]).concat();
    output(
        Command::new(&cc)
            .args(common::WARNINGS)
            .arg(&source)
            .args(pkg(&["--cflags", "--libs", "jam"]))
            .arg(format!("-Wl,-rpath,{libdir}"))
            .arg("-o")
            .arg(&shared),
    );
    output(&mut Command::new(&shared));

    let static_exe = tmp.path().join("version-static");
    output(
        Command::new(&cc)
            .args(common::WARNINGS)
            .arg(&source)
            .args(pkg(&["--cflags", "jam"]))
            .arg(Path::new(&libdir).join("libjam.a"))
            .args(pkg(&["--variable=native_static_libs", "jam"]))
            .arg("-o")
            .arg(&static_exe),
    );
    output(&mut Command::new(&static_exe));
    // The static program does not need libjam.so.
    let ldd = output(Command::new("ldd").arg(&static_exe));
    assert!(!ldd.contains("libjam.so"), "{ldd}");
}
