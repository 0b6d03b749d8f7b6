//! Runs the Python oracles of `tests/oracle/` (rosbags, mcap, cyclonedds: independent of this
//! crate). Tests that use them carry
//! `#[cfg_attr(not(jam_ros_oracles), ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)")]`.

// Shared by the modules of the `ros` test binary; each uses a part.
#![allow(dead_code)]

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

/// The Python interpreter: `$JAM_ROS_PYTHON`, else `python3`.
pub fn python() -> Command {
    Command::new(std::env::var_os("JAM_ROS_PYTHON").unwrap_or_else(|| "python3".into()))
}

/// The path of oracle script `name` (`tests/oracle/<name>`).
pub fn script(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/oracle")
        .join(name)
}

/// The standard output of oracle script `name` run with `args` and `stdin`; panics with its
/// standard error when it cannot start or fails.
pub fn run(name: &str, args: &[&str], stdin: &[u8]) -> Vec<u8> {
    let path = script(name);
    let mut child = python()
        .arg(&path)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", path.display()));
    let mut input = child.stdin.take().expect("piped stdin");
    // Written from a thread: a script printing much before reading all of stdin must not
    // deadlock against us.
    let stdin = stdin.to_vec();
    let writer = std::thread::spawn(move || input.write_all(&stdin));
    let out = child
        .wait_with_output()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let written = writer.join().expect("stdin writer");
    if !out.status.success() {
        panic!(
            "{} {args:?} failed ({}):\n{}",
            path.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    written.unwrap_or_else(|e| panic!("{}: writing stdin: {e}", path.display()));
    out.stdout
}

/// [`run`], its output as UTF-8 text.
pub fn run_text(name: &str, args: &[&str], stdin: &[u8]) -> String {
    String::from_utf8(run(name, args, stdin)).expect("oracle output is UTF-8")
}
