//! Branch-free f32 versions of the transcendental functions the network applies element-wise
//! (exp in softmax and sigmoid, tanh in the LSTM, erf in GELU), so that loops over slices
//! vectorise; libm's scalar calls were a sixth of the CPU time. Each is within a few float32
//! ulps (absolute error below 2e-7 on the outputs' scale), far inside the golden tolerances,
//! and keeps the special values the network relies on: `exp(−∞) = 0`, NaN stays NaN.
//!
//! [`vectorized`] runs a loop compiled for the best instruction set the CPU has (AVX-512,
//! AVX2 + FMA, or baseline x86-64), chosen at run time.

// The coefficients are written as published; f32 rounds them.
#![allow(clippy::excessive_precision)]

use std::f32::consts::LOG2_E;

/// e^x: Cody–Waite reduction by ln 2 and a degree-6 minimax polynomial (the classic Cephes
/// single-precision coefficients). 0 below −86 (and for −∞; e^−86 ≈ 4e−38, and stopping there
/// keeps every intermediate a normal number — denormals cost the CPU a hundredfold), +∞ above
/// 88.7.
#[inline(always)]
pub fn exp(x: f32) -> f32 {
    const HI: f32 = 88.722_83;
    const LO: f32 = -86.0;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    let c = x.clamp(LO, HI);
    // Round to nearest by the 1.5·2²³ trick: plain arithmetic, so it vectorises on any x86-64
    // (floor is a library call without SSE4.1).
    const ROUND: f32 = 12_582_912.0;
    let n = (c * LOG2_E + ROUND) - ROUND;
    let r = c - n * LN2_HI - n * LN2_LO;
    let z = r * r;
    let p = (((((1.987_569_1e-4 * r + 1.398_2e-3) * r + 8.333_452e-3) * r + 4.166_579_6e-2) * r
        + 1.666_666_5e-1)
        * r
        + 5.000_000_1e-1)
        * z
        + r
        + 1.0;
    // 2^n, n in [−124, 127], as its exponent field: n + 127 + 1.5·2²³ holds n + 127 in its
    // low mantissa bits, and shifting them into the exponent field shifts the rest out. No
    // float-to-int conversion, so this too vectorises.
    let n = n.min(127.0);
    let scale = f32::from_bits((n + (127.0 + ROUND)).to_bits() << 23);
    let y = p * scale;
    let y = if x < LO { 0.0 } else { y };
    let y = if x > HI { f32::INFINITY } else { y };
    if x.is_nan() { x } else { y }
}

/// Runs `body` compiled for the widest SIMD instruction set this CPU has, so that the loops in
/// it (over the functions of this module) vectorise to that width.
#[inline(always)]
pub fn vectorized<R>(body: impl FnOnce() -> R) -> R {
    pulp::Arch::new().dispatch(body)
}

/// 1 / (1 + e^−x).
#[inline(always)]
pub fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + exp(-x))
}

/// tanh x: an odd polynomial below |x| = 0.625 (Cephes' coefficients), 1 − 2 / (e^2|x| + 1)
/// above, with the sign of x.
#[inline(always)]
pub fn tanh(x: f32) -> f32 {
    let a = x.abs();
    let z = x * x;
    let small =
        ((((-5.704_988_7e-3 * z + 2.063_908_9e-2) * z - 5.373_971_6e-2) * z + 1.333_144_2e-1) * z
            - 3.333_328_2e-1)
            * z
            * x
            + x;
    let large = (1.0 - 2.0 / (exp(2.0 * a) + 1.0)).copysign(x);
    if a < 0.625 { small } else { large }
}

/// erfc |x| through the Chebyshev-fitted exponential of Numerical Recipes' `erfcc`
/// (fractional error below 1.2e-7 everywhere).
#[inline(always)]
fn erfc_abs(a: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.5 * a);
    let poly = -1.265_512_2
        + t * (1.000_023_7
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_204
                                + t * (1.488_515_9 + t * (-0.822_152_2 + t * 0.170_872_77))))))));
    t * exp(-a * a + poly)
}

/// GELU with the exact (erf) form, `0.5 x (1 + erf(x / √2))`, written as
/// `0.5 x erfc(−x / √2)` so that large negative x keeps its relative precision.
#[inline(always)]
pub fn gelu(x: f32) -> f32 {
    let u = x * std::f32::consts::FRAC_1_SQRT_2;
    let e = erfc_abs(u.abs());
    // erfc(−u) = 2 − erfc(u) for u ≥ 0, erfc(|u|) for u < 0.
    let erfc_neg = if u >= 0.0 { 2.0 - e } else { e };
    0.5 * x * erfc_neg
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against f64 libm over a dense grid: the error bounds the module promises.
    #[test]
    fn within_a_few_ulps_of_libm() {
        let mut worst = [0f64; 4];
        let mut x = -30.0f32;
        while x <= 30.0 {
            let xd = x as f64;
            let e = exp(x) as f64;
            let r = xd.exp();
            worst[0] = worst[0].max(((e - r) / r).abs());
            worst[1] = worst[1].max((tanh(x) as f64 - xd.tanh()).abs());
            worst[2] = worst[2].max((sigmoid(x) as f64 - 1.0 / (1.0 + (-xd).exp())).abs());
            let g = 0.5 * xd * (1.0 + libm_erf(xd / std::f64::consts::SQRT_2));
            worst[3] = worst[3].max((gelu(x) as f64 - g).abs() / xd.abs().max(1.0));
            x += 0.000_731;
        }
        assert!(worst[0] < 3e-7, "exp relative error {}", worst[0]);
        assert!(worst[1] < 2e-7, "tanh absolute error {}", worst[1]);
        assert!(worst[2] < 2e-7, "sigmoid absolute error {}", worst[2]);
        assert!(worst[3] < 3e-7, "gelu error {}", worst[3]);
    }

    #[test]
    fn special_values() {
        assert_eq!(exp(f32::NEG_INFINITY), 0.0);
        assert_eq!(exp(-100.0), 0.0);
        assert_eq!(exp(f32::INFINITY), f32::INFINITY);
        assert!(exp(f32::NAN).is_nan());
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(tanh(0.0), 0.0);
        assert_eq!(tanh(20.0), 1.0);
        assert_eq!(tanh(-20.0), -1.0);
        assert_eq!(sigmoid(-200.0), 0.0);
        assert_eq!(sigmoid(200.0), 1.0);
        assert_eq!(gelu(0.0), 0.0);
        assert_eq!(gelu(-20.0), 0.0);
        assert_eq!(gelu(20.0), 20.0);
    }

    fn libm_erf(x: f64) -> f64 {
        candle_core::cpu::erf::erf_f64(x)
    }
}
