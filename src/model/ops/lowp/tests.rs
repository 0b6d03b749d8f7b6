//! The reduced-precision kernels against plain scalar references: the integer arithmetic
//! exactly, the conversions exactly, and the f32 results within their rounding bounds, over
//! sizes that leave partial groups, partial row tiles and strided destinations.

use super::kernel::{quantize_rows, round_rows};
use super::pack::{BLOCK, Packed, bf16_bits, quantize};
use super::{Precision, worth_packing};
use crate::model::ops::{Kernels, linear};
use candle_core::{Device, Tensor};

/// A deterministic spread of values in (−1, 1).
fn values(len: usize, seed: u64) -> Vec<f32> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..len)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        })
        .collect()
}

fn skip_without(precision: Precision) -> bool {
    match precision.unsupported() {
        Some(why) => {
            eprintln!("SKIPPED: the {precision} kernel test needs what this CPU lacks: {why}");
            true
        }
        None => false,
    }
}

/// The scalar reference of the row quantization: scale `max |x| / 127`, values
/// `round(x · (127 / max)) + 128`, ties to even.
fn quantize_row_reference(x: &[f32]) -> (Vec<u8>, f32) {
    let amax = x.iter().fold(0f32, |m, v| m.max(v.abs()));
    if !x.iter().all(|v| v.is_finite()) {
        return (vec![128; x.len()], f32::NAN);
    }
    if amax == 0.0 {
        return (vec![128; x.len()], 0.0);
    }
    let inv = 127.0 / amax;
    let q = x
        .iter()
        .map(|v| ((v * inv).round_ties_even() + 128.0) as u8)
        .collect();
    (q, amax / 127.0)
}

/// Integer weights and inputs whose quantization is the identity (each input row reaches
/// ±127, so its scale is 1; the weights have scale 1): every output must be the exact integer
/// dot product, bit for bit, at 37 inputs (a partial group of 4), 13 rows (two full tiles of
/// 6 and one of 1), two blocks of columns, written with a stride and accumulated.
#[test]
fn int8_sums_are_exact_integers() -> crate::Result<()> {
    if skip_without(Precision::Int8) {
        return Ok(());
    }
    let (inp, out, rows, stride) = (37, 2 * BLOCK, 13, 2 * BLOCK + 5);
    let q: Vec<i8> = values(inp * out, 1)
        .iter()
        .map(|v| (v * 127.0).round() as i8)
        .collect();
    let mut x: Vec<f32> = values(rows * inp, 2)
        .iter()
        .map(|v| (v * 127.0).round())
        .collect();
    for r in 0..rows {
        x[r * inp + r % inp] = if r % 2 == 0 { 127.0 } else { -127.0 };
    }
    let bias = vec![0f32; out];
    let packed = Packed::from_int8(&q, vec![1.0; out], bias, inp, out);
    let before: Vec<f32> = values(rows * stride, 3)
        .iter()
        .map(|v| (v * 50.0).round())
        .collect();
    for accumulate in [false, true] {
        let mut dst = before.clone();
        packed.apply(&x, rows, &mut dst, stride, accumulate, 2)?;
        for r in 0..rows {
            for j in 0..stride {
                let got = dst[r * stride + j];
                if j >= out {
                    assert_eq!(
                        got,
                        before[r * stride + j],
                        "column {j} past the layer changed"
                    );
                    continue;
                }
                let dot: i64 = (0..inp)
                    .map(|k| x[r * inp + k] as i64 * q[k * out + j] as i64)
                    .sum();
                let base = if accumulate {
                    before[r * stride + j] as i64
                } else {
                    0
                };
                assert_eq!(
                    got,
                    (dot + base) as f32,
                    "row {r}, column {j}, accumulate {accumulate}"
                );
            }
        }
    }
    Ok(())
}

