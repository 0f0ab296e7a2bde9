//! `awr_core::sin_cos_n` against a 320-bit fixed-point reference (num-bigint: π by Machin's
//! formula, exact reduction by `kπ/2`, Taylor series), in ulps of the exact value: over
//! ±10⁶ rad (uniform and log-uniform magnitudes), at the doubles nearest to `kπ/2` and their
//! neighbours, and on the libm fallback. Every kernel: the dispatched one (`sin_cos_n`: with
//! fused multiply-adds where the CPU has AVX2 and FMA), the baseline one
//! (`sin_cos_n_portable`, what every other CPU runs) and, where the CPU has it, the AVX-512
//! instance (`simd::Avx512`). The bound asserted is 2 ulp (issue 17); the largest
//! error measured is printed (`cargo test -p awr-core -- --nocapture`) and stated in
//! `crates/awr-core/src/sincos.rs`. `exhaustive_multiples_of_pi_over_2` checks the nearest
//! double to every `kπ/2` below 2²⁰ (667 544 angles, a few seconds).

use awr_core::simd::{Simd, dispatch_with};
use awr_core::{REDUCE_LIMIT, sin_cos_n, sin_cos_n_portable};
use num_bigint::{BigInt, Sign};

/// Fractional bits of the fixed-point reference.
const FRAC: u64 = 320;

fn one() -> BigInt {
    BigInt::from(1) << FRAC
}

/// `atan(1/m)` in fixed point (with 32 guard bits, removed by the caller).
fn atan_inv(m: u32, frac: u64) -> BigInt {
    let m2 = BigInt::from(m) * m;
    let mut term = (BigInt::from(1) << frac) / m;
    let mut sum = term.clone();
    let mut k = 1u32;
    loop {
        term /= &m2;
        if term.sign() == Sign::NoSign {
            break sum;
        }
        let t = &term / (2 * k + 1);
        if k % 2 == 1 {
            sum -= t;
        } else {
            sum += t;
        }
        k += 1;
    }
}

/// π/2 in fixed point: π/4 = 4 atan(1/5) − atan(1/239).
fn half_pi() -> BigInt {
    let f = FRAC + 32;
    let pi4 = atan_inv(5, f) * 4 - atan_inv(239, f);
    (pi4 * 2) >> 32
}

/// `x` exactly in fixed point (panics if it has bits below 2^-FRAC).
fn fixed(x: f64) -> BigInt {
    if x == 0.0 {
        return BigInt::from(0);
    }
    let b = x.to_bits();
    let exp = ((b >> 52) & 0x7ff) as i64;
    let (m, e) = if exp == 0 {
        (b & ((1 << 52) - 1), -1074)
    } else {
        ((b & ((1 << 52) - 1)) | (1 << 52), exp - 1075)
    };
    let shift = e + FRAC as i64;
    assert!(
        shift >= 0 || m.trailing_zeros() as i64 >= -shift,
        "{x:e} too small"
    );
    let v = if shift >= 0 {
        BigInt::from(m) << shift as u64
    } else {
        BigInt::from(m >> (-shift) as u64)
    };
    if x < 0.0 { -v } else { v }
}

/// A non-negative big integer as f64 (truncated to 64 bits first: plenty for an error).
fn to_f64(v: &BigInt) -> f64 {
    let bits = v.bits();
    if bits <= 64 {
        v.to_u64_digits().1.first().copied().unwrap_or(0) as f64
    } else {
        let top = v >> (bits - 64);
        top.to_u64_digits().1[0] as f64 * 2f64.powi((bits - 64) as i32)
    }
}

struct Reference {
    half_pi: BigInt,
}

impl Reference {
    fn new() -> Self {
        Reference { half_pi: half_pi() }
    }
    /// Exact `(sin x, cos x)` in fixed point (error ≈ 2^-300).
    fn sin_cos(&self, x: f64) -> (BigInt, BigInt) {
        let neg = x < 0.0;
        let xf = fixed(x.abs());
        // k = round(x / (π/2)), r = x − k·π/2 ∈ [−π/4, π/4].
        let k: BigInt = (&xf * 2 + &self.half_pi) / (&self.half_pi * 2);
        let r = &xf - &k * &self.half_pi;
        let r2 = (&r * &r) >> FRAC;
        let (mut s, mut c) = (r.clone(), one());
        let (mut ts, mut tc) = (r.clone(), one());
        let mut i = 1u64;
        loop {
            // ts: r^(2i+1)/(2i+1)!, tc: r^(2i)/(2i)!, alternating.
            ts = -((&ts * &r2) >> FRAC) / ((2 * i) * (2 * i + 1));
            tc = -((&tc * &r2) >> FRAC) / ((2 * i - 1) * (2 * i));
            if ts.sign() == Sign::NoSign && tc.sign() == Sign::NoSign {
                break;
            }
            s += &ts;
            c += &tc;
            i += 1;
        }
        let q = (k % 4u32).to_u32_digits().1.first().copied().unwrap_or(0);
        let (s, c) = match q {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        };
        if neg { (-s, c) } else { (s, c) }
    }
}

