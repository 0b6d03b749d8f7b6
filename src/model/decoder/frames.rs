//! The decoder's frame and state transforms, each a model-specific op with a one-pass CPU
//! kernel beside its candle ops (chosen once, as every op of [`crate::model::ops`]):
//! [`to_scene_frame`] (the decoders' post-processing), [`gmm_state_process`] (proposals to
//! states) and [`future_frame`] (`GMMFutureEncoder`'s rotation into each target agent's
//! frame).

use crate::error::Result;
use crate::model::geometry::{clamped_heading, inverse_rotate, rotate};
use crate::model::ops::bridge::with_slice;
use crate::model::ops::element::Float;
use crate::model::ops::{Kernels, Path, by_float, unfit_cpu_float};
use candle_core::{D, DType, Tensor};

/// The step between future states, in seconds (the reference's 0.1).
const DT: f64 = crate::scene::STEP_SECONDS;

/// Why a kernel that serves only CPU f32 does not take `tensors` (`None`: it does).
fn unfit_cpu_f32(tensors: &[&Tensor]) -> Option<&'static str> {
    unfit_cpu_float(tensors).or_else(|| {
        (tensors.first()?.dtype() != DType::F32).then_some("the kernel serves f32 only")
    })
}

/// The decoders' post-processing: means rotated by +heading and moved to the agent's current
/// position (scene frame); scale channels untouched. `gmm` `[N, M, T, 4]`, `state` `[N, S ≥ 3]`
/// (x, y, yaw first). The kernel is the same arithmetic as the candle ops
/// (`x·c − y·s + x0`, `x·s + y·c + y0`) in one pass, in f32.
pub(crate) fn to_scene_frame(gmm: &Tensor, state: &Tensor, kernels: Kernels) -> Result<Tensor> {
    const OP: &str = "to_scene_frame";
    let (gmm, state) = (gmm.contiguous()?, state.contiguous()?);
    let (n, m, t, f) = gmm.dims4()?;
    let (sn, sf) = state.dims2()?;
    let unfit = unfit_cpu_f32(&[&gmm, &state])
        .or_else(|| (f != 4 || sn != n || sf < 3).then_some("the shapes are not (N, M, T, 4)"));
    match kernels.choose(OP, unfit)? {
        Path::Fast => {
            let out = with_slice::<f32, _>(OP, &gmm, |gs| {
                with_slice::<f32, _>(OP, &state, |ss| {
                    let mut out = gs.to_vec();
                    for (a, rows) in out.chunks_exact_mut(m * t * 4).enumerate() {
                        let (x0, y0, yaw) = (ss[a * sf], ss[a * sf + 1], ss[a * sf + 2]);
                        let (c, s) = yaw.cos_sin();
                        for r in rows.chunks_exact_mut(4) {
                            let (x, y) = (r[0], r[1]);
                            r[0] = (x * c - y * s) + x0;
                            r[1] = (x * s + y * c) + y0;
                        }
                    }
                    out
                })
            })??;
            Ok(Tensor::from_vec(out, (n, m, t, 4), gmm.device())?)
        }
        Path::Generic => {
            let yaw = state.narrow(1, 2, 1)?.reshape((n, 1, 1, 1))?;
            let xy0 = state.narrow(1, 0, 2)?.reshape((n, 1, 1, 2))?;
            let xy = rotate(&gmm.narrow(D::Minus1, 0, 2)?, &yaw)?.broadcast_add(&xy0)?;
            Ok(Tensor::cat(&[xy, gmm.narrow(D::Minus1, 2, 2)?], D::Minus1)?)
        }
    }
}

