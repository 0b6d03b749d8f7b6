//! Pictures of the real WOMD pairs with the reference model's own outputs (golden fixtures).
//! Set `JAM_RENDER_KEEP_DIR` to keep the PNGs for a look.

use crate::common;

use glam::Vec2;
use jam::sinks::render::{self, AGENT_0, AGENT_1, AgentRole, RenderInput, RenderOptions};
use jam::{JointModes, RawOutputs, Scene};

fn flat(
    tensors: &std::collections::HashMap<String, candle_core::Tensor>,
    name: &str,
    b: usize,
) -> Vec<f32> {
    let t = tensors
        .get(name)
        .unwrap_or_else(|| panic!("{name} missing"));
    t.get(b)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap()
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn real_pairs_render_with_the_reference_prediction() {
    let Some(golden) = common::fixture("golden/womd_ee519cf571686d19.safetensors") else {
        return;
    };
    let bytes = std::fs::read(&golden).unwrap();
    let (_, metadata) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let sources: Vec<String> = serde_json::from_str(
        metadata
            .metadata()
            .as_ref()
            .and_then(|m| m.get("source_files"))
            .expect("source_files metadata"),
    )
    .unwrap();
    let tensors = candle_core::safetensors::load(&golden, &candle_core::Device::Cpu).unwrap();
    let keep = std::env::var_os("JAM_RENDER_KEEP_DIR").map(std::path::PathBuf::from);

    for (b, source) in sources.iter().enumerate() {
        let Some(npz) = common::fixture(&format!("womd/reference/{source}")) else {
            return;
        };
        let scene = Scene::from_npz(&npz).unwrap();
        let raw = RawOutputs {
            marginal_interactions: flat(&tensors, "out.marginal_interactions", b),
            marginal_scores: flat(&tensors, "out.marginal_scores", b),
            joint_interactions: flat(&tensors, "out.joint_interactions", b),
            joint_scores: flat(&tensors, "out.joint_scores", b),
            marginal_modes: 64,
            joint_modes: 6,
            future_len: 80,
        };
        let modes = JointModes::from_raw(&scene, raw);
        let input = RenderInput::from_scene(&scene, Some(&modes));
        assert!(!input.map.features.is_empty(), "{source}: the map is drawn");
        assert_eq!(input.modes.len(), 6);

        let options = RenderOptions::default();
        let png = render::render_png(&input, &options).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&png[..]))
            .read_info()
            .unwrap();
        let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut rgb).unwrap();
        let centre = input.focus();
        for (role, colour) in [(AgentRole::Target0, AGENT_0), (AgentRole::Target1, AGENT_1)] {
            let p: Vec2 = input.target(role).unwrap();
            let d = (p - centre) * options.pixels_per_metre;
            let (x, y) = (
                (400.0 + d.x).round() as usize,
                (400.0 - d.y).round() as usize,
            );
            let i = (y * 800 + x) * 3;
            assert_eq!(
                (rgb[i], rgb[i + 1], rgb[i + 2]),
                (colour.0, colour.1, colour.2),
                "{source}: {role:?} at ({x}, {y})"
            );
        }
        let svg = render::render_svg(&input, &options).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
        if let Some(dir) = &keep {
            std::fs::create_dir_all(dir).unwrap();
            let stem = source.trim_end_matches(".npz");
            std::fs::write(dir.join(format!("{stem}.png")), &png).unwrap();
        }
    }
}
