//! x86_64: run-time detection of AVX2+FMA and of AVX-512 (the `cpufeatures` crate: CPUID
//! and XCR0, once, `no_std`), and the fused-multiply-add kernel written with explicit vector intrinsics:
//! one generic body ([`kernel`]) over a lane type ([`Vf64`]), instantiated for 256-bit
//! vectors ([`V4`], AVX2+FMA) and 512-bit vectors ([`V8`], AVX-512F). Every lane operation
//! of the body is one IEEE operation (add, subtract, multiply, fused multiply-add) or an
//! exact bit operation, in the same order for both widths, so the AVX2 and AVX-512 results
//! are bit-identical; only the instruction count per lane differs.
//!
//! The kernel (module docs of [`super`] for the algorithm it shares with the baseline one):
//!
//! 1. **Cody–Waite reduction with fused multiply-adds**, one for sine and cosine:
//!    `n = round(x·2/π)` (the `1.5·2⁵²` trick, quadrant in the low bits), then
//!    `r₁ = x − n·C₁` by one FMA with `C₁` = π/2 rounded to 53 bits — exact: the product
//!    is exact inside the FMA, and for `n ≠ 0` (|x| > π/4 > 1/2) both `x` and `n·C₁` are
//!    multiples of 2⁻⁵³ while |r₁| < 1, so `r₁` has at most 53 significant bits. Then
//!    `n·C₂ = p_h + p_l` exactly (a product and its FMA error) with `C₂` the next 53 bits,
//!    and `y₀ = r₁ − p_h` with its rounding error by **Fast2Sum** — exact although
//!    |r₁| < |p_h| is possible: then |p_h| < 2⁻³⁴ (as |n| < 2²⁰), so `ulp(p_h)` ≤ 2⁻⁸⁶
//!    divides `r₁` (a multiple of 2⁻⁵³), which is all Fast2Sum needs. The tail
//!    `y₁ = (e − p_l) − n·C₃` (`C₃` the third 53 bits; what is left of π/2, < 2⁻¹⁶⁰, times
//!    |n| < 2²⁰ is far below the last bit of the smallest reduced argument, ≈ 2⁻⁶¹ for
//!    |x| < 2²⁰). Ten operations instead of the baseline's eighteen (which needs 33-bit
//!    parts of π/2 and TwoSum, having no FMA).
//! 2. **Polynomials**: musl's `__sin`/`__cos` minimax coefficients (degree 13 and 14 on
//!    [−π/4, π/4]: the least degree that keeps the kernel below 1 ulp — one degree less
//!    is ≈ 30 ulp), in Estrin's form in `z = y₀²` with shared `z²`, `z⁴` (as many
//!    multiply-adds as Horner, a dependency chain half as long), each multiply-add rounded
//!    once. The tail enters to first order: `sin ≈ y₀ + y₀³·P(z) + y₁(1 − z/2)`,
//!    `cos ≈ 1 − y₀²/2 + z²·Q(z) − y₀·y₁`, where `1 − y₀²/2` is one FMA of the *exact*
//!    square plus its rounding error by a second FMA (more accurate than musl's
//!    compensation of `1 − z/2`, which starts from the rounded `z`).
//! 3. **Quadrant**: swap by a blend on bit 0 of `n`, signs by exclusive or.
//!
//! About 45 vector instructions per vector of lanes, plus one "any lane beyond
//! [`REDUCE_LIMIT`] or not finite?" test whose rare `true` recomputes those lanes with
//! `libm::sincos`. Measured error: `crates/awr-core/tests/it/sincos.rs` (module docs of
//! [`super`]).
//!
//! Safety: every function here that executes vector instructions is an `unsafe fn` whose
//! caller guarantees the instruction set (a [`crate::simd::Avx2Fma`] or
//! [`crate::simd::Avx512`] token exists only after the detection succeeded), or a
//! `#[target_feature]` function called under the same guarantee. They are `unsafe fn`
//! rather than `#[target_feature]` so that they can be `#[inline(always)]`: a
//! `#[target_feature]` kernel was kept out of line by LLVM (measured 50 → 72 ns).

