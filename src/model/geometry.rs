//! The reference's geometric helpers: `gen_sineembed_for_position`, `inverse_rotate_by_yaw`,
//! `rotate_refinement_traj_by_yaw`, and the clamped `atan2` of `gmm_state_process`.

use crate::error::Result;
use candle_core::{D, DType, Tensor};

/// Features per embedded component (256 / 4).
const HALF: usize = 64;

/// `gen_sineembed_for_position` of a 4-vector `[..., 4]` → `[..., 256]`: per component
/// 32 (sin, cos) pairs of `v·2π / 10000^(2k/64)` (all in f32, as the reference), concatenated
/// in the order y, x, third, fourth.
pub fn sine_embed(pos: &Tensor) -> Result<Tensor> {
    let dims = pos.dims().to_vec();
    let data = pos.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?;
    let scale = 2.0 * std::f32::consts::PI;
    let dim_t: Vec<f32> = (0..HALF / 2)
        .map(|k| 10000f64.powf(2.0 * k as f64 / HALF as f64) as f32)
        .collect();
    let embed = |v: &[f32], out: &mut [f32]| {
        let mut slots = out.chunks_exact_mut(2);
        for comp in [v[1], v[0], v[2], v[3]] {
            let e = comp * scale;
            for (&d, slot) in dim_t.iter().zip(&mut slots) {
                let p = e / d;
                slot[0] = p.sin();
                slot[1] = p.cos();
            }
        }
    };
    let mut out = vec![0f32; data.len() / 4 * 4 * HALF];
    // Each vector's embedding is its own: large batches split over the threads.
    const PER_TASK: usize = 256;
    if super::ops::threads() > 1 && data.len() >= 4 * 4 * PER_TASK {
        use rayon::prelude::*;
        out.par_chunks_mut(4 * HALF * PER_TASK)
            .zip(data.par_chunks(4 * PER_TASK))
            .for_each(|(out, data)| {
                for (o, v) in out.chunks_exact_mut(4 * HALF).zip(data.chunks_exact(4)) {
                    embed(v, o);
                }
            });
    } else {
        for (o, v) in out.chunks_exact_mut(4 * HALF).zip(data.chunks_exact(4)) {
            embed(v, o);
        }
    }
    let mut out_dims = dims;
    if let Some(last) = out_dims.last_mut() {
        *last = 4 * HALF;
    }
    Ok(Tensor::from_vec(out, out_dims, pos.device())?.to_dtype(pos.dtype())?)
}

/// `inverse_rotate_by_yaw`: `R(−yaw)·(x, y)` for `xy` `[..., 2]` and `yaw` broadcastable to
/// `[..., 1]` — a rotation about the origin, without translation.
pub fn inverse_rotate(xy: &Tensor, yaw: &Tensor) -> Result<Tensor> {
    let x = xy.narrow(D::Minus1, 0, 1)?;
    let y = xy.narrow(D::Minus1, 1, 1)?;
    let (c, s) = (yaw.cos()?, yaw.sin()?);
    let xr = (x.broadcast_mul(&c)? + y.broadcast_mul(&s)?)?;
    let yr = (y.broadcast_mul(&c)? - x.broadcast_mul(&s)?)?;
    Ok(Tensor::cat(&[xr, yr], D::Minus1)?)
}

/// `rotate_refinement_traj_by_yaw`: `R(+yaw)·(x, y)` for `xy` `[..., 2]`.
pub fn rotate(xy: &Tensor, yaw: &Tensor) -> Result<Tensor> {
    let x = xy.narrow(D::Minus1, 0, 1)?;
    let y = xy.narrow(D::Minus1, 1, 1)?;
    let (c, s) = (yaw.cos()?, yaw.sin()?);
    let xr = (x.broadcast_mul(&c)? - y.broadcast_mul(&s)?)?;
    let yr = (x.broadcast_mul(&s)? + y.broadcast_mul(&c)?)?;
    Ok(Tensor::cat(&[xr, yr], D::Minus1)?)
}

/// `atan2(dy, max(dx, 1e-3))` elementwise (f32), the proposal heading of `gmm_state_process`.
pub fn clamped_heading(dx: &Tensor, dy: &Tensor) -> Result<Tensor> {
    let dims = dx.dims().to_vec();
    let dxs = dx.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?;
    let dys = dy.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?;
    let theta: Vec<f32> = dxs
        .iter()
        .zip(&dys)
        .map(|(&x, &y)| y.atan2(x.max(1e-3)))
        .collect();
    Ok(Tensor::from_vec(theta, dims, dx.device())?.to_dtype(dx.dtype())?)
}