/// The row quantization against its scalar reference, value for value: ordinary rows, a row
/// of zeros (scale 0, all 128), a row with a NaN and one with an infinity (scale NaN), and a
/// width of 21 (a partial vector of 16, a partial group of 4: the padding bytes are 128).
#[test]
fn int8_row_quantization_is_the_reference() {
    if skip_without(Precision::Int8) {
        return;
    }
    let (inp, rows) = (21usize, 6);
    let groups = inp.div_ceil(4);
    let mut x: Vec<f32> = values(rows * inp, 4).iter().map(|v| v * 3.5).collect();
    x[inp..2 * inp].fill(0.0);
    x[2 * inp + 5] = f32::NAN;
    x[3 * inp + 20] = f32::INFINITY;
    x[4 * inp + 3] = 0.5 * x[4 * inp..5 * inp].iter().fold(0f32, |m, v| m.max(v.abs()));
    let mut a = vec![0u32; rows * groups];
    let mut scale = vec![0f32; rows];
    // SAFETY: the CPU has the instructions (checked above), the buffers have the sizes the
    // function's contract asks.
    unsafe { quantize_rows(&x, inp, groups, &mut a, &mut scale) };
    for r in 0..rows {
        let (want, want_scale) = quantize_row_reference(&x[r * inp..(r + 1) * inp]);
        let bytes: Vec<u8> = a[r * groups..(r + 1) * groups]
            .iter()
            .flat_map(|w| w.to_le_bytes())
            .collect();
        assert_eq!(&bytes[..inp], &want[..], "row {r}");
        assert!(bytes[inp..].iter().all(|&b| b == 128), "row {r}'s padding");
        assert_eq!(scale[r].to_bits(), want_scale.to_bits(), "row {r}'s scale");
    }
}

/// A packed int8 layer against the same quantized integers multiplied in f64: each output
/// within the f32 rounding of `sum · column scale · row scale + bias` (three roundings), far
/// below one quantization step; 70 inputs, 11 rows, 3 blocks, through `linear` under
/// `Kernels::Required` with the GELU after it.
#[test]
fn int8_layer_is_the_quantized_product_within_rounding() -> crate::Result<()> {
    if skip_without(Precision::Int8) {
        return Ok(());
    }
    let (inp, out, rows) = (70, 3 * BLOCK, 11);
    let w = values(inp * out, 5);
    let b = values(out, 6);
    let x: Vec<f32> = values(rows * inp, 7).iter().map(|v| v * 4.0).collect();
    let packed = Packed::new(Precision::Int8, &w, &b, inp, out)?;
    let col_scale: Vec<f32> = (0..out)
        .map(|j| (0..inp).fold(0f32, |m, k| m.max(w[k * out + j].abs())) / 127.0)
        .collect();
    let dev = Device::Cpu;
    let wt = Tensor::from_vec(w.clone(), (inp, out), &dev)?;
    let bt = Tensor::from_vec(b.clone(), out, &dev)?;
    let xt = Tensor::from_vec(x.clone(), (rows, inp), &dev)?;
    let plain = linear(&xt, &wt, &bt, Some(&packed), None, Kernels::Required)?;
    let plain = plain.flatten_all()?.to_vec1::<f32>()?;
    let gelu = linear(
        &xt,
        &wt,
        &bt,
        Some(&packed),
        Some(super::super::Activation::Gelu),
        Kernels::Required,
    )?;
    let gelu = gelu.flatten_all()?.to_vec1::<f32>()?;
    for r in 0..rows {
        let (u, row_scale) = quantize_row_reference(&x[r * inp..(r + 1) * inp]);
        for j in 0..out {
            let sum: i64 = (0..inp)
                .map(|k| (u[k] as i64 - 128) * quantize(w[k * out + j], col_scale[j]) as i64)
                .sum();
            let product = sum as f64 * col_scale[j] as f64 * row_scale as f64;
            let want = product + b[j] as f64;
            let bound = 4.0 * f32::EPSILON as f64 * (product.abs() + b[j].abs() as f64);
            let got = plain[r * out + j] as f64;
            assert!(
                (got - want).abs() <= bound,
                "row {r}, column {j}: {got} vs {want}"
            );
            let g = super::super::element::Act::apply(
                plain[r * out + j],
                super::super::Activation::Gelu,
            );
            assert_eq!(
                gelu[r * out + j].to_bits(),
                g.to_bits(),
                "GELU after the layer"
            );
        }
    }
    Ok(())
}