/// `Decoder.gmm_state_process`: proposals `[B, N, M, T, 4]` → `[B, N, M, T, 10]` with
/// (mu_x, mu_y, ls_x, ls_y, theta, vx, vy, L, W, H): theta = atan2(dy, max(dx, 1e-3)),
/// v = step difference / 0.1 (the first step against the current position), sizes from the
/// current state `[B, N, S ≥ 8]`. The kernel is one pass of the same arithmetic in f32 (the
/// division as candle's affine: `d · (1/dt) + 0`).
pub fn gmm_state_process(gmm: &Tensor, current: &Tensor, kernels: Kernels) -> Result<Tensor> {
    const OP: &str = "gmm_state_process";
    let (gmm, current) = (gmm.contiguous()?, current.contiguous()?);
    let (b, n, m, t, f) = gmm.dims5()?;
    let (cb, cn, cf) = current.dims3()?;
    if t == 0 {
        return Err(crate::Error::Invalid(format!("{OP}: no future steps")));
    }
    let unfit = unfit_cpu_f32(&[&gmm, &current]).or_else(|| {
        (f != 4 || cb != b || cn != n || cf < 8).then_some("the shapes are not (B, N, M, T, 4)")
    });
    match kernels.choose(OP, unfit)? {
        Path::Fast => {
            let (mul, add) = ((1.0 / DT) as f32, 0.0f32);
            let out = with_slice::<f32, _>(OP, &gmm, |gs| {
                with_slice::<f32, _>(OP, &current, |cs| {
                    let mut out = vec![0f32; b * n * m * t * 10];
                    for (k, (dst, src)) in out
                        .chunks_exact_mut(t * 10)
                        .zip(gs.chunks_exact(t * 4))
                        .enumerate()
                    {
                        let agent = &cs[(k / m) * cf..][..cf];
                        let (mut px, mut py) = (agent[0], agent[1]);
                        for (d, g) in dst.chunks_exact_mut(10).zip(src.chunks_exact(4)) {
                            let (dx, dy) = (g[0] - px, g[1] - py);
                            d[..4].copy_from_slice(g);
                            d[4] = dy.atan2(dx.max(1e-3));
                            d[5] = dx * mul + add;
                            d[6] = dy * mul + add;
                            d[7..10].copy_from_slice(&agent[5..8]);
                            (px, py) = (g[0], g[1]);
                        }
                    }
                    out
                })
            })??;
            Ok(Tensor::from_vec(out, (b, n, m, t, 10), gmm.device())?)
        }
        Path::Generic => {
            let xy = gmm.narrow(D::Minus1, 0, 2)?;
            let start = current
                .narrow(D::Minus1, 0, 2)?
                .reshape((b, n, 1, 1, 2))?
                .broadcast_as((b, n, m, 1, 2))?;
            let prev = Tensor::cat(&[start, xy.narrow(3, 0, t - 1)?], 3)?;
            let dxy = (&xy - prev)?;
            let v = (&dxy / DT)?;
            let theta =
                clamped_heading(&dxy.narrow(D::Minus1, 0, 1)?, &dxy.narrow(D::Minus1, 1, 1)?)?;
            let size = current
                .narrow(D::Minus1, 5, 3)?
                .reshape((b, n, 1, 1, 3))?
                .broadcast_as((b, n, m, t, 3))?;
            Ok(Tensor::cat(&[gmm, theta, v, size], D::Minus1)?)
        }
    }
}

/// The proposal states of `GMMFutureEncoder` in each target agent's frame: `traj`
/// `[B, N, M, T, 10]` with (x, y) and (vx, vy) rotated by −heading (about the origin) and the
/// heading column minus it, `current` `[B, N, S ≥ 3]` giving the heading (column 2). The
/// kernel is the same arithmetic as the candle ops, in one pass.
pub(crate) fn future_frame(traj: &Tensor, current: &Tensor, kernels: Kernels) -> Result<Tensor> {
    const OP: &str = "future_frame";
    let (traj, current) = (traj.contiguous()?, current.contiguous()?);
    let (b, n, _, _, f) = traj.dims5()?;
    let (cb, cn, cf) = current.dims3()?;
    let unfit = unfit_cpu_float(&[&traj, &current]).or_else(|| {
        (f != 10 || cb != b || cn != n || cf < 3).then_some("the shapes are not (B, N, M, T, 10)")
    });
    match kernels.choose(OP, unfit)? {
        Path::Fast => by_float!(OP, traj.dtype(), future_frame_fast(&traj, &current)),
        Path::Generic => {
            let h0 = current.narrow(D::Minus1, 2, 1)?.reshape((b, n, 1, 1, 1))?;
            Ok(Tensor::cat(
                &[
                    inverse_rotate(&traj.narrow(D::Minus1, 0, 2)?, &h0)?,
                    traj.narrow(D::Minus1, 2, 2)?,
                    traj.narrow(D::Minus1, 4, 1)?.broadcast_sub(&h0)?,
                    inverse_rotate(&traj.narrow(D::Minus1, 5, 2)?, &h0)?,
                    traj.narrow(D::Minus1, 7, 3)?,
                ],
                D::Minus1,
            )?)
        }
    }
}

