//! Vectorizable `(sin x, cos x)` of many angles at once: [`sin_cos_n`] for a fixed number of
//! angles (what generated modules call with every angle of a function), [`sin_cos_slice`]
//! for any number (batched evaluation).
//!
//! Two branch-free kernels:
//!
//! - the **baseline** kernel ([`sin_cos_n_portable`], what [`crate::simd::Portable`] runs),
//!   bit-identical on every target: each lane runs the same scalar code — musl's algorithm
//!   with its branches taken out — so LLVM vectorizes the loop over lanes on stable Rust
//!   (two f64 lanes with the baseline SSE2 of x86_64). Described below.
//! - on x86_64 CPUs with AVX2 and FMA (detected at run time by CPUID and XCR0, once, with
//!   the `cpufeatures` crate), the
//!   **fused-multiply-add** kernel (`x86.rs`: explicit 256-bit intrinsics, and the same
//!   operations on 512-bit vectors for [`crate::simd::Avx512`], bit-identical): a
//!   Cody–Waite reduction with FMAs and Fast2Sum (ten operations instead of eighteen), the
//!   same polynomials in Estrin's form, ≈ 45 vector instructions per four or eight lanes;
//!   within the same bound, not bit-identical to the baseline. [`sin_cos_n`] and
//!   [`sin_cos_slice`] pick it; generated modules reach it through
//!   [`crate::simd::dispatch`], inlined into their body.
//!
//! `unsafe` (each block with its `SAFETY` note, docs/simd.md): calling the
//! `#[target_feature]` instances once the detection succeeded, and the FMA kernel's helpers
//! as `unsafe fn` (so that they can be `#[inline(always)]`). This module, `x86.rs` and
//! [`crate::simd`] are the only places in the workspace where `unsafe_code` is allowed (the
//! workspace lints deny it everywhere else).
//!
//! The baseline kernel:
//!
//! 1. **Range reduction** (musl's `__rem_pio2`, medium case, its three rounds always,
//!    with TwoSum where musl branches to a Fast2Sum):
//!    `n = round(x·2/π)` by the `1.5·2⁵²` rounding trick (its low bits are the quadrant),
//!    then `x − n·π/2` with π/2 split in four parts (`PIO2_1 + PIO2_2 + PIO2_3 + PIO2_3T`,
//!    the first three with ≤ 33 significant bits so that `n·PIO2_k` is exact for
//!    `n < 2²⁰`) and the rounding errors carried in a tail: the reduced argument
//!    `y₀ + y₁` is good to about 151 bits *absolute*, which keeps it accurate relative to
//!    itself even where `x` is closest to a multiple of π/2.
//! 2. **Kernels** on `[−π/4, π/4]` (musl's `__sin` and `__cos`, degree-13 and -14 minimax
//!    polynomials that take the tail `y₁`).
//! 3. **Quadrant**: swap and negate by bit masks.
//!
//! Lanes with `|x| > REDUCE_LIMIT` (2²⁰ rad, where `n` would need more than 20 bits) or
//! not finite are recomputed afterwards with `libm::sincos` (same results as the scalar
//! path; NaN and ±∞ give NaN), after one test of all lanes; the vector code stays
//! branch-free.
//!
//! **Error bound**: < 1 ulp for |x| ≤ 2²⁰, asserted ≤ 2 ulp (issue 17) for every kernel
//! and instruction set the machine has by `crates/awr-core/tests/it/sincos.rs`, against a
//! 320-bit fixed-point reference (π by Machin's formula, exact reduction, Taylor series).
//! Measured over 50 000 angles (uniform in ±10⁶ rad, log-uniform magnitudes 10⁻⁸…10⁶, and
//! ±7 rad): at most **0.74 ulp** (baseline) and **0.85 ulp** (FMA kernel, AVX2 and AVX-512
//! alike); `libm::sincos` measures 0.71 ulp on the same reference. **0.50 ulp** for both at
//! the double nearest to *every* `kπ/2` below 2²⁰ (667 544 angles, the hardest reductions)
//! and ±2 ulp around 5 000 of them. Uses only `core` and `libm` (no_std).

