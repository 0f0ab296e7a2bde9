//! Run-time choice of an instruction set for a whole computation, safely: the SIMD path of
//! generated modules (`--sincos simd`) runs each public function's body once per
//! instruction set, picked when it is called.
//!
//! - [`Simd`]: a token proving which instruction set is usable, with the kernels compiled
//!   for it ([`Simd::sin_cos_n`], [`Simd::sin_cos_x4`], and for lane functions
//!   [`Simd::reduced_x4`] + [`Simd::sin_cos_x4_reduced`]: one range test for all angles,
//!   then the kernels without a branch between them). [`Portable`] is always available;
//!   [`Avx2Fma`] only from [`Avx2Fma::detect`] (x86_64 with AVX2 and FMA, checked by CPUID
//!   and XCR0 once, by the `cpufeatures` crate); [`Avx512`] from [`Avx512::detect`] (AVX-512 F/DQ/VL besides: the same
//!   kernel on 512-bit vectors, the same bits).
//! - [`Kernel`] and [`dispatch`]: a computation generic over the token, run with the best
//!   one — [`Avx2Fma`] where the CPU has it (not [`Avx512`]: measured slower on this
//!   project's machine, BENCHMARKS.md), else [`Portable`]; [`dispatch_with`] runs a given
//!   token's instance. The AVX2+FMA instance is a `#[target_feature(enable = "avx2,fma")]`
//!   function that calls [`Kernel::run`]: LLVM inlines the kernel into it, so the *whole*
//!   body — the vector `sin`/`cos`, the arithmetic, the stores — is compiled with 256-bit
//!   registers, and the detection is one relaxed atomic load per call.
//! - [`F64x4`]: four `f64` lanes with the arithmetic operators (lane by lane; LLVM turns
//!   them into one AVX2 or two SSE2 instructions), for the batched functions that run one
//!   configuration per lane (`constraints_batch`, the lane steps), the lane versions of
//!   [`sqrt`] (SSE2 `sqrtpd` on x86_64) and [`sin`], [`cos`], [`sin_cos`] (scalar libm per
//!   lane: generated code only needs them for angles that are not inputs, which the vector
//!   kernel covers), and [`Mask4`], a truth value per lane.
//!
//! The only `unsafe` is in this module and in [`crate::sincos`]: calling the
//! `#[target_feature]` instances, sound because an [`Avx2Fma`] or [`Avx512`] value exists
//! only after the detection succeeded (their field is private), the kernels' intrinsics,
//! and [`sqrt`]'s SSE2 intrinsics, compiled only where the build enables SSE2. Generated
//! code has none. The workspace lints deny `unsafe_code`; this module and
//! [`crate::sincos`] allow it.

use core::ops::{
    Add, AddAssign, BitOr, BitOrAssign, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

/// An instruction set known to be usable, and the kernels compiled for it. Sealed: the
/// implementations are [`Portable`], [`Avx2Fma`] and [`Avx512`].
pub trait Simd: Copy + sealed::Sealed {
    /// Run `k` inside this token's instance: a function compiled for its instruction set
    /// (what [`dispatch`] calls for the best token; [`dispatch_with`] for a given one).
    fn run_instance<K: Kernel>(self, k: K) -> K::Output;

    /// `(sin x, cos x)` of `N` angles (see [`crate::sin_cos_n`] for the accuracy).
    fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]);

    /// `(sin, cos)` of one lane vector: one block of the kernel, no arrays around it (what
    /// the generated lane functions call once per angle, so that LLVM keeps the values in
    /// registers and shares the kernel's constants between the calls).
    #[inline(always)]
    fn sin_cos_x4(self, x: F64x4) -> (F64x4, F64x4) {
        let (s, c) = self.sin_cos_n(x.0);
        (F64x4(s), F64x4(c))
    }

    /// Whether every lane of `x` is finite and within the vector kernel's exact range
    /// (|x| ≤ [`crate::REDUCE_LIMIT`]): one test for all the angles of a lane function,
    /// which then calls [`Simd::sin_cos_x4_reduced`] for each (the generated lane
    /// functions; otherwise they take their out-of-line path through `libm`).
    #[inline(always)]
    fn reduced_x4<const N: usize>(self, x: &[F64x4; N]) -> bool {
        let mut ok = true;
        for v in x {
            for e in v.0 {
                ok &= e.abs() <= crate::REDUCE_LIMIT;
            }
        }
        ok
    }

    /// [`Simd::sin_cos_x4`] without the `libm` fallback: exact (within the kernel's bound)
    /// where |x| ≤ [`crate::REDUCE_LIMIT`], unspecified (but no undefined behaviour) for
    /// lanes beyond or not finite — callers test [`Simd::reduced_x4`] first. Lets a lane
    /// function run all its angles' kernels without a branch between them.
    #[inline(always)]
    fn sin_cos_x4_reduced(self, x: F64x4) -> (F64x4, F64x4) {
        self.sin_cos_x4(x)
    }

    /// `(sin, cos)` of `N` lane vectors: [`Simd::sin_cos_n`] of their `4·N` values.
    #[inline(always)]
    fn sin_cos_lanes<const N: usize>(self, x: [F64x4; N]) -> ([F64x4; N], [F64x4; N]) {
        // `[F64x4; N]` is `[f64; 4N]` in memory, but `4 * N` is not a const expression on
        // stable Rust: run the kernel per vector (each call is one block of four lanes,
        // and the calls are independent, so they overlap).
        let mut s = [F64x4::ZERO; N];
        let mut c = [F64x4::ZERO; N];
        for k in 0..N {
            let (a, b) = self.sin_cos_n(x[k].0);
            s[k] = F64x4(a);
            c[k] = F64x4(b);
        }
        (s, c)
    }
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::Portable {}
    #[cfg(target_arch = "x86_64")]
    impl Sealed for super::Avx2Fma {}
    #[cfg(target_arch = "x86_64")]
    impl Sealed for super::Avx512 {}
}

