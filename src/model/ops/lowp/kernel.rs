//! The AVX-512 kernels of the reduced-precision dense layers: the input rows converted
//! (int8: quantized per row into u8 with an offset of 128; bf16: rounded), then tiles of
//! [`ROWS`] rows × one 64-column block, whose sums stay in 24 registers across the whole
//! input, with the scale, the bias (or the destination's values) applied once at the end.

/// Rows per tile: 6 rows × 4 vectors = 24 accumulators, with the 4 weight vectors and the
/// broadcast input within the 32 vector registers.
pub(super) const ROWS: usize = 6;

/// Whether the CPU runs the int8 kernels.
pub(super) fn has_int8() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512bw")
            && is_x86_feature_detected!("avx512vnni")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// Whether the CPU runs the bf16 kernels.
pub(super) fn has_bf16() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512bw")
            && is_x86_feature_detected!("avx512bf16")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

#[cfg(target_arch = "x86_64")]
pub(super) use x86::rows;

/// Off x86-64 no precision but f32 is supported, so [`Packed::apply`] never calls this.
///
/// # Safety
/// None needed: it does nothing.
#[cfg(not(target_arch = "x86_64"))]
pub(super) unsafe fn rows(
    _: &super::pack::Packed,
    _: &[f32],
    _: usize,
    _: &mut [f32],
    _: usize,
    _: bool,
) {
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::super::Precision;
    use super::super::pack::{BLOCK, LANES, Line, Packed, VECS};
    use super::ROWS;
    use std::arch::x86_64::*;

    /// One multiplication's converted inputs and its destination.
    struct Tile<'a> {
        p: &'a Packed,
        /// `[rows][groups]` words: four u8 or two bf16 inputs each.
        a: &'a [u32],
        /// int8: each row's scale (0 for an all-zero row, NaN for one that is not finite).
        row_scale: &'a [f32],
        dst: *mut f32,
        dst_stride: usize,
        accumulate: bool,
    }

    /// `$tile::<n>(args)` for a run-time row count `n` in 1..=6.
    macro_rules! by_rows {
        ($n:expr, $tile:ident, $($arg:expr),*) => {
            match $n {
                1 => $tile::<1>($($arg),*),
                2 => $tile::<2>($($arg),*),
                3 => $tile::<3>($($arg),*),
                4 => $tile::<4>($($arg),*),
                5 => $tile::<5>($($arg),*),
                _ => $tile::<ROWS>($($arg),*),
            }
        };
    }

    /// A tile kernel: `MR` rows × one block, its sums (of `$acc`, starting at `$zero`)
    /// stepped over every input group by `$dot!(sum, input word broadcast, weight vector)`,
    /// then turned into f32 by `$finish!(tile, sum, row, first column)`.
    macro_rules! tile_kernel {
        ($(#[$doc:meta])* $name:ident, $features:literal, $zero:expr, $dot:ident, $finish:ident) => {
            $(#[$doc])*
            ///
            /// # Safety
            /// The CPU has the kernel's instruction sets; rows `r0..r0 + MR` exist in the
            /// tile's inputs and destination, and `block` is one of the layer's blocks.
            #[target_feature(enable = $features)]
            unsafe fn $name<const MR: usize>(t: &Tile<'_>, r0: usize, block: usize) {
                let groups = t.p.groups;
                let w: *const Line = t.p.lines[block * groups * VECS..].as_ptr();
                let a = t.a[r0 * groups..].as_ptr();
                let mut sum = [[$zero; VECS]; MR];
                for g in 0..groups {
                    // SAFETY: group `g` of this block is 4 lines from `w + 4g`; row r's word
                    // `g` is at `a + r·groups + g` (the caller's contract).
                    unsafe {
                        let wl = w.add(g * VECS) as *const __m512i;
                        let wv = [
                            _mm512_load_si512(wl),
                            _mm512_load_si512(wl.add(1)),
                            _mm512_load_si512(wl.add(2)),
                            _mm512_load_si512(wl.add(3)),
                        ];
                        for (r, s) in sum.iter_mut().enumerate() {
                            let x = _mm512_set1_epi32(*a.add(r * groups + g) as i32);
                            for v in 0..VECS {
                                s[v] = $dot!(s[v], x, wv[v]);
                            }
                        }
                    }
                }
                for (r, s) in sum.iter().enumerate() {
                    for (v, s) in s.iter().enumerate() {
                        let col = block * BLOCK + v * LANES;
                        let y = $finish!(t, *s, r0 + r, col);
                        // SAFETY: row r0 + r, columns col..col + 16 of the destination.
                        unsafe { store(t, r0 + r, col, y) };
                    }
                }
            }
        };
    }

    macro_rules! dot_int8 {
        ($s:expr, $x:expr, $w:expr) => {
            _mm512_dpbusd_epi32($s, $x, $w)
        };
    }

    macro_rules! finish_int8 {
        ($t:expr, $s:expr, $row:expr, $col:expr) => {{
            // SAFETY: `col..col + 16` are columns of the layer, whose scales and offsets
            // have `out` entries.
            let (offset, scale) = unsafe {
                (
                    _mm512_loadu_si512($t.p.col_offset.as_ptr().add($col) as *const __m512i),
                    _mm512_loadu_ps($t.p.col_scale.as_ptr().add($col)),
                )
            };
            let exact = _mm512_cvtepi32_ps(_mm512_sub_epi32($s, offset));
            _mm512_mul_ps(
                exact,
                _mm512_mul_ps(scale, _mm512_set1_ps($t.row_scale[$row])),
            )
        }};
    }

    macro_rules! dot_bf16 {
        ($s:expr, $x:expr, $w:expr) => {
            _mm512_dpbf16_ps($s, as_bh($x), as_bh($w))
        };
    }

    macro_rules! finish_bf16 {
        ($t:expr, $s:expr, $row:expr, $col:expr) => {
            $s
        };
    }

    tile_kernel!(
        /// The int8 tile: u8 inputs × i8 weights into exact i32 sums (`vpdpbusd`), then
        /// `(sum − offset) · column scale · row scale`.
        tile_int8,
        "avx512f,avx512bw,avx512vnni",
        _mm512_setzero_si512(),
        dot_int8,
        finish_int8
    );

    tile_kernel!(
        /// The bf16 tile: pairs of bf16 products into f32 sums (`vdpbf16ps`).
        tile_bf16,
        "avx512f,avx512bw,avx512bf16",
        _mm512_setzero_ps(),
        dot_bf16,
        finish_bf16
    );

    /// `rows` rows of `src` through `p` into `dst` (see [`Packed::apply`]), on this thread.
    ///
    /// # Safety
    /// The CPU has the precision's instruction sets; the lengths are as [`Packed::apply`]
    /// checked them.
    pub(in super::super) unsafe fn rows(
        p: &Packed,
        src: &[f32],
        rows: usize,
        dst: &mut [f32],
        dst_stride: usize,
        accumulate: bool,
    ) {
        SCRATCH.with_borrow_mut(|(a, row_scale)| {
            a.resize(rows * p.groups, 0);
            row_scale.resize(rows, 1.0);
            let (a, row_scale) = (&mut a[..rows * p.groups], &mut row_scale[..rows]);
            // SAFETY: the caller's contract; `a` has `rows × groups` words.
            unsafe {
                match p.precision {
                    Precision::Int8 => quantize_rows(src, p.inp, p.groups, a, row_scale),
                    _ => round_rows(src, p.inp, p.groups, a),
                }
            }
            let t = Tile {
                p,
                a,
                row_scale,
                dst: dst.as_mut_ptr(),
                dst_stride,
                accumulate,
            };
            // SAFETY: the caller's contract.
            unsafe { multiply(&t, rows) };
        });
    }

    thread_local! {
        /// Each thread's converted inputs and row scales, reused from call to call (every word
        /// of the rows in use is written before it is read).
        static SCRATCH: std::cell::RefCell<(Vec<u32>, Vec<f32>)> = Default::default();
    }

    /// Every tile of `rows` rows × the layer's blocks.
    ///
    /// # Safety
    /// As [`rows`]: the CPU has the instructions; the tile's rows exist.
    unsafe fn multiply(t: &Tile<'_>, rows: usize) {
        let p = t.p;
        for block in 0..p.out / BLOCK {
            let mut r0 = 0;
            while r0 < rows {
                let n = (rows - r0).min(ROWS);
                // SAFETY: rows r0..r0 + n exist in `a` and `dst`, block columns in `dst`.
                unsafe {
                    match p.precision {
                        Precision::Int8 => by_rows!(n, tile_int8, t, r0, block),
                        _ => by_rows!(n, tile_bf16, t, r0, block),
                    }
                }
                r0 += n;
            }
        }
    }

    /// Sixteen bf16 pairs read as the bf16 vector type (the same 512 bits).
    #[inline(always)]
    fn as_bh(x: __m512i) -> __m512bh {
        // SAFETY: both are 512 bits of plain data; every bit pattern is a valid value.
        unsafe { std::mem::transmute::<__m512i, __m512bh>(x) }
    }

    /// Writes `y` (+ the bias, or + the destination's values when accumulating) to row `row`,
    /// columns `col..col + 16` of the destination.
    ///
    /// # Safety
    /// That row and those columns are inside the destination.
    #[target_feature(enable = "avx512f")]
    unsafe fn store(t: &Tile<'_>, row: usize, col: usize, y: __m512) {
        // SAFETY: the caller's contract; the bias has `out` entries.
        unsafe {
            let dst = t.dst.add(row * t.dst_stride + col);
            let base = match t.accumulate {
                true => _mm512_loadu_ps(dst),
                false => _mm512_loadu_ps(t.p.bias.as_ptr().add(col)),
            };
            _mm512_storeu_ps(dst, _mm512_add_ps(y, base));
        }
    }

    /// The mask of the first `n` (≤ 16) lanes.
    fn lanes(n: usize) -> __mmask16 {
        ((1u32 << n) - 1) as __mmask16
    }

    /// Quantizes each row of `src` (`inp` wide) into `a` (`groups` words a row, four u8 each:
    /// `round(x / scale) + 128`, ties to even, padding 128) with `scale = max |x| / 127` in
    /// `row_scale` (0 for a row of zeros, NaN for a row with a value that is not finite).
    ///
    /// # Safety
    /// The CPU has AVX-512 F and BW; `src` holds whole rows; `a` has `groups ≥ inp / 4` words
    /// per row of `src`, `row_scale` an entry per row.
    #[target_feature(enable = "avx512f,avx512bw")]
    pub(in super::super) unsafe fn quantize_rows(
        src: &[f32],
        inp: usize,
        groups: usize,
        a: &mut [u32],
        row_scale: &mut [f32],
    ) {
        for (r, x) in src.chunks_exact(inp).enumerate() {
            let out = a[r * groups..(r + 1) * groups].as_mut_ptr() as *mut u8;
            let (mut max, mut poison) = (_mm512_setzero_ps(), _mm512_setzero_ps());
            for c in x.chunks(LANES) {
                // SAFETY: the first `c.len()` lanes are `c`.
                let v = unsafe { _mm512_maskz_loadu_ps(lanes(c.len()), c.as_ptr()) };
                max = _mm512_max_ps(max, _mm512_abs_ps(v));
                // x · 0 is NaN exactly when x is infinite or NaN.
                poison = _mm512_add_ps(poison, _mm512_mul_ps(v, _mm512_setzero_ps()));
            }
            let amax = _mm512_reduce_max_ps(max);
            let finite = _mm512_reduce_add_ps(poison) == 0.0;
            if !finite || amax == 0.0 {
                // SAFETY: the row's words are `groups × 4 ≥ inp` bytes.
                unsafe { std::ptr::write_bytes(out, 128, groups * 4) };
                row_scale[r] = if finite { 0.0 } else { f32::NAN };
                continue;
            }
            // SAFETY: bytes inp..groups × 4 are the row's padding, inside its words.
            unsafe { std::ptr::write_bytes(out.add(inp), 128, groups * 4 - inp) };
            row_scale[r] = amax / 127.0;
            let inv = _mm512_set1_ps(127.0 / amax);
            for (i, c) in x.chunks(LANES).enumerate() {
                // SAFETY: as above; bytes i·16.. of the row hold this chunk.
                unsafe {
                    let v = _mm512_maskz_loadu_ps(lanes(c.len()), c.as_ptr());
                    let q = _mm512_cvt_roundps_epi32::<
                        { _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC },
                    >(_mm512_mul_ps(v, inv));
                    let u = _mm512_cvtusepi32_epi8(_mm512_add_epi32(q, _mm512_set1_epi32(128)));
                    // The register form and a plain store: the masked store form of this
                    // conversion is many times slower on some CPUs (AMD Zen 4 and 5).
                    let at = out.add(i * LANES);
                    if c.len() == LANES {
                        _mm_storeu_si128(at as *mut __m128i, u);
                    } else {
                        let mut tail = [0u8; LANES];
                        _mm_storeu_si128(tail.as_mut_ptr() as *mut __m128i, u);
                        std::ptr::copy_nonoverlapping(tail.as_ptr(), at, c.len());
                    }
                }
            }
        }
    }

    /// Rounds each row of `src` (`inp` wide) to bf16 into `a` (`groups` words a row, two
    /// values each, low first; padding 0), to nearest with ties to even.
    ///
    /// # Safety
    /// The CPU has AVX-512 F, BW and BF16; `src` holds whole rows; `a` has `groups ≥ inp / 2`
    /// words per row of `src`.
    #[target_feature(enable = "avx512f,avx512bw,avx512bf16")]
    pub(in super::super) unsafe fn round_rows(
        src: &[f32],
        inp: usize,
        groups: usize,
        a: &mut [u32],
    ) {
        for (r, x) in src.chunks_exact(inp).enumerate() {
            let row = &mut a[r * groups..(r + 1) * groups];
            row.fill(0);
            let out = row.as_mut_ptr() as *mut u16;
            for (i, c) in x.chunks(2 * LANES).enumerate() {
                let (lo, hi) = c.split_at(c.len().min(LANES));
                // SAFETY: the loads read the lanes of `lo` and `hi` only; the store writes
                // `c.len()` values at i·32.., inside the row's `2·groups ≥ inp` values.
                unsafe {
                    let lo = _mm512_maskz_loadu_ps(lanes(lo.len()), lo.as_ptr());
                    let hi = _mm512_maskz_loadu_ps(lanes(hi.len()), hi.as_ptr());
                    let pairs: __m512i = std::mem::transmute(_mm512_cvtne2ps_pbh(hi, lo));
                    let mask = (((1u64 << c.len()) - 1) & 0xffff_ffff) as __mmask32;
                    _mm512_mask_storeu_epi16(out.add(i * 2 * LANES) as *mut i16, mask, pairs);
                }
            }
        }
    }
}

#[cfg(test)]
pub(super) use x86::{quantize_rows, round_rows};