use crate::{DimError, check_len};

/// Largest |x| the vector path reduces itself (2²⁰ rad ≈ 1.05·10⁶); beyond, `libm::sincos`.
pub const REDUCE_LIMIT: f64 = 1_048_576.0;

/// 2/π (musl's `invpio2`).
const INVPIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// `1.5·2⁵²`: adding it rounds to an integer and leaves that integer in the low bits.
const TOINT: f64 = 6_755_399_441_055_744.0;
/// First 33 bits of π/2.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// Next 33 bits of π/2.
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// Next 33 bits of π/2.
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// π/2 − (`PIO2_1` + `PIO2_2` + `PIO2_3`).
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);

// musl's __sin coefficients (bit patterns from its source).
const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
// musl's __cos coefficients.
const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

/// `a + b` and its rounding error, exactly (Knuth's TwoSum; no precondition).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let a1 = s - b;
    let b1 = s - a1;
    (s, (a - a1) + (b - b1))
}

/// One lane, branch-free: `(sin x, cos x)`, valid for finite |x| ≤ [`REDUCE_LIMIT`].
#[inline(always)]
fn lane(x: f64) -> (f64, f64) {
    // n = round(x·2/π); the low bits of `kx` are n modulo 2⁵¹ in two's complement.
    let kx = x * INVPIO2 + TOINT;
    let n = kx.to_bits();
    let f = kx - TOINT;
    // Round 1: x − f·PIO2_1 is exact (f·PIO2_1 is, and Sterbenz's lemma).
    let a = x - f * PIO2_1;
    // Rounds 2 and 3: subtract f·PIO2_2, then f·PIO2_3 (both products exact), keeping
    // each rounding error exactly (TwoSum: musl branches to use Fast2Sum only where the
    // cancellation makes it exact; unconditional rounds need the general form).
    let (r, e2) = two_sum(a, -(f * PIO2_2));
    let (r, e3) = two_sum(r, -(f * PIO2_3));
    // x − f·π/2 = y0 + y1 with y0 = r and y1 = e2 + e3 − f·PIO2_3T, to about 151 bits
    // absolute. y1 is not renormalised into y0 (musl's `y0 = r − w; y1 = (r − y0) − w`):
    // the kernels need only |y1| ≪ |y0|, and starting them on `r` right away shortens the
    // dependency chain of one call by a quarter (what a call of a few angles waits for).
    let y0 = r;
    let y1 = (e2 + e3) - f * PIO2_3T;
    // Kernels on [−π/4, π/4] with the tail y1.
    let z = y0 * y0;
    let zz = z * z;
    let rs = S2 + z * (S3 + z * S4) + z * zz * (S5 + z * S6);
    let v = z * y0;
    let s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S1);
    let rc = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_hz = 1.0 - hz;
    let c = one_hz + (((1.0 - one_hz) - hz) + (z * rc - y0 * y1));
    quadrant(n, s, c)
}