/// The baseline instruction set of the build target (SSE2 on x86_64): the branch-free
/// kernel without fused multiply-adds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Portable;

impl Simd for Portable {
    #[inline(always)]
    fn run_instance<K: Kernel>(self, k: K) -> K::Output {
        run_portable(k)
    }

    #[inline(always)]
    fn sin_cos_x4_reduced(self, x: F64x4) -> (F64x4, F64x4) {
        let (s, c) = crate::sincos::block(x.0);
        (F64x4(s), F64x4(c))
    }

    #[inline(always)]
    fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        crate::sincos::portable(x)
    }
}

/// AVX2 and FMA are usable (x86_64): the kernel with fused multiply-adds on 256-bit
/// vectors. Only [`Avx2Fma::detect`] makes one.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Avx2Fma(());

#[cfg(target_arch = "x86_64")]
impl Avx2Fma {
    /// The token when the CPU and the OS support AVX2 and FMA (detected once, then one
    /// relaxed atomic load; a constant when the build target has both).
    #[inline(always)]
    #[must_use]
    pub fn detect() -> Option<Self> {
        crate::sincos::x86::has_avx2_fma().then_some(Avx2Fma(()))
    }
}

#[cfg(target_arch = "x86_64")]
impl Simd for Avx2Fma {
    #[inline(always)]
    fn run_instance<K: Kernel>(self, k: K) -> K::Output {
        // SAFETY: `run_avx2_fma` needs AVX2 and FMA, which the token's existence proves.
        unsafe { run_avx2_fma(self, k) }
    }

    #[inline(always)]
    fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        // SAFETY: an `Avx2Fma` exists only when `detect` found AVX2 and FMA.
        unsafe { crate::sincos::x86::sin_cos_n_fma_inline(x) }
    }

    #[inline(always)]
    fn sin_cos_x4(self, x: F64x4) -> (F64x4, F64x4) {
        // SAFETY: as above.
        let ([s], [c]) = unsafe { crate::sincos::x86::lanes_x4([x]) };
        (s, c)
    }

    #[inline(always)]
    fn reduced_x4<const N: usize>(self, x: &[F64x4; N]) -> bool {
        // SAFETY: as above.
        unsafe { crate::sincos::x86::reduced_x4(x) }
    }

    #[inline(always)]
    fn sin_cos_x4_reduced(self, x: F64x4) -> (F64x4, F64x4) {
        // SAFETY: as above.
        unsafe { crate::sincos::x86::x4_reduced(x) }
    }
}

/// AVX-512 (F, DQ, VL) besides AVX2 and FMA are usable (x86_64): the same fused
/// multiply-add kernel as [`Avx2Fma`] — the same bits — on 512-bit vectors where there are
/// eight lanes to fill ([`Simd::sin_cos_n`] of more than four angles), and the whole dispatched body compiled with AVX-512 (32 vector
/// registers, constants broadcast from memory inside the arithmetic instructions). Only
/// [`Avx512::detect`] makes one.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Avx512(());