/// |approx − exact| in ulps of the exact value.
fn ulps(approx: f64, exact: &BigInt) -> f64 {
    let diff = fixed(approx) - exact;
    let diff = if diff.sign() == Sign::Minus {
        -diff
    } else {
        diff
    };
    let bits = exact.bits() as i64;
    assert!(bits > 53, "result below the reference's resolution");
    to_f64(&diff) / 2f64.powi((bits - 53) as i32)
}

type Kernel = fn([f64; 4]) -> ([f64; 4], [f64; 4]);

/// The kernels under test, by name: every instruction set this machine has, and the
/// baseline (a machine without AVX-512 or AVX2 tests what it has and says what it skipped).
fn kernels() -> Vec<(&'static str, Kernel)> {
    // `sin_cos_n` runs the AVX2+FMA kernel where the CPU has it (else the baseline one);
    // AVX-512 runs the same operations on 512-bit vectors (bit-identical to AVX2+FMA, a
    // unit test checks that too) and is measured here on its own.
    let mut k: Vec<(&'static str, Kernel)> = vec![
        ("sin_cos_n (dispatched)", sin_cos_n::<4>),
        ("sin_cos_n_portable", sin_cos_n_portable::<4>),
    ];
    #[cfg(target_arch = "x86_64")]
    {
        use awr_core::simd::{Avx2Fma, Avx512};
        if Avx2Fma::detect().is_none() {
            println!("no AVX2+FMA on this machine: its kernel not tested");
        }
        if Avx512::detect().is_some() {
            k.push(("Avx512 token (8 lanes)", |x| {
                // Eight lanes: the four angles twice, so the 512-bit block is used.
                let (s, c) = dispatch_with(
                    Avx512::detect().expect("detected"),
                    Eight([x[0], x[1], x[2], x[3], x[3], x[2], x[1], x[0]]),
                );
                ([s[0], s[1], s[2], s[3]], [c[0], c[1], c[2], c[3]])
            }));
        } else {
            println!("no AVX-512 on this machine: its kernel not tested");
        }
    }
    k
}

/// Eight angles through one instance.
struct Eight([f64; 8]);
impl awr_core::simd::Kernel for Eight {
    type Output = ([f64; 8], [f64; 8]);
    fn run<S: Simd>(self, simd: S) -> Self::Output {
        simd.sin_cos_n(self.0)
    }
}

struct Worst {
    kernel: Kernel,
    ulp: f64,
    at: f64,
    n: usize,
}

impl Worst {
    fn new(kernel: Kernel) -> Self {
        Worst {
            kernel,
            ulp: 0.0,
            at: 0.0,
            n: 0,
        }
    }
    /// Check four angles at once through the vector kernel.
    fn check4(&mut self, r: &Reference, x: [f64; 4]) {
        let (s, c) = (self.kernel)(x);
        for i in 0..4 {
            let (es, ec) = r.sin_cos(x[i]);
            for (a, e) in [(s[i], &es), (c[i], &ec)] {
                let u = ulps(a, e);
                if u > self.ulp {
                    self.ulp = u;
                    self.at = x[i];
                }
            }
            self.n += 1;
        }
    }
    fn check(&mut self, r: &Reference, xs: &[f64]) {
        for ch in xs.chunks(4) {
            let mut x = [1.0; 4];
            x[..ch.len()].copy_from_slice(ch);
            self.check4(r, x);
        }
    }
}

/// The seeded generator of the tests (fastrand's wyrand: the same values on every run).
struct Rng(fastrand::Rng);
impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(fastrand::Rng::with_seed(seed))
    }
    /// Uniform in [0, 1).
    fn next(&mut self) -> f64 {
        self.0.f64()
    }
}

/// The double nearest to `k·π/2` (by comparing neighbours in the reference).
fn nearest_multiple(r: &Reference, k: u64) -> f64 {
    let exact = &r.half_pi * k;
    let d0 = k as f64 * core::f64::consts::FRAC_PI_2;
    (-3i64..=3)
        .map(|o| f64::from_bits((d0.to_bits() as i64 + o) as u64))
        .min_by_key(|d| {
            let e = fixed(*d) - &exact;
            if e.sign() == Sign::Minus { -e } else { e }
        })
        .expect("candidates")
}

const BOUND: f64 = 2.0;