/// `(sin, cos)` of `x` from those of the reduced argument, by the quadrant `n mod 4`:
/// (s, c), (c, −s), (−s, −c), (−c, s); bit masks, no branch.
#[inline(always)]
fn quadrant(n: u64, s: f64, c: f64) -> (f64, f64) {
    let swap = 0u64.wrapping_sub(n & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = (n & 2) << 62;
    let cos_sign = (n.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

/// Four lanes: a fixed-width block LLVM turns into two SSE2 or one AVX2 vector.
#[inline(always)]
pub(crate) fn block(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let mut s = [0.0; 4];
    let mut c = [0.0; 4];
    for i in 0..4 {
        (s[i], c[i]) = lane(x[i]);
    }
    (s, c)
}

/// `(sin x, cos x)` of `N` angles at once, each within 1 ulp (module docs): the generated
/// modules' SIMD path evaluates every angle of a function in one call. No allocation;
/// branch-free blocks of four lanes (the last padded; `N` a multiple of 4 wastes none) that
/// LLVM vectorizes, then `libm::sincos` for any lane beyond [`REDUCE_LIMIT`] or not finite.
///
/// On x86_64 built without AVX2 and FMA (the default target), the kernel with fused
/// multiply-adds compiled for AVX2 ([`crate::simd::Avx2Fma`]) is chosen at run time when
/// the CPU has both (results within the same bound, not bit-identical to the baseline
/// kernel's). Generated modules call the kernels through [`crate::simd::dispatch`]
/// instead, so that their whole body is compiled for the chosen instruction set.
#[inline]
#[must_use]
pub fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    #[cfg(target_arch = "x86_64")]
    if x86::has_avx2_fma() {
        // SAFETY: `sin_cos_n_fma` needs AVX2 and FMA, which `has_avx2_fma` checked (CPUID
        // leaves 1 and 7, and XCR0 for the OS saving the AVX state).
        return unsafe { x86::sin_cos_n_fma(x) };
    }
    baseline(x)
}

/// [`portable`] out of line (a caller that inlined it beside the AVX2 call grew past
/// LLVM's inlining limit: a generated `constraints` stopped being inlined into
/// `eval_into`, measured 40 → 79 ns for the swerve).
#[inline(never)]
fn baseline<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    portable(x)
}

/// The baseline kernel of [`sin_cos_n`] (no fused multiply-add; what [`crate::simd::Portable`]
/// runs), whatever the CPU: bit-identical on every target.
#[inline(always)]
#[must_use]
pub fn sin_cos_n_portable<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    portable(x)
}

/// The kernel itself, inlined into its callers.
#[inline(always)]
pub(crate) fn portable<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    // Full blocks, then the last `N % 4` lanes padded with zeros (fixed sizes after
    // monomorphisation: a variable-length tail copy measured 25 % slower for N = 6).
    for b in 0..N / 4 {
        let k = 4 * b;
        let (sb, cb) = block([x[k], x[k + 1], x[k + 2], x[k + 3]]);
        s[k..k + 4].copy_from_slice(&sb);
        c[k..k + 4].copy_from_slice(&cb);
    }
    let (k, rem) = (N / 4 * 4, N % 4);
    if rem != 0 {
        let mut xb = [0.0; 4];
        xb[..rem].copy_from_slice(&x[k..]);
        let (sb, cb) = block(xb);
        s[k..].copy_from_slice(&sb[..rem]);
        c[k..].copy_from_slice(&cb[..rem]);
    }
    if !all_reduced(&x) {
        fix_far(&x, &mut s, &mut c);
    }
    (s, c)
}

/// x86_64: detection of AVX2+FMA and AVX-512 (`cpufeatures`), and the fused-multiply-add
/// kernel (`x86.rs`).
#[cfg(target_arch = "x86_64")]
pub(crate) mod x86;

/// Whether the vector path reduces `x` (false for NaN and ±∞).
#[inline(always)]
fn reduced(x: f64) -> bool {
    x.abs() <= REDUCE_LIMIT
}

/// Whether every lane is reduced by the vector path: one comparison per lane and a mask,
/// without the early exit of `Iterator::all` (which compiled to a compare chain).
#[inline(always)]
fn all_reduced(x: &[f64]) -> bool {
    x.iter().fold(true, |all, x| all & reduced(*x))
}

/// The lanes the vector path does not reduce, by `libm::sincos`.
#[cold]
#[inline(never)]
fn fix_far(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    for ((x, s), c) in x.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
        if !reduced(*x) {
            (*s, *c) = libm::sincos(*x);
        }
    }
}