#[cfg(target_arch = "x86_64")]
impl Avx512 {
    /// The token when the CPU and the OS support AVX2, FMA and AVX-512 F, DQ and VL
    /// (CPUID and XCR0, detected once, then one relaxed atomic load).
    #[inline(always)]
    #[must_use]
    pub fn detect() -> Option<Self> {
        crate::sincos::x86::has_avx512().then_some(Avx512(()))
    }
}

#[cfg(target_arch = "x86_64")]
impl Simd for Avx512 {
    #[inline(always)]
    fn run_instance<K: Kernel>(self, k: K) -> K::Output {
        // SAFETY: `run_avx512` needs AVX2, FMA and AVX-512 F/DQ/VL, which the token's
        // existence proves.
        unsafe { run_avx512(self, k) }
    }

    #[inline(always)]
    fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        // SAFETY: an `Avx512` exists only when `detect` found AVX2, FMA and AVX-512.
        unsafe { crate::sincos::x86::sin_cos_n_avx512_inline(x) }
    }

    // One lane vector: the AVX2+FMA kernels (the same bits); `Avx512` proves AVX2 and FMA.
    #[inline(always)]
    fn sin_cos_x4(self, x: F64x4) -> (F64x4, F64x4) {
        self.avx2().sin_cos_x4(x)
    }

    #[inline(always)]
    fn reduced_x4<const N: usize>(self, x: &[F64x4; N]) -> bool {
        self.avx2().reduced_x4(x)
    }

    #[inline(always)]
    fn sin_cos_x4_reduced(self, x: F64x4) -> (F64x4, F64x4) {
        self.avx2().sin_cos_x4_reduced(x)
    }
}

#[cfg(target_arch = "x86_64")]
impl Avx512 {
    /// The AVX2+FMA token: [`Avx512::detect`] checked AVX2 and FMA too.
    #[inline(always)]
    fn avx2(self) -> Avx2Fma {
        Avx2Fma(())
    }
}

/// A computation to run with the best [`Simd`] token ([`dispatch`]). Implementations
/// should mark `run` `#[inline(always)]` so the body is compiled inside each instance.
pub trait Kernel {
    /// What the computation returns.
    type Output;
    /// Run with `simd`.
    fn run<S: Simd>(self, simd: S) -> Self::Output;
}

/// Run `k` with [`Avx2Fma`] when the CPU has it, else with [`Portable`]. Each instance is
/// a function of its own (the caller stays small); the choice costs one atomic load.
///
/// [`Avx512`] is not chosen, even where the CPU has it: on the machine of BENCHMARKS.md
/// its instance of the generated functions runs fewer instructions but takes longer
/// (ROAMeR batch 17.7–18.1 against 15.0–15.3 ns per configuration, one evaluation 27.5
/// against 23.5 ns). Callers who measure otherwise on theirs use [`dispatch_with`].
#[inline(always)]
pub fn dispatch<K: Kernel>(k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = Avx2Fma::detect() {
        return t.run_instance(k);
    }
    run_portable(k)
}

/// Run `k` with the given token's instance (what [`dispatch`] does with the best one):
/// for tests and benchmarks that compare the instruction sets.
#[inline(always)]
pub fn dispatch_with<K: Kernel, S: Simd>(simd: S, k: K) -> K::Output {
    simd.run_instance(k)
}

#[inline(never)]
fn run_portable<K: Kernel>(k: K) -> K::Output {
    k.run(Portable)
}

/// `k` compiled for AVX2 and FMA: `K::run` and the kernels it calls inline into this
/// function and inherit its target features.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
fn run_avx2_fma<K: Kernel>(t: Avx2Fma, k: K) -> K::Output {
    k.run(t)
}

/// `k` compiled for AVX2, FMA and AVX-512 F/DQ/VL, as [`run_avx2_fma`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512dq,avx512vl")]
#[inline(never)]
fn run_avx512<K: Kernel>(t: Avx512, k: K) -> K::Output {
    k.run(t)
}

/// Four `f64` lanes (one configuration per lane in the batched functions). The operators
/// work lane by lane, with `f64` on either side too; no fused multiply-add, so every lane
/// computes exactly what the scalar code computes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; 4]);

impl F64x4 {
    /// All lanes zero.
    pub const ZERO: F64x4 = F64x4([0.0; 4]);

    /// `v` in every lane.
    #[inline(always)]
    #[must_use]
    pub const fn splat(v: f64) -> Self {
        F64x4([v; 4])
    }

    /// Lane by lane `f`.
    #[inline(always)]
    #[must_use]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F64x4([f(self.0[0]), f(self.0[1]), f(self.0[2]), f(self.0[3])])
    }
}