#[test]
fn within_2_ulp_over_pm_1e6() {
    let r = Reference::new();
    let mut rng = Rng::new(0x2545_f491_4f6c_dd1d);
    let uniform: Vec<f64> = (0..20_000)
        .map(|_| (rng.next() * 2.0 - 1.0) * 1e6)
        .collect();
    // Log-uniform magnitudes 1e-8 … 1e6, both signs.
    let log: Vec<f64> = (0..20_000)
        .map(|_| {
            let m = 10f64.powf(rng.next() * 14.0 - 8.0);
            if rng.next() < 0.5 { -m } else { m }
        })
        .collect();
    // Joint-angle range.
    let small: Vec<f64> = (0..10_000)
        .map(|_| (rng.next() * 2.0 - 1.0) * 7.0)
        .collect();
    for (name, k) in kernels() {
        let mut w = Worst::new(k);
        w.check(&r, &uniform);
        w.check(&r, &log);
        w.check(&r, &small);
        println!(
            "{name}: max error {:.3} ulp at x = {:e} over {} angles",
            w.ulp, w.at, w.n
        );
        assert!(w.ulp <= BOUND, "{name}: {} ulp at {:e}", w.ulp, w.at);
    }
}

#[test]
fn within_2_ulp_near_multiples_of_pi_over_2() {
    let r = Reference::new();
    let mut rng = Rng::new(0x9e37_79b9_7f4a_7c15);
    let kmax = (REDUCE_LIMIT / core::f64::consts::FRAC_PI_2) as u64;
    let mut ks: Vec<u64> = (1..=2000).collect();
    ks.extend((0..3000).map(|_| 1 + (rng.next() * kmax as f64) as u64));
    let mut xs = Vec::new();
    for k in ks {
        let d = nearest_multiple(&r, k);
        for o in -2i64..=2 {
            let x = f64::from_bits((d.to_bits() as i64 + o) as u64);
            xs.push(x);
            xs.push(-x);
        }
    }
    for (name, k) in kernels() {
        let mut w = Worst::new(k);
        w.check(&r, &xs);
        println!(
            "{name} near kπ/2: max error {:.3} ulp at x = {:e} over {} angles",
            w.ulp, w.at, w.n
        );
        assert!(w.ulp <= BOUND, "{name}: {} ulp at {:e}", w.ulp, w.at);
    }
}

#[test]
fn exhaustive_multiples_of_pi_over_2() {
    let r = Reference::new();
    let kmax = (REDUCE_LIMIT / core::f64::consts::FRAC_PI_2) as u64;
    let xs: Vec<f64> = (1..=kmax).map(|k| nearest_multiple(&r, k)).collect();
    for (name, k) in kernels() {
        let mut w = Worst::new(k);
        w.check(&r, &xs);
        println!(
            "{name} at every nearest kπ/2 < 2^20: max error {:.3} ulp at x = {:e} over {} angles",
            w.ulp, w.at, w.n
        );
        assert!(w.ulp <= BOUND, "{name}");
    }
}

#[test]
fn reference_agrees_with_libm() {
    // The reference itself, checked against musl's sincos (documented ≤ 1 ulp).
    let r = Reference::new();
    let mut rng = Rng::new(77);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        let x = (rng.next() * 2.0 - 1.0) * 1e6;
        let (s, c) = libm::sincos(x);
        let (es, ec) = r.sin_cos(x);
        worst = worst.max(ulps(s, &es)).max(ulps(c, &ec));
    }
    println!("libm::sincos against the reference: max error {worst:.3} ulp");
    assert!(worst < 1.0, "{worst}");
}

#[test]
fn fallback_beyond_the_limit_is_libm() {
    let xs = [
        REDUCE_LIMIT,
        -REDUCE_LIMIT,
        REDUCE_LIMIT * 1.000_001,
        -3e7,
        1e22,
        f64::MAX,
        f64::NAN,
        f64::NEG_INFINITY,
    ];
    let (s, c) = sin_cos_n(xs);
    assert_eq!(sin_cos_n_portable(xs).0[2..6], s[2..6]);
    for i in 2..6 {
        assert_eq!((s[i], c[i]), libm::sincos(xs[i]), "{:e}", xs[i]);
    }
    // At the limit itself the vector path is used, and is accurate.
    let r = Reference::new();
    let (es, ec) = r.sin_cos(REDUCE_LIMIT);
    assert!(ulps(s[0], &es) <= BOUND && ulps(c[0], &ec) <= BOUND);
    assert!(s[6].is_nan() && c[6].is_nan() && s[7].is_nan() && c[7].is_nan());
}

#[test]
fn tiny_angles() {
    // Below the reference's range of exact inputs: sin x = x and cos x = 1 to double
    // precision for |x| < 2^-27.
    let xs = [1e-300, -1e-200, 5e-324, 2e-9];
    for (name, k) in kernels() {
        let (s, c) = k(xs);
        for i in 0..4 {
            assert_eq!(s[i], xs[i], "{name}");
            assert_eq!(c[i], 1.0, "{name}");
        }
    }
}
