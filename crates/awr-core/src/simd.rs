//! Run-time choice of an instruction set for a whole computation, safely: the SIMD path of
//! generated modules (`--sincos simd`) runs each public function's body once per
//! instruction set, picked when it is called.
//!
//! - [`Simd`]: a token proving which instruction set is usable, with the kernels compiled
//!   for it ([`Simd::sin_cos_n`]). [`Portable`] is always available; [`Avx2Fma`] only from
//!   [`Avx2Fma::detect`] (x86_64 with AVX2 and FMA, checked by CPUID and XCR0 once).
//! - [`Kernel`] and [`dispatch`]: a computation generic over the token, run with the best
//!   one. The AVX2+FMA instance is a `#[target_feature(enable = "avx2,fma")]` function
//!   that calls [`Kernel::run`]: LLVM inlines the kernel into it, so the *whole* body —
//!   the vector `sin`/`cos`, the arithmetic, the stores — is compiled with 256-bit
//!   registers, and the detection is one relaxed atomic load per call. Without it, a
//!   generated function called an out-of-line `sin_cos_n` whose arrays went through memory
//!   and whose arithmetic stayed 128-bit.
//! - [`F64x4`]: four `f64` lanes with the arithmetic operators (lane by lane; LLVM turns
//!   them into one AVX2 or two SSE2 instructions), for the batched functions that run one
//!   configuration per lane (`constraints_batch`), and the lane versions of [`sqrt`],
//!   [`sin`], [`cos`], [`sin_cos`] (scalar libm per lane: generated code only needs them
//!   for angles that are not inputs, which the vector kernel covers).
//!
//! The only `unsafe` is in this module and in [`crate::sincos`]: calling the
//! `#[target_feature]` instances, sound because an [`Avx2Fma`] value exists only after the
//! detection succeeded (its field is private), and the detection's `_xgetbv`, called only
//! when CPUID reports OSXSAVE. Generated code has none.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// An instruction set known to be usable, and the kernels compiled for it. Sealed: the
/// implementations are [`Portable`] and [`Avx2Fma`].
pub trait Simd: Copy + sealed::Sealed {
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
}

/// The baseline instruction set of the build target (SSE2 on x86_64): the branch-free
/// kernel without fused multiply-adds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Portable;

impl Simd for Portable {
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
    fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
        // SAFETY: an `Avx2Fma` exists only when `detect` found AVX2 and FMA.
        unsafe { crate::sincos::x86::sin_cos_n_fma_inline(x) }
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
#[inline(always)]
pub fn dispatch<K: Kernel>(k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = Avx2Fma::detect() {
        // SAFETY: `run_avx2_fma` needs AVX2 and FMA, which the token's existence proves.
        return unsafe { run_avx2_fma(t, k) };
    }
    run_portable(k)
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
    x.map(libm::sqrt)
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
    }

    struct Probe([f64; 5]);
    impl Kernel for Probe {
        type Output = ([f64; 5], [f64; 5]);
        #[inline(always)]
        fn run<S: Simd>(self, simd: S) -> Self::Output {
            simd.sin_cos_n(self.0)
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