impl From<f64> for F64x4 {
    #[inline(always)]
    fn from(v: f64) -> Self {
        F64x4::splat(v)
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, b: F64x4) -> F64x4 {
                let a = self.0;
                let b = b.0;
                F64x4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
        impl $tr<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, b: f64) -> F64x4 {
                self $op F64x4::splat(b)
            }
        }
        impl $tr<F64x4> for f64 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, b: F64x4) -> F64x4 {
                F64x4::splat(self) $op b
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

macro_rules! lane_assign {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F64x4 {
            #[inline(always)]
            fn $f(&mut self, b: F64x4) {
                *self = *self $op b;
            }
        }
    };
}

lane_assign!(AddAssign, add_assign, +);
lane_assign!(SubAssign, sub_assign, -);
lane_assign!(MulAssign, mul_assign, *);
lane_assign!(DivAssign, div_assign, /);

impl num_traits::Zero for F64x4 {
    #[inline(always)]
    fn zero() -> Self {
        F64x4::ZERO
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.0.iter().all(|x| *x == 0.0)
    }
}

impl num_traits::One for F64x4 {
    #[inline(always)]
    fn one() -> Self {
        F64x4::splat(1.0)
    }
}

/// A truth value per lane of an [`F64x4`] (the lane kernels' "damping was active" flags).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Mask4(pub [bool; 4]);

impl BitOr for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitor(self, b: Mask4) -> Mask4 {
        let (a, b) = (self.0, b.0);
        Mask4([a[0] | b[0], a[1] | b[1], a[2] | b[2], a[3] | b[3]])
    }
}

impl Not for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn not(self) -> Mask4 {
        let a = self.0;
        Mask4([!a[0], !a[1], !a[2], !a[3]])
    }
}

impl BitOrAssign for Mask4 {
    #[inline(always)]
    fn bitor_assign(&mut self, b: Mask4) {
        *self = *self | b;
    }
}

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4([-self.0[0], -self.0[1], -self.0[2], -self.0[3]])
    }
}

/// `√x` lane by lane (correctly rounded).
#[inline(always)]
#[must_use]
pub fn sqrt(x: F64x4) -> F64x4 {
    // x86_64: two SSE2 `sqrtpd`, which LLVM keeps in registers (one `vsqrtpd` in an AVX
    // instance); `libm::sqrt` per lane wrote each lane to the stack and reloaded the
    // vector, a store-forwarding stall per call (the rocker-bogie's lane step spent most of
    // its time there).
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_set_pd, _mm_sqrt_pd, _mm_unpackhi_pd};
        let v = x.0;
        // SAFETY: SSE2 is enabled for this build (the `cfg` above; it is part of every
        // x86_64 target's baseline), which is all these intrinsics require.
        unsafe {
            let lo = _mm_sqrt_pd(_mm_set_pd(v[1], v[0]));
            let hi = _mm_sqrt_pd(_mm_set_pd(v[3], v[2]));
            F64x4([
                _mm_cvtsd_f64(lo),
                _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
                _mm_cvtsd_f64(hi),
                _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
            ])
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    {
        x.map(libm::sqrt)
    }
}

/// `sin x` lane by lane (libm).
#[inline(always)]
#[must_use]
pub fn sin(x: F64x4) -> F64x4 {
    x.map(libm::sin)
}

/// `cos x` lane by lane (libm).
#[inline(always)]
#[must_use]
pub fn cos(x: F64x4) -> F64x4 {
    x.map(libm::cos)
}