/// `(sin, cos)` of every element of `x` into `s` and `c`, four lanes at a time (the tail
/// padded), with [`sin_cos_n`]'s kernel and its run-time choice made once for the whole
/// slice.
///
/// # Errors
///
/// [`DimError`] if `s` or `c` is not as long as `x` (nothing is written then): the
/// crate's one policy for wrong lengths, no truncation, no panic.
pub fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) -> Result<(), DimError> {
    check_len("s", s.len(), x.len())?;
    check_len("c", c.len(), x.len())?;
    #[cfg(target_arch = "x86_64")]
    if x86::has_avx2_fma() {
        // SAFETY: as in `sin_cos_n`: AVX2 and FMA support was checked.
        unsafe { x86::slice_fma(x, s, c) };
        return Ok(());
    }
    slice_portable(x, s, c);
    Ok(())
}

#[inline(always)]
fn slice_portable(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let n = x.len().min(s.len()).min(c.len());
    let (x, s, c) = (&x[..n], &mut s[..n], &mut c[..n]);
    let mut xs = x.chunks_exact(4);
    let mut ss = s.chunks_exact_mut(4);
    let mut cs = c.chunks_exact_mut(4);
    for ((x, s), c) in (&mut xs).zip(&mut ss).zip(&mut cs) {
        let (a, b) = portable([x[0], x[1], x[2], x[3]]);
        s.copy_from_slice(&a);
        c.copy_from_slice(&b);
    }
    let (x, s, c) = (xs.remainder(), ss.into_remainder(), cs.into_remainder());
    if !x.is_empty() {
        let mut buf = [0.0; 4];
        buf[..x.len()].copy_from_slice(x);
        let (a, b) = portable(buf);
        s.copy_from_slice(&a[..x.len()]);
        c.copy_from_slice(&b[..x.len()]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_values() {
        let (s, c) = sin_cos_n([0.0, -0.0, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300]);
        assert_eq!(s[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(s[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!((c[0], c[1]), (1.0, 1.0));
        for i in 2..5 {
            assert!(s[i].is_nan() && c[i].is_nan());
        }
        assert_eq!((s[5], c[5]), libm::sincos(1e300));
    }

    #[test]
    fn dispatched_kernel_is_close_to_the_baseline() {
        // The FMA kernel rounds differently; both are within 1 ulp (tests/it/sincos.rs
        // measures each against a 320-bit reference), so they differ by at most 2.
        let mut k = 1u64;
        for _ in 0..2000 {
            let x: [f64; 8] = core::array::from_fn(|_| {
                k = k
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((k >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e6
            });
            let (a, b) = (sin_cos_n(x), portable(x));
            for (i, x) in x.iter().enumerate() {
                for (u, v) in [(a.0[i], b.0[i]), (a.1[i], b.1[i])] {
                    assert!((u - v).abs() <= 2.0 * f64::EPSILON * v.abs(), "{x} {u} {v}");
                }
            }
        }
    }

    #[test]
    fn slice_matches_array() {
        let x: [f64; 11] = core::array::from_fn(|i| i as f64 * 0.7 - 3.0);
        let (mut s, mut c) = ([0.0; 11], [0.0; 11]);
        sin_cos_slice(&x, &mut s, &mut c).unwrap();
        let (s2, c2) = sin_cos_n(x);
        assert_eq!((s, c), (s2, c2));
    }

    #[test]
    fn slice_lengths_must_agree() {
        let x = [0.5; 5];
        let (mut s, mut c, mut short) = ([7.0; 5], [7.0; 5], [7.0; 4]);
        let e = sin_cos_slice(&x, &mut short, &mut c).unwrap_err();
        assert_eq!(
            e,
            DimError {
                argument: "s",
                expected: 5,
                got: 4
            }
        );
        let e = sin_cos_slice(&x, &mut s, &mut [7.0; 6]).unwrap_err();
        assert_eq!((e.argument, e.expected, e.got), ("c", 5, 6));
        // Nothing written on error.
        assert_eq!((s, c, short), ([7.0; 5], [7.0; 5], [7.0; 4]));
        assert!(sin_cos_slice(&[], &mut [], &mut []).is_ok());
    }
}
