use candle_core::IndexOp;
use std::time::Instant;
fn main() {
    let p = jam::Predictor::from_safetensors(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/weights/jam_paper_f16.safetensors"
        ),
        &candle_core::Device::Cpu,
    )
    .unwrap();
    let s =
        jam::Scene::from_npz("/work/shared/womd/reference/ee519cf571686d19_18_234_interest.npz")
            .unwrap();
    let jam = p.model();
    let inputs =
        jam::model::Inputs::from_scenes(std::slice::from_ref(&s), &candle_core::Device::Cpu)
            .unwrap();
    let mut best = [f64::MAX; 4];
    for _ in 0..10 {
        let t0 = Instant::now();
        let enc = jam
            .encoder()
            .forward(
                &inputs.ego_state,
                &inputs.neighbors_state,
                &inputs.map_lanes,
                &inputs.map_crosswalks,
            )
            .unwrap();
        let t1 = Instant::now();
        let current = enc.agents.i((.., ..2, 10)).unwrap().contiguous().unwrap();
        let m = jam
            .decoder()
            .pre_initial_stage()
            .forward(&enc, &current)
            .unwrap();
        let t2 = Instant::now();
        let traj = jam::model::decoder::gmm_state_process(&m.interactions, &current).unwrap();
        let kp = jam::model::decoder::find_keypoints(&traj).unwrap();
        let j = jam
            .decoder()
            .initial_stage()
            .forward(&enc, &current, &traj, &kp, &m)
            .unwrap();
        let _ = j.scores.to_vec3::<f32>().unwrap();
        let t3 = Instant::now();
        let _ = p.predict(&s).unwrap();
        let t4 = Instant::now();
        for (b, d) in best.iter_mut().zip([t1 - t0, t2 - t1, t3 - t2, t4 - t3]) {
            *b = b.min(d.as_secs_f64() * 1e3);
        }
    }
    println!(
        "encoder {:.1} ms, marginal {:.1} ms, joint {:.1} ms, predict {:.1} ms",
        best[0], best[1], best[2], best[3]
    );
}