/// `(sin x, cos x)` lane by lane (libm's `sincos`, as the scalar path).
#[inline(always)]
#[must_use]
pub fn sin_cos(x: F64x4) -> (F64x4, F64x4) {
    let mut s = [0.0; 4];
    let mut c = [0.0; 4];
    for i in 0..4 {
        (s[i], c[i]) = libm::sincos(x.0[i]);
    }
    (F64x4(s), F64x4(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_ops_are_the_scalar_ops() {
        let a = F64x4([1.5, -2.0, 3.25, 0.1]);
        let b = F64x4([0.3, 4.0, -1.0, 7.0]);
        for (v, f) in [
            (a + b, (|x: f64, y: f64| x + y) as fn(f64, f64) -> f64),
            (a - b, |x, y| x - y),
            (a * b, |x, y| x * y),
            (a / b, |x, y| x / y),
        ] {
            for i in 0..4 {
                assert_eq!(v.0[i], f(a.0[i], b.0[i]));
            }
        }
        assert_eq!((2.0 * a).0[1], -4.0);
        assert_eq!((a - 1.0).0[0], 0.5);
        assert_eq!((-a).0[2], -3.25);
        assert_eq!(sqrt(F64x4::splat(4.0)), F64x4::splat(2.0));
        // Each lane its own correctly rounded root, special values included.
        for v in [
            [2.0, 3.0, 1e-300, 7.5],
            [-0.0, -1.0, f64::NAN, f64::INFINITY],
            [0.0, f64::MIN_POSITIVE, 1e300, 0.1],
        ] {
            for (r, x) in sqrt(F64x4(v)).0.iter().zip(v) {
                assert_eq!(r.to_bits(), libm::sqrt(x).to_bits(), "{x}");
            }
        }
    }

    struct Probe([f64; 5]);
    impl Kernel for Probe {
        type Output = ([f64; 5], [f64; 5]);
        #[inline(always)]
        fn run<S: Simd>(self, simd: S) -> Self::Output {
            simd.sin_cos_n(self.0)
        }
    }

    struct Eight([f64; 8]);
    impl Kernel for Eight {
        type Output = ([f64; 8], [f64; 8]);
        #[inline(always)]
        fn run<S: Simd>(self, simd: S) -> Self::Output {
            simd.sin_cos_n(self.0)
        }
    }

    /// Angles over ±2²⁰ rad from a fixed LCG, a far one now and then.
    fn angles(k: &mut u64) -> [f64; 8] {
        core::array::from_fn(|i| {
            *k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (*k >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            if i == 7 && (*k).is_multiple_of(13) {
                u * 1e9
            } else {
                u * 2.1e6
            }
        })
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx512_is_bit_identical_to_avx2_fma() {
        // Both widths run the same operations per lane: the same bits, far lanes included.
        let (Some(a2), Some(a5)) = (Avx2Fma::detect(), Avx512::detect()) else {
            return; // this machine lacks one of them: nothing to compare
        };
        let mut k = 3u64;
        for _ in 0..5000 {
            let x = angles(&mut k);
            let (s2, c2) = dispatch_with(a2, Eight(x));
            let (s5, c5) = dispatch_with(a5, Eight(x));
            for i in 0..8 {
                assert_eq!(s2[i].to_bits(), s5[i].to_bits(), "{}", x[i]);
                assert_eq!(c2[i].to_bits(), c5[i].to_bits(), "{}", x[i]);
            }
        }
    }

    #[test]
    fn reduced_lanes_match_the_checked_kernel() {
        // `sin_cos_x4_reduced` is `sin_cos_x4` wherever `reduced_x4` holds; the test
        // itself is false for a far, infinite or NaN lane.
        fn check<S: Simd>(simd: S) {
            let mut k = 11u64;
            for _ in 0..2000 {
                let x = angles(&mut k);
                let v = [
                    F64x4(x[..4].try_into().unwrap()),
                    F64x4(x[4..].try_into().unwrap()),
                ];
                let all = x.iter().all(|x| x.abs() <= crate::REDUCE_LIMIT);
                assert_eq!(simd.reduced_x4(&v), all);
                if all {
                    for v in v {
                        assert_eq!(simd.sin_cos_x4_reduced(v), simd.sin_cos_x4(v));
                    }
                }
            }
            for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY, -1.1e6] {
                assert!(!simd.reduced_x4(&[F64x4([0.0, 1.0, bad, 2.0])]), "{bad}");
            }
            assert!(simd.reduced_x4(&[F64x4::splat(crate::REDUCE_LIMIT), F64x4::splat(-0.0)]));
        }
        check(Portable);
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(t) = Avx2Fma::detect() {
                check(t);
            }
            if let Some(t) = Avx512::detect() {
                check(t);
            }
        }
    }

    #[test]
    fn dispatch_agrees_with_libm() {
        let x = [0.1, -2.0, 3.0, 1e5, -7.5];
        let (s, c) = dispatch(Probe(x));
        for i in 0..5 {
            let (es, ec) = libm::sincos(x[i]);
            assert!((s[i] - es).abs() <= 2.0 * f64::EPSILON * es.abs().max(1e-300));
            assert!((c[i] - ec).abs() <= 2.0 * f64::EPSILON * ec.abs().max(1e-300));
        }
        let (s, c) = Portable.sin_cos_lanes([F64x4(x[..4].try_into().unwrap())]);
        assert_eq!(s[0].0[3], crate::sincos::portable(x).0[3]);
        assert_eq!(c[0].0[0], crate::sincos::portable(x).1[0]);
    }
}