use super::fix_far;
use super::{C1, C2, C3, C4, C5, C6, INVPIO2, REDUCE_LIMIT, S1, S2, S3, S4, S5, S6, TOINT};
use crate::simd::F64x4;
use core::arch::x86_64::*;

/// π/2 rounded to 53 bits.
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5444_2D18);
/// π/2 − `PIO2_HI`, rounded.
const PIO2_MID: f64 = f64::from_bits(0x3C91_A626_3314_5C07);
/// π/2 − `PIO2_HI` − `PIO2_MID`, rounded (what remains is ≈ 5.6·10⁻⁵⁰).
const PIO2_LO: f64 = f64::from_bits(0xB91F_1976_B7ED_8FBC);

// CPU detection by the `cpufeatures` crate (CPUID and, for the OS's register state, XGETBV;
// detected once, cached in an atomic; `no_std`); a build with the target features enabled
// skips it.
cpufeatures::new!(cpuid_avx2_fma, "avx2", "fma");
cpufeatures::new!(
    cpuid_avx512,
    "avx2",
    "fma",
    "avx512f",
    "avx512dq",
    "avx512vl"
);

/// Whether the CPU and the OS support AVX2 and FMA (detected once).
#[inline(always)]
pub(crate) fn has_avx2_fma() -> bool {
    cpuid_avx2_fma::get()
}

/// Whether the CPU and the OS support AVX2, FMA and AVX-512 F, DQ and VL (detected once).
#[inline(always)]
pub(crate) fn has_avx512() -> bool {
    cpuid_avx512::get()
}

/// A vector of `f64` lanes and the operations [`kernel`] needs, each one IEEE operation
/// per lane (or exact bit operations), so that every width computes the same bits.
///
/// # Safety
/// Every method executes vector instructions: the caller guarantees the CPU has them
/// (AVX2 and FMA for [`V4`], AVX-512F for [`V8`]).
pub(crate) trait Vf64: Copy {
    /// `v` in every lane.
    unsafe fn splat(v: f64) -> Self;
    unsafe fn add(self, b: Self) -> Self;
    unsafe fn sub(self, b: Self) -> Self;
    unsafe fn mul(self, b: Self) -> Self;
    /// `self·b + c`, rounded once.
    unsafe fn mul_add(self, b: Self, c: Self) -> Self;
    /// `self·b − c`, rounded once.
    unsafe fn mul_sub(self, b: Self, c: Self) -> Self;
    /// `c − self·b`, rounded once.
    unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// `(sin, cos)` of the argument from those of the reduced one, by the quadrant in the
    /// low bits of `kx`'s bit pattern: (s, c), (c, −s), (−s, −c), (−c, s).
    unsafe fn quadrant(kx: Self, s: Self, c: Self) -> (Self, Self);
    /// Whether some lane has |x| > [`REDUCE_LIMIT`] or is not finite.
    unsafe fn any_far(self) -> bool;
    /// The lanes with |x| > [`REDUCE_LIMIT`] or not finite, as a mask.
    unsafe fn far_mask(self) -> Self::Mask;
    /// A lane mask.
    type Mask;
}

/// Four lanes in a 256-bit register (AVX2 and FMA).
#[derive(Clone, Copy)]
pub(crate) struct V4(pub(crate) __m256d);

/// Eight lanes in a 512-bit register (AVX-512F).
#[derive(Clone, Copy)]
pub(crate) struct V8(pub(crate) __m512d);

