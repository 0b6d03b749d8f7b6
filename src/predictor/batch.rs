//! Where scenes meet the network: validated [`Scene`]s stacked into the network's [`Inputs`],
//! and its output tensors cut back into one [`RawOutputs`] per scene. The network itself
//! ([`crate::model`]) knows tensors only.

use crate::error::{Error, Result};
use crate::model::{Inputs, Jam};
use crate::modes::RawOutputs;
use crate::scene::{
    CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, HISTORY, LANE_DIM, LANE_POINTS, LANES, NEIGHBORS,
    PREDICTED, STATE_DIM, Scene,
};
use candle_core::{DType, Device, Tensor};

/// Stacks validated scenes into a batch of the network's inputs (f32, on `device`).
pub fn inputs(scenes: &[Scene], device: &Device) -> Result<Inputs> {
    if scenes.is_empty() {
        return Err(Error::Invalid("an empty batch of scenes".into()));
    }
    let b = scenes.len();
    let stack = |get: fn(&Scene) -> &[f32], shape: &[usize]| -> Result<Tensor> {
        let mut data = Vec::with_capacity(b * shape.iter().product::<usize>());
        for s in scenes {
            data.extend_from_slice(get(s));
        }
        let mut dims = vec![b];
        dims.extend_from_slice(shape);
        Ok(Tensor::from_vec(data, dims, device)?)
    };
    Ok(Inputs {
        ego_state: stack(Scene::ego_state, &[HISTORY, STATE_DIM])?,
        neighbors_state: stack(Scene::neighbors_state, &[NEIGHBORS, HISTORY, STATE_DIM])?,
        map_lanes: stack(Scene::map_lanes, &[PREDICTED, LANES, LANE_POINTS, LANE_DIM])?,
        map_crosswalks: stack(
            Scene::map_crosswalks,
            &[PREDICTED, CROSSWALKS, CROSSWALK_POINTS, CROSSWALK_DIM],
        )?,
    })
}

/// Predicts validated scenes with `model` and returns each one's raw outputs; an error (never
/// NaN) if the network produces a non-finite value. With `share`, the parts of the scenes that
/// are the same bit for bit are encoded once ([`Jam::infer_sharing`]).
pub fn forward_scenes(
    model: &Jam,
    scenes: &[Scene],
    device: &Device,
    share: bool,
) -> Result<Vec<RawOutputs>> {
    let inputs = inputs(scenes, device)?.to_dtype(model.dtype())?;
    let out = match share {
        true => model.infer_sharing(&inputs, &mut |_| {})?,
        false => model.infer(&inputs)?,
    };
    let flat = |name: &str, t: &Tensor| -> Result<Vec<f32>> {
        let v = t.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFiniteOutput(name.to_string()));
        }
        Ok(v)
    };
    let mi = flat("marginal_interactions", out.marginal_interactions())?;
    let ms = flat("marginal_scores", out.marginal_scores())?;
    let ji = flat("joint_interactions", out.joint_interactions())?;
    let js = flat("joint_scores", out.joint_scores())?;
    let c = model.config();
    let b = scenes.len();
    let chunk = |v: &[f32], i: usize| v[i * v.len() / b..(i + 1) * v.len() / b].to_vec();
    Ok((0..b)
        .map(|i| RawOutputs {
            marginal_interactions: chunk(&mi, i),
            marginal_scores: chunk(&ms, i),
            joint_interactions: chunk(&ji, i),
            joint_scores: chunk(&js, i),
            marginal_modes: c.marginal_modes,
            joint_modes: c.joint_modes,
            future_len: c.future_len,
        })
        .collect())
}