/// The bf16 rounding of the inputs against the scalar one, bit for bit (ties to even; values
/// chosen at and around ties), at a width of 45 (a partial vector of 32, a partial pair).
#[test]
fn bf16_rounding_is_the_reference() {
    if skip_without(Precision::Bf16) {
        return;
    }
    let (inp, rows) = (45usize, 3);
    let groups = inp.div_ceil(2);
    let mut x: Vec<f32> = values(rows * inp, 8).iter().map(|v| v * 1e3).collect();
    // Exact ties between two bf16 values (the dropped half is 0x8000): one rounds down
    // (even), one up; and a NaN.
    x[1] = f32::from_bits(0x3f80_8000);
    x[2] = f32::from_bits(0x3f81_8000);
    x[50] = f32::NAN;
    let mut a = vec![0u32; rows * groups];
    // SAFETY: the CPU has the instructions (checked above); `a` has the rows' words.
    unsafe { round_rows(&x, inp, groups, &mut a) };
    for r in 0..rows {
        let halves: Vec<u16> = a[r * groups..(r + 1) * groups]
            .iter()
            .flat_map(|w| [*w as u16, (*w >> 16) as u16])
            .collect();
        for k in 0..inp {
            let v = x[r * inp + k];
            let got = halves[k];
            if v.is_nan() {
                assert!(
                    f32::from_bits((got as u32) << 16).is_nan(),
                    "row {r}, input {k}"
                );
            } else {
                assert_eq!(got, bf16_bits(v), "row {r}, input {k}: {v}");
            }
        }
        assert!(halves[inp..].iter().all(|&h| h == 0), "row {r}'s padding");
    }
}

/// A packed bf16 layer against the f64 dot products of the same bf16-rounded values: within
/// the f32 summation bound (inputs × ε × Σ|products|, plus the bias's rounding); 51 inputs
/// (a partial pair), 8 rows, accumulated into a strided destination.
#[test]
fn bf16_layer_is_the_rounded_product_within_rounding() -> crate::Result<()> {
    if skip_without(Precision::Bf16) {
        return Ok(());
    }
    let (inp, out, rows, stride) = (51, BLOCK, 8, BLOCK + 3);
    let w = values(inp * out, 9);
    let b = values(out, 10);
    let x: Vec<f32> = values(rows * inp, 11).iter().map(|v| v * 2.0).collect();
    let packed = Packed::new(Precision::Bf16, &w, &b, inp, out)?;
    let bf = |v: f32| f32::from_bits((bf16_bits(v) as u32) << 16) as f64;
    for accumulate in [false, true] {
        let before = values(rows * stride, 12);
        let mut dst = before.clone();
        packed.apply(&x, rows, &mut dst, stride, accumulate, 1)?;
        for r in 0..rows {
            for j in 0..out {
                let products: Vec<f64> = (0..inp)
                    .map(|k| bf(x[r * inp + k]) * bf(w[k * out + j]))
                    .collect();
                let base = if accumulate {
                    before[r * stride + j]
                } else {
                    b[j]
                } as f64;
                let want = products.iter().sum::<f64>() + base;
                let magnitude: f64 = products.iter().map(|p| p.abs()).sum::<f64>() + base.abs();
                let bound = (inp + 2) as f64 * f32::EPSILON as f64 * magnitude;
                let got = dst[r * stride + j] as f64;
                assert!(
                    (got - want).abs() <= bound,
                    "row {r}, column {j}: {got} vs {want}"
                );
            }
        }
    }
    Ok(())
}

/// Which layers are packed: wide enough in both directions, and whole blocks of columns.
#[test]
fn only_layers_that_fill_blocks_are_packed() {
    assert!(worth_packing(256, 1024) && worth_packing(512, 384) && worth_packing(32, 64));
    assert!(!worth_packing(3, 128) && !worth_packing(64, 1) && !worth_packing(256, 80));
    assert!(Packed::new(Precision::Int8, &[0.0; 3 * 80], &[0.0; 80], 3, 80).is_err());
}
