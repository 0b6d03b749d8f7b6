//! What each file-format fuzz target does with its input, shared by the `cargo fuzz` targets
//! (`fuzz/fuzz_targets/*.rs`) and the stable replay test (`tests/library/fuzz_replay_formats.rs`), so
//! a regression input is replayed through exactly the code that found it. Every function
//! accepts any bytes; a result of `Ok` or `Err` is fine, a panic is the bug.
#![allow(dead_code)]

use candle_core::{DType, Device};
use jam::Scene;
use jam::metrics::{MetricsAccumulator, MetricsCase};
use jam::model::Jam;
use jam::model::weights::Weights;

/// What a target runs on one input.
pub type Target = fn(&[u8]);

/// The targets, by name (the folder names under `fuzz/corpus/` and `tests/fuzz_regressions/`).
pub const TARGETS: [(&str, Target); 5] = [
    ("scene_json", scene_json),
    ("npz", npz),
    ("metrics_json", metrics_json),
    ("safetensors_weights", safetensors_weights),
    ("pth", pth),
];

/// Scene JSON: parse, and write back what parses.
pub fn scene_json(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(scene) = Scene::from_json_str(text)
    {
        let _ = scene.to_json();
    }
}

/// A reference pair file.
pub fn npz(data: &[u8]) {
    let _ = Scene::from_npz_bytes(data);
}

/// A `jam metrics` case: parse (configuration validated), then score every scenario.
pub fn metrics_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(case) = MetricsCase::from_json_str(text) else {
        return;
    };
    let Ok(mut acc) = MetricsAccumulator::new(case.config.clone().unwrap_or_default()) else {
        return;
    };
    for scenario in &case.scenarios {
        let _ = acc.add(scenario);
    }
    let _ = acc.finish();
}

/// Weights from safetensors, then the network built from them.
pub fn safetensors_weights(data: &[u8]) {
    if let Ok(w) = Weights::from_safetensors_bytes(data, DType::F32, &Device::Cpu) {
        let _ = Jam::new(w);
    }
}

/// Weights from a PyTorch checkpoint, then the network built from them.
pub fn pth(data: &[u8]) {
    if let Ok(w) = Weights::from_checkpoint_bytes(data, DType::F32, &Device::Cpu) {
        let _ = Jam::new(w);
    }
}