// SAFETY (every method): the caller guarantees AVX2 and FMA (trait docs).
impl Vf64 for V4 {
    #[inline(always)]
    unsafe fn splat(v: f64) -> Self {
        unsafe { V4(_mm256_set1_pd(v)) }
    }
    #[inline(always)]
    unsafe fn add(self, b: Self) -> Self {
        unsafe { V4(_mm256_add_pd(self.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn sub(self, b: Self) -> Self {
        unsafe { V4(_mm256_sub_pd(self.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn mul(self, b: Self) -> Self {
        unsafe { V4(_mm256_mul_pd(self.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn mul_add(self, b: Self, c: Self) -> Self {
        unsafe { V4(_mm256_fmadd_pd(self.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn mul_sub(self, b: Self, c: Self) -> Self {
        unsafe { V4(_mm256_fmsub_pd(self.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self {
        unsafe { V4(_mm256_fnmadd_pd(self.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn quadrant(kx: Self, s: Self, c: Self) -> (Self, Self) {
        unsafe {
            let n = _mm256_castpd_si256(kx.0);
            // Bit 0 of n in the sign bit: what `blendv` reads, and the extra cosine sign.
            let odd = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(n));
            let (s2, c2) = (
                _mm256_blendv_pd(s.0, c.0, odd),
                _mm256_blendv_pd(c.0, s.0, odd),
            );
            // Sine negative in quadrants 2, 3 (bit 1); cosine in 1, 2 (bit 1 xor bit 0).
            let sin_sign = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(_mm256_srli_epi64::<1>(n)));
            let cos_sign = _mm256_xor_pd(sin_sign, odd);
            (
                V4(_mm256_xor_pd(s2, sin_sign)),
                V4(_mm256_xor_pd(c2, cos_sign)),
            )
        }
    }
    type Mask = __m256d;
    #[inline(always)]
    unsafe fn far_mask(self) -> __m256d {
        unsafe {
            let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0);
            // Not (|x| ≤ limit): true for NaN too.
            _mm256_cmp_pd::<_CMP_NLE_UQ>(abs, _mm256_set1_pd(REDUCE_LIMIT))
        }
    }
    #[inline(always)]
    unsafe fn any_far(self) -> bool {
        unsafe { _mm256_movemask_pd(self.far_mask()) != 0 }
    }
}

// SAFETY (every method): the caller guarantees AVX-512F (trait docs).
impl Vf64 for V8 {
    #[inline(always)]
    unsafe fn splat(v: f64) -> Self {
        unsafe { V8(_mm512_set1_pd(v)) }
    }
    #[inline(always)]
    unsafe fn add(self, b: Self) -> Self {
        unsafe { V8(_mm512_add_pd(self.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn sub(self, b: Self) -> Self {
        unsafe { V8(_mm512_sub_pd(self.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn mul(self, b: Self) -> Self {
        unsafe { V8(_mm512_mul_pd(self.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn mul_add(self, b: Self, c: Self) -> Self {
        unsafe { V8(_mm512_fmadd_pd(self.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn mul_sub(self, b: Self, c: Self) -> Self {
        unsafe { V8(_mm512_fmsub_pd(self.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self {
        unsafe { V8(_mm512_fnmadd_pd(self.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn quadrant(kx: Self, s: Self, c: Self) -> (Self, Self) {
        unsafe {
            let n = _mm512_castpd_si512(kx.0);
            let odd = _mm512_test_epi64_mask(n, _mm512_set1_epi64(1));
            let (s2, c2) = (
                _mm512_mask_blend_pd(odd, s.0, c.0),
                _mm512_mask_blend_pd(odd, c.0, s.0),
            );
            let sin_sign = _mm512_slli_epi64::<63>(_mm512_srli_epi64::<1>(n));
            let cos_sign = _mm512_xor_si512(sin_sign, _mm512_slli_epi64::<63>(n));
            (
                V8(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(s2),
                    sin_sign,
                ))),
                V8(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(c2),
                    cos_sign,
                ))),
            )
        }
    }
    type Mask = __mmask8;
    #[inline(always)]
    unsafe fn far_mask(self) -> __mmask8 {
        unsafe {
            _mm512_cmp_pd_mask::<_CMP_NLE_UQ>(_mm512_abs_pd(self.0), _mm512_set1_pd(REDUCE_LIMIT))
        }
    }
    #[inline(always)]
    unsafe fn any_far(self) -> bool {
        unsafe { self.far_mask() != 0 }
    }
}

/// `(sin x, cos x)` of every lane (valid for finite |x| ≤ [`REDUCE_LIMIT`]; the callers
/// recompute the others), module docs for the algorithm.
///
/// # Safety
/// As [`Vf64`]: the caller guarantees `V`'s instruction set.
#[inline(always)]
pub(crate) unsafe fn kernel<V: Vf64>(x: V) -> (V, V) {
    // SAFETY: the caller guarantees the instruction set.
    unsafe {
        let k = |v: f64| V::splat(v);
        // Reduction: n = round(x·2/π) in the low bits of kx, x − n·π/2 = y0 + y1.
        let kx = x.mul_add(k(INVPIO2), k(TOINT));
        let f = kx.sub(k(TOINT));
        let r1 = f.neg_mul_add(k(PIO2_HI), x);
        let ph = f.mul(k(PIO2_MID));
        let pl = f.mul_sub(k(PIO2_MID), ph);
        let y0 = r1.sub(ph);
        let e = r1.sub(y0).sub(ph);
        // The tail negated, −y1 (exactly: negation commutes with rounding), so that the
        // sine below gets sin(−0) = −0 without another operation.
        let ny1 = f.mul_add(k(PIO2_LO), pl.sub(e));
        let z = y0.mul(y0);
        let z2 = z.mul(z);
        let z4 = z2.mul(z2);
        // sin = y0 − w, w = −(y0³·P(z) + y1), negated as musl does so that sin(−0) = −0
        // (musl's y1·z/2 term is below 0.16 ulp of the result and left out: measured).
        let ps = z4.mul_add(
            z.mul_add(k(S6), k(S5)),
            z2.mul_add(z.mul_add(k(S4), k(S3)), z.mul_add(k(S2), k(S1))),
        );
        let v = z.mul(y0);
        let w = v.neg_mul_add(ps, ny1);
        let s = y0.sub(w);
        // cos = h + (eh − y0·y1 + z²·Q(z)), h + eh = 1 − y0²/2 (two FMAs of the exact square).
        let m = y0.mul(k(-0.5));
        let one = k(1.0);
        let h = m.mul_add(y0, one);
        let eh = m.mul_add(y0, one.sub(h));
        let ehu = y0.mul_add(ny1, eh);
        let pc = z4.mul_add(
            z.mul_add(k(C6), k(C5)),
            z2.mul_add(z.mul_add(k(C4), k(C3)), z.mul_add(k(C2), k(C1))),
        );
        let c = h.add(z2.mul_add(pc, ehu));
        V::quadrant(kx, s, c)
    }
}

/// A lane vector as a register value, built from its four values (not through memory:
/// a vector load of four values just stored one by one stalls store-to-load forwarding,
/// measured +4 ns on a swerve evaluation; LLVM turns this into one load where the values
/// sit in memory side by side).
///
/// # Safety
/// The CPU must support AVX.
#[inline(always)]
unsafe fn m256(x: F64x4) -> __m256d {
    let [a, b, c, d] = x.0;
    // SAFETY: the caller guarantees AVX.
    unsafe { _mm256_set_pd(d, c, b, a) }
}

/// Four values of an array as a register value, as [`m256`].
///
/// # Safety
/// The CPU must support AVX.
#[inline(always)]
unsafe fn m256_at(x: &[f64], k: usize) -> __m256d {
    // SAFETY: the caller guarantees AVX.
    unsafe { _mm256_set_pd(x[k + 3], x[k + 2], x[k + 1], x[k]) }
}

/// The register as a lane vector.
///
/// # Safety
/// The CPU must support AVX.
#[inline(always)]
unsafe fn lanes(x: __m256d) -> F64x4 {
    let mut o = F64x4::ZERO;
    // SAFETY: the caller guarantees AVX; `o` holds four `f64`.
    unsafe { _mm256_storeu_pd(o.0.as_mut_ptr(), x) };
    o
}

/// `N` lane vectors with AVX2+FMA, one kernel per vector and one "any lane far?" test for
/// all of them (the rare `true` recomputes the far lanes out of line, by value, so that
/// the values stay in registers on the common path).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[inline(always)]
pub(crate) unsafe fn lanes_x4<const N: usize>(x: [F64x4; N]) -> ([F64x4; N], [F64x4; N]) {
    // SAFETY: the caller guarantees AVX2 and FMA.
    unsafe {
        let mut s = [F64x4::ZERO; N];
        let mut c = [F64x4::ZERO; N];
        let mut far = _mm256_setzero_pd();
        for i in 0..N {
            let v = V4(m256(x[i]));
            far = _mm256_or_pd(far, v.far_mask());
            let (a, b) = kernel(v);
            (s[i], c[i]) = (lanes(a.0), lanes(b.0));
        }
        if _mm256_movemask_pd(far) != 0 {
            return fix_lanes(x, s, c);
        }
        (s, c)
    }
}

/// The lanes of `x` beyond [`REDUCE_LIMIT`] or not finite, by `libm::sincos`.
#[cold]
#[inline(never)]
fn fix_lanes<const N: usize>(
    x: [F64x4; N],
    mut s: [F64x4; N],
    mut c: [F64x4; N],
) -> ([F64x4; N], [F64x4; N]) {
    for i in 0..N {
        fix_far(&x[i].0, &mut s[i].0, &mut c[i].0);
    }
    (s, c)
}

/// Whether every lane of every vector is finite and |x| ≤ [`REDUCE_LIMIT`]: three
/// instructions per vector and one test.
///
/// # Safety
/// The CPU must support AVX2.
#[inline(always)]
pub(crate) unsafe fn reduced_x4<const N: usize>(x: &[F64x4; N]) -> bool {
    // SAFETY: the caller guarantees AVX2.
    unsafe {
        let mut far = _mm256_setzero_pd();
        for v in x {
            far = _mm256_or_pd(far, V4(m256(*v)).far_mask());
        }
        _mm256_testz_pd(far, far) == 1
    }
}

/// The kernel on four lanes without the far-lane fallback ([`crate::simd::Simd::sin_cos_x4_reduced`]).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[inline(always)]
pub(crate) unsafe fn x4_reduced(x: F64x4) -> (F64x4, F64x4) {
    // SAFETY: the caller guarantees AVX2 and FMA.
    unsafe {
        let (s, c) = kernel(V4(m256(x)));
        (lanes(s.0), lanes(c.0))
    }
}

/// Four lanes with AVX2+FMA, the far lanes by `libm` (what the slice path runs).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[inline(always)]
pub(crate) unsafe fn x4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    // SAFETY: the caller guarantees AVX2 and FMA.
    let ([s], [c]) = unsafe { lanes_x4([F64x4(x)]) };
    (s.0, c.0)
}

/// [`super::sin_cos_n`] with the FMA kernel on four-lane vectors, inlined into its caller
/// ([`crate::simd::Avx2Fma`], inside [`crate::simd::dispatch`]'s instance: a
/// `#[target_feature]` function was not inlined there, 240 ns instead of 34 for a ROAMeR
/// batch).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[inline(always)]
pub(crate) unsafe fn sin_cos_n_fma_inline<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    let mut far = false;
    // SAFETY (every block): the caller guarantees AVX2 and FMA.
    unsafe {
        for b in 0..N / 4 {
            let k = 4 * b;
            let v = V4(m256_at(&x, k));
            far |= v.any_far();
            let (sv, cv) = kernel(v);
            _mm256_storeu_pd(s[k..k + 4].as_mut_ptr(), sv.0);
            _mm256_storeu_pd(c[k..k + 4].as_mut_ptr(), cv.0);
        }
        let (k, rem) = (N / 4 * 4, N % 4);
        if rem != 0 {
            // The last lanes padded with zeros (fixed sizes after monomorphisation: a
            // variable-length tail copy measured 25 % slower for N = 6).
            let mut xb = [0.0; 4];
            xb[..rem].copy_from_slice(&x[k..]);
            let v = V4(m256_at(&xb, 0));
            far |= v.any_far();
            let (sv, cv) = kernel(v);
            let (mut sb, mut cb) = ([0.0; 4], [0.0; 4]);
            _mm256_storeu_pd(sb.as_mut_ptr(), sv.0);
            _mm256_storeu_pd(cb.as_mut_ptr(), cv.0);
            s[k..].copy_from_slice(&sb[..rem]);
            c[k..].copy_from_slice(&cb[..rem]);
        }
    }
    if far {
        return fix_n(x, s, c);
    }
    (s, c)
}

/// The lanes of `x` beyond [`REDUCE_LIMIT`] or not finite, by `libm::sincos`: by value,
/// so that the arrays stay in registers on the common path.
#[cold]
#[inline(never)]
fn fix_n<const N: usize>(x: [f64; N], mut s: [f64; N], mut c: [f64; N]) -> ([f64; N], [f64; N]) {
    fix_far(&x, &mut s, &mut c);
    (s, c)
}

/// The same with eight-lane vectors (AVX-512F): blocks of eight, the rest in one padded
/// vector of eight (more than four left) or four. Bit-identical to
/// [`sin_cos_n_fma_inline`].
///
/// # Safety
/// The CPU must support AVX2, FMA and AVX-512F.
#[inline(always)]
pub(crate) unsafe fn sin_cos_n_avx512_inline<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    let mut far = false;
    // SAFETY (every block): the caller guarantees AVX2, FMA and AVX-512F.
    unsafe {
        for b in 0..N / 8 {
            let k = 8 * b;
            let v = V8(_mm512_loadu_pd(x[k..k + 8].as_ptr()));
            far |= v.any_far();
            let (sv, cv) = kernel(v);
            _mm512_storeu_pd(s[k..k + 8].as_mut_ptr(), sv.0);
            _mm512_storeu_pd(c[k..k + 8].as_mut_ptr(), cv.0);
        }
        let (k, rem) = (N / 8 * 8, N % 8);
        if rem > 4 {
            let mut xb = [0.0; 8];
            xb[..rem].copy_from_slice(&x[k..]);
            let v = V8(_mm512_loadu_pd(xb.as_ptr()));
            far |= v.any_far();
            let (sv, cv) = kernel(v);
            let (mut sb, mut cb) = ([0.0; 8], [0.0; 8]);
            _mm512_storeu_pd(sb.as_mut_ptr(), sv.0);
            _mm512_storeu_pd(cb.as_mut_ptr(), cv.0);
            s[k..].copy_from_slice(&sb[..rem]);
            c[k..].copy_from_slice(&cb[..rem]);
        } else if rem != 0 {
            let mut xb = [0.0; 4];
            xb[..rem].copy_from_slice(&x[k..]);
            let v = V4(_mm256_loadu_pd(xb.as_ptr()));
            far |= v.any_far();
            let (sv, cv) = kernel(v);
            let (mut sb, mut cb) = ([0.0; 4], [0.0; 4]);
            _mm256_storeu_pd(sb.as_mut_ptr(), sv.0);
            _mm256_storeu_pd(cb.as_mut_ptr(), cv.0);
            s[k..].copy_from_slice(&sb[..rem]);
            c[k..].copy_from_slice(&cb[..rem]);
        }
    }
    if far {
        return fix_n(x, s, c);
    }
    (s, c)
}

/// [`super::sin_cos_n`] with the FMA kernel, out of line.
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
pub(crate) fn sin_cos_n_fma<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    // SAFETY: this function is compiled for AVX2 and FMA, and only called where the CPU
    // has them.
    unsafe { sin_cos_n_fma_inline(x) }
}

/// [`super::sin_cos_slice`] with the FMA kernel.
#[target_feature(enable = "avx2,fma")]
pub(crate) fn slice_fma(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let n = x.len().min(s.len()).min(c.len());
    let (x, s, c) = (&x[..n], &mut s[..n], &mut c[..n]);
    let mut xs = x.chunks_exact(4);
    let mut ss = s.chunks_exact_mut(4);
    let mut cs = c.chunks_exact_mut(4);
    for ((x, s), c) in (&mut xs).zip(&mut ss).zip(&mut cs) {
        // SAFETY: this function is compiled for AVX2 and FMA.
        let (a, b) = unsafe { x4([x[0], x[1], x[2], x[3]]) };
        s.copy_from_slice(&a);
        c.copy_from_slice(&b);
    }
    let (x, s, c) = (xs.remainder(), ss.into_remainder(), cs.into_remainder());
    if !x.is_empty() {
        let mut buf = [0.0; 4];
        buf[..x.len()].copy_from_slice(x);
        // SAFETY: as above.
        let (a, b) = unsafe { x4(buf) };
        s.copy_from_slice(&a[..x.len()]);
        c.copy_from_slice(&b[..x.len()]);
    }
}