fn future_frame_fast<T: Float>(traj: &Tensor, current: &Tensor) -> Result<Tensor> {
    const OP: &str = "future_frame";
    let (_, _, m, t, f) = traj.dims5()?;
    let cf = current.dim(2)?;
    let out = with_slice::<T, _>(OP, traj, |xs| {
        with_slice::<T, _>(OP, current, |cs| {
            let mut out = xs.to_vec();
            for (agent, rows) in out.chunks_exact_mut(m * t * f).enumerate() {
                let h0 = cs[agent * cf + 2];
                let (c, s) = h0.cos_sin();
                for r in rows.chunks_exact_mut(f) {
                    // R(−h0) on (x, y) and (vx, vy), as `inverse_rotate` computes it.
                    let (x, y) = (r[0], r[1]);
                    r[0] = x * c + y * s;
                    r[1] = y * c - x * s;
                    r[4] -= h0;
                    let (vx, vy) = (r[5], r[6]);
                    r[5] = vx * c + vy * s;
                    r[6] = vy * c - vx * s;
                }
            }
            out
        })
    })??;
    Ok(Tensor::from_vec(out, traj.dims(), traj.device())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    fn bits(t: &Tensor) -> Vec<u32> {
        let v = t.flatten_all().and_then(|t| t.to_vec1::<f32>());
        v.map(|v| v.iter().map(|x| x.to_bits()).collect())
            .unwrap_or_default()
    }

    /// Values on the scale of real proposals (tens of metres), some exactly repeated so that
    /// zero steps (the clamped heading's `max(dx, 1e-3)`) occur.
    fn proposals(shape: &[usize], seed: f32) -> Result<Tensor> {
        let len: usize = shape.iter().product();
        let v: Vec<f32> = (0..len)
            .map(|i| match i % 7 {
                3 => 0.0,
                _ => ((i as f32 * 0.731 + seed).sin() * 40.0).round() / 4.0,
            })
            .collect();
        Ok(Tensor::from_vec(v, shape, &Device::Cpu)?)
    }

    /// The one-pass kernels (under `Required`, so they ran) and the candle ops they replace
    /// are the same arithmetic: equal bit for bit (so the candle-only path, checked against
    /// the reference by its own golden tests, and the fast path cannot drift apart).
    #[test]
    fn frame_and_state_kernels_equal_the_candle_ops() -> Result<()> {
        let (b, n, m, t) = (2, 2, 5, 9);
        let gmm = proposals(&[b, n, m, t, 4], 0.3)?;
        let current = proposals(&[b, n, 9], 1.7)?;
        let fast = gmm_state_process(&gmm, &current, Kernels::Required)?;
        let slow = gmm_state_process(&gmm, &current, Kernels::CandleOnly)?;
        assert_eq!(fast.dims(), slow.dims());
        assert_eq!(bits(&fast), bits(&slow), "gmm_state_process");

        let state = current.reshape((b * n, 9))?;
        let local = gmm.reshape((b * n, m, t, 4))?;
        let fast = to_scene_frame(&local, &state, Kernels::Required)?;
        let slow = to_scene_frame(&local, &state, Kernels::CandleOnly)?;
        assert_eq!(bits(&fast), bits(&slow), "to_scene_frame");

        let traj = gmm_state_process(&gmm, &current, Kernels::CandleOnly)?;
        let fast = future_frame(&traj, &current, Kernels::Required)?;
        let slow = future_frame(&traj, &current, Kernels::CandleOnly)?;
        assert_eq!(bits(&fast), bits(&slow), "future_frame");

        // f64 is served by `future_frame` alone: the others refuse it under `Required`.
        let (local, state) = (local.to_dtype(DType::F64)?, state.to_dtype(DType::F64)?);
        let e = to_scene_frame(&local, &state, Kernels::Required).unwrap_err();
        assert!(e.to_string().contains("f32 only"), "{e}");
        Ok(())
    }
}
