//! `jam render` end to end: scene files in, pictures out.

mod render_support;

use std::path::PathBuf;
use std::process::Command;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("jam_render_cli_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn jam() -> Command {
    Command::new(env!("CARGO_BIN_EXE_jam"))
}

#[test]
fn no_predict_writes_one_picture_per_scene() {
    let dir = temp_dir("ok");
    let json = dir.join("pair.json");
    let scene = render_support::scene(true, true, false);
    std::fs::write(&json, scene.to_json().unwrap()).unwrap();
    let out = dir.join("pictures");
    let output = jam()
        .args([
            "render",
            "--no-predict",
            "--format",
            "both",
            "--width",
            "320",
        ])
        .arg("--scene")
        .arg(&json)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    for extension in ["png", "svg"] {
        let file = out.join(format!("pair.{extension}"));
        assert!(
            file.exists(),
            "{} missing; stdout: {stdout}",
            file.display()
        );
        assert!(stdout.contains(&file.display().to_string()), "{stdout}");
    }
    let png = std::fs::read(out.join("pair.png")).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(&png[..]))
        .read_info()
        .unwrap();
    assert_eq!((reader.info().width, reader.info().height), (320, 800));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_inputs_fail_with_a_message() {
    let dir = temp_dir("bad");
    // Neither --weights nor --no-predict.
    let status = jam()
        .args(["render", "--scene", "x.json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!status.status.success());
    // A missing scene file.
    let output = jam()
        .args(["render", "--no-predict", "--scene"])
        .arg(dir.join("missing.json"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing.json"));
    std::fs::remove_dir_all(&dir).unwrap();
}
