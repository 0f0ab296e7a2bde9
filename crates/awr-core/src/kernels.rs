//! The controllers' numerical kernels, shared by generated steps (static sizes) and the
//! generic controllers of awr-control (which add dynamic-size wrappers):
//!
//! - damped least squares for the small symmetric positive (semi-)definite systems
//!   `(A + λ²I) y = r` ([`damping`], [`solve_small`], [`solve_damped`]);
//! - the per-group algorithms of Scheme I and II over static blocks
//!   ([`scheme1_group`], [`scheme1_group_diagonal`], [`scheme2_group`]);
//! - inverse kinematics and steering over static blocks ([`least_squares_group`],
//!   [`steering_error`]);
//! - the joints' position limits ([`crosses_limits`], [`keep_within_limits`]: a rate that
//!   would carry a joint across a limit is reduced to the brake [`LIMIT_GAIN`] allows, and
//!   the other joints take over what it no longer does, through the redundancy);
//! - the end of every step ([`finish_step`]: non-finite rates → zeros, then uniform scaling
//!   to the rate limits; [`finish_step_actuated`]: passive joints are not commanded).
//!
//! Damping schedule (docs/control.md): with `m = tr(A)/k` and the normalised determinant
//! `μ = det(A)/mᵏ ∈ [0, 1]` (1 for a perfectly conditioned `A`, 0 when singular), `λ² = 0`
//! for `μ ≥ μ₀`, else `λ² = λ²_max (1 − μ/μ₀)² m`. Scale-free: `λ²` is relative to the size
//! of `A`. `μ₀ = 10⁻³`, `λ²_max = 10⁻²`.
//!
//! Systems larger than 3×3 are factored by [`cholesky`] (this crate's, generic; awr-control's
//! dynamic wrapper uses nalgebra's, an independent implementation it is tested against), and
//! residuals are summed by [`norm_squared`].
//!
//! Every kernel is generic over [`Real`]: `f64` (one configuration) or
//! [`F64x4`](crate::simd::F64x4) (four configurations, one per lane, what the generated
//! `…_step_lanes` functions of `--sincos simd` modules run). Lane by lane, the `F64x4`
//! instance computes the `f64` instance's operations in the same order — the damping
//! schedule lane by lane, each test a select — so lane `l` of a kernel equals the kernel
//! on configuration `l` bit for bit. The `_lanes` functions ([`finish_step_lanes`],
//! [`steering_error_lanes`], [`note_damped_lanes`], [`note_residual_lanes`]) are the lane
//! forms of the end of a step.

use crate::StepReport;
use crate::simd::{F64x4, Mask4};
use core::ops::{Div, Mul, Neg};
use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign, SMatrix, SVector, Scalar};
use num_traits::{One, Zero};

/// The number type of the kernels: `f64`, or [`F64x4`] for four configurations at once.
/// Sealed: implemented by those two.
pub trait Real:
    Scalar
    + Copy
    + Zero
    + One
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + sealed::Sealed
{
    /// A truth value per configuration (`bool`, or [`Mask4`] for lanes).
    type Mask: Copy
        + Default
        + core::ops::BitOr<Output = Self::Mask>
        + core::ops::BitOrAssign
        + core::ops::Not<Output = Self::Mask>;
    /// [`damping`] of each configuration.
    fn damping(det: Self, trace: Self, k: usize) -> Self;
    /// `self > 0` per configuration.
    fn positive(self) -> Self::Mask;
    /// `a` where `m` holds, else `b`, per configuration.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `√self` per configuration (correctly rounded).
    fn sqrt(self) -> Self;
    /// Whether `m` holds for some configuration.
    fn any(m: Self::Mask) -> bool;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for super::F64x4 {}
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn damping(det: f64, trace: f64, k: usize) -> f64 {
        damping(det, trace, k)
    }
    #[inline(always)]
    fn positive(self) -> bool {
        self > 0.0
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m { a } else { b }
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        libm::sqrt(self)
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
}

impl Real for F64x4 {
    type Mask = Mask4;
    #[inline(always)]
    fn damping(det: F64x4, trace: F64x4, k: usize) -> F64x4 {
        // Lane by lane: a vector form of the schedule (its branches as selects) measured
        // slower, 51 against 46 ns per configuration for the ROAMeR's Scheme II lanes.
        let (d, t) = (det.0, trace.0);
        F64x4([
            damping(d[0], t[0], k),
            damping(d[1], t[1], k),
            damping(d[2], t[2], k),
            damping(d[3], t[3], k),
        ])
    }
    #[inline(always)]
    fn positive(self) -> Mask4 {
        let x = self.0;
        Mask4([x[0] > 0.0, x[1] > 0.0, x[2] > 0.0, x[3] > 0.0])
    }
    #[inline(always)]
    fn select(m: Mask4, a: F64x4, b: F64x4) -> F64x4 {
        let s = |l: usize| if m.0[l] { a.0[l] } else { b.0[l] };
        F64x4([s(0), s(1), s(2), s(3)])
    }
    #[inline(always)]
    fn sqrt(self) -> F64x4 {
        crate::simd::sqrt(self)
    }
    #[inline(always)]
    fn any(m: Mask4) -> bool {
        m.0.iter().any(|&b| b)
    }
}

/// Below this normalised determinant the damping starts.
pub const MU0: f64 = 1e-3;
/// Largest damping, relative to `tr(A)/k`.
pub const LAMBDA_MAX2: f64 = 1e-2;

/// `λ²` for a `k×k` SPD matrix with the given determinant and trace.
#[must_use]
#[inline(always)]
pub fn damping(det: f64, trace: f64, k: usize) -> f64 {
    let m = trace / k as f64;
    if m.is_nan() || m <= 0.0 || !m.is_finite() {
        return 0.0;
    }
    // mᵏ by multiplication (k is a block size, a handful): as exact as `powi` and far
    // cheaper than a general `pow`.
    let mk = (0..k).fold(1.0, |acc, _| acc * m);
    let mu = (det / mk).clamp(0.0, 1.0);
    if mu >= MU0 {
        0.0
    } else {
        let d = 1.0 - mu / MU0;
        LAMBDA_MAX2 * d * d * m
    }
}

/// The damped solve in closed form for `k ≤ 3` on column-major slices (`a` is `k×k`, `r` and
/// `y` have `k` entries); `None` for larger `k`. Returns whether damping was applied. A
/// system whose damped determinant is not positive gets `y = 0`.
#[inline(always)]
pub fn solve_small<T: Real>(k: usize, a: &[T], r: &[T], y: &mut [T]) -> Option<T::Mask> {
    if a.len() < k * k || r.len() < k || y.len() < k {
        return None;
    }
    let at = |i: usize, j: usize| a[j * k + i];
    let zero = T::zero();
    match k {
        0 => Some(T::Mask::default()),
        1 => {
            let d = at(0, 0);
            let l = T::damping(d, d, 1);
            let s = d + l;
            y[0] = T::select(s.positive(), r[0] / s, zero);
            Some(l.positive())
        }
        2 => {
            let (a00, a01, a10, a11) = (at(0, 0), at(0, 1), at(1, 0), at(1, 1));
            let l = T::damping(a00 * a11 - a01 * a10, a00 + a11, 2);
            let (b00, b11) = (a00 + l, a11 + l);
            let det = b00 * b11 - a01 * a10;
            let ok = det.positive();
            y[0] = T::select(ok, (b11 * r[0] - a01 * r[1]) / det, zero);
            y[1] = T::select(ok, (b00 * r[1] - a10 * r[0]) / det, zero);
            Some(l.positive())
        }
        3 => {
            let det3 = |b: &dyn Fn(usize, usize) -> T| {
                b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
                    - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
                    + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0))
            };
            let l = T::damping(det3(&at), at(0, 0) + at(1, 1) + at(2, 2), 3);
            let b = |i: usize, j: usize| if i == j { at(i, j) + l } else { at(i, j) };
            let det = det3(&b);
            let ok = det.positive();
            // Cramer's rule with the adjugate.
            let c = |i: usize, j: usize| {
                let (r0, r1) = ([1, 0, 0][i], [2, 2, 1][i]);
                let (c0, c1) = ([1, 0, 0][j], [2, 2, 1][j]);
                let minor = b(r0, c0) * b(r1, c1) - b(r0, c1) * b(r1, c0);
                if (i + j).is_multiple_of(2) {
                    minor
                } else {
                    -minor
                }
            };
            for (i, yi) in y.iter_mut().enumerate().take(3) {
                // From −0, as `Iterator::sum` of `f64` (the sign of an exact zero kept).
                let sum = (0..3).fold(-zero, |acc, j| acc + c(j, i) * r[j]);
                *yi = T::select(ok, sum / det, zero);
            }
            Some(l.positive())
        }
        _ => None,
    }
}

/// Damped solve for a static `K×K` SPD matrix; no allocation. Returns `(y, damped)`.
/// `K ≤ 3` in closed form ([`solve_small`]); larger `K` by Cholesky ([`cholesky`]): the
/// determinant from the factor (0 where it is not positive definite), the damping, then the
/// factor of `A + λ²I` and two triangular solves; `y = 0` (and `damped`) where that factor
/// fails too.
#[must_use]
#[inline(always)]
pub fn solve_damped<T: Real, const K: usize>(
    a: &SMatrix<T, K, K>,
    r: &SVector<T, K>,
) -> (SVector<T, K>, T::Mask) {
    let mut y = zeros::<T, K, 1>();
    if let Some(d) = solve_small(K, a.as_slice(), r.as_slice(), y.as_mut_slice()) {
        return (y, d);
    }
    let (l0, bad0) = cholesky(a);
    let mut p = T::one();
    for i in 0..K {
        p *= l0[(i, i)];
    }
    let det = T::select(bad0, T::zero(), p * p);
    let lambda = T::damping(det, a.trace(), K);
    let mut b = *a;
    for i in 0..K {
        b[(i, i)] += lambda;
    }
    let (l, bad) = cholesky(&b);
    // L z = r, then Lᵀ y = z.
    for i in 0..K {
        let mut v = r[i];
        for k in 0..i {
            v -= l[(i, k)] * y[k];
        }
        y[i] = v / l[(i, i)];
    }
    for i in (0..K).rev() {
        let mut v = y[i];
        for k in i + 1..K {
            v -= l[(k, i)] * y[k];
        }
        y[i] = v / l[(i, i)];
    }
    (
        y.map(|v| T::select(bad, T::zero(), v)),
        lambda.positive() | bad,
    )
}

/// A zero matrix from one array literal (nalgebra's `zeros` fills a lane matrix entry by entry
/// through a temporary, with a store-forwarding stall per entry).
#[must_use]
#[inline(always)]
fn zeros<T: Real, const R: usize, const C: usize>() -> SMatrix<T, R, C> {
    SMatrix::from_array_storage(nalgebra::ArrayStorage([[T::zero(); R]; C]))
}

/// The Cholesky factor `L` (lower triangular, `A = L Lᵀ`) of a symmetric `K×K` matrix, and
/// where a pivot was not positive (there `L` is unspecified: the matrix is not positive
/// definite). Column by column, as the textbook algorithm; the same operations for `f64`
/// and for each lane.
#[must_use]
#[inline(always)]
pub fn cholesky<T: Real, const K: usize>(a: &SMatrix<T, K, K>) -> (SMatrix<T, K, K>, T::Mask) {
    let mut l = zeros::<T, K, K>();
    let mut bad = T::Mask::default();
    for j in 0..K {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        bad |= !d.positive();
        let s = d.sqrt();
        l[(j, j)] = s;
        for i in j + 1..K {
            let mut v = a[(i, j)];
            for k in 0..j {
                v -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = v / s;
        }
    }
    (l, bad)
}

/// Scale all rates by one factor so none exceeds its limit (the direction of motion is
/// kept). Returns `(scaled, factor)`.
#[inline(always)]
pub fn scale_to_limits(rates: &mut [f64], limits: &[f64]) -> (bool, f64) {
    let mut f: f64 = 1.0;
    for (r, l) in rates.iter().zip(limits) {
        if r.abs() > *l {
            f = f.min(l / r.abs());
        }
    }
    if f < 1.0 {
        rates.iter_mut().for_each(|r| *r *= f);
        (true, f)
    } else {
        (false, 1.0)
    }
}

/// The end of every control step: non-finite rates become zeros (`degraded`), then all
/// rates are scaled by one factor to respect the limits.
#[inline(always)]
pub fn finish_step(rates: &mut [f64], limits: &[f64], mut report: StepReport) -> StepReport {
    if !rates.iter().all(|x| x.is_finite()) {
        rates.iter_mut().for_each(|x| *x = 0.0);
        report.degraded = true;
        return report;
    }
    let (scaled, f) = scale_to_limits(rates, limits);
    report.scaled = scaled;
    report.scale = f;
    report
}

/// The end of a step of a robot with passive joints: when every rate is finite, the rates
/// of the joints that are not `actuated` are set to zero — a controller never commands a
/// passive joint, the constraints move it — then [`finish_step`].
#[inline(always)]
pub fn finish_step_actuated(
    rates: &mut [f64],
    limits: &[f64],
    actuated: &[bool],
    report: StepReport,
) -> StepReport {
    if rates.iter().all(|x| x.is_finite()) {
        for (r, a) in rates.iter_mut().zip(actuated) {
            if !a {
                *r = 0.0;
            }
        }
    }
    finish_step(rates, limits, report)
}

/// [`finish_step_actuated`] of four configurations (each checked and scaled on its own).
#[inline(always)]
pub fn finish_step_actuated_lanes<const N: usize>(
    rates: &mut [F64x4; N],
    limits: &[f64; N],
    actuated: &[bool; N],
    reports: [StepReport; 4],
) -> [StepReport; 4] {
    per_lane(rates, reports, |r, report| {
        finish_step_actuated(r, limits, actuated, report)
    })
}

/// Gain of the joint-limit brake (1/s): a joint may move towards a position limit at most
/// at `LIMIT_GAIN` times its distance from it, so it approaches the limit exponentially
/// (time constant 50 ms) and never crosses it; a joint found outside its limits is driven
/// back at that gain.
pub const LIMIT_GAIN: f64 = 20.0;

/// The rate bounds `[LIMIT_GAIN (lower − q), LIMIT_GAIN (upper − q)]` of a joint at `q`
/// (infinite where the limit is).
#[inline(always)]
fn limit_bounds<T: Real>(q: T, lower: f64, upper: f64) -> (T, T) {
    (
        (T::one() * lower - q) * LIMIT_GAIN,
        (T::one() * upper - q) * LIMIT_GAIN,
    )
}

/// Whether some rate `qdot[j]` leaves the bounds of [`LIMIT_GAIN`] at `q[j]` (it would carry
/// its joint across a position limit): then [`keep_within_limits`] is needed. Cheap, so a
/// step calls it every time and evaluates `Q` again only when it holds.
#[must_use]
#[inline(always)]
pub fn crosses_limits<T: Real>(qdot: &[T], q: &[T], lower: &[f64], upper: &[f64]) -> T::Mask {
    let mut m = T::Mask::default();
    for (((&v, &qj), &lo), &up) in qdot.iter().zip(q).zip(lower).zip(upper) {
        let (lo, hi) = limit_bounds(qj, lo, up);
        m |= (v - hi).positive() | (lo - v).positive();
    }
    m
}

/// The joint rates `qdot` (of a step at `q`, with the whole `Q` of that configuration, rows
/// × joints) kept within the position limits, using the redundancy: pass by pass, every
/// rate outside its bounds ([`LIMIT_GAIN`]) is reduced to the bound and the joint held
/// there; the change `δ` this makes is taken over by the free joints, the least-norm `δ_F`
/// with `Q_F δ_F = −Q_H δ_H` (`δ_F = −W Qᵀ (Q W Qᵀ + λ²I)⁻¹ Q δ`, `W` the free joints'
/// mask, `Q W Qᵀ` scaled to a unit diagonal for the damping schedule of [`solve_damped`])
/// — exact where the free joints can absorb
/// it (a hip held, the others of its leg take over), the least slip where they cannot. At
/// most `N` passes (each holds one more joint or ends), then a last reduction, so no rate
/// leaves its bounds. Returns whether some joint was held. A configuration with no rate
/// outside its bounds is returned unchanged, bit for bit.
#[inline(always)]
pub fn keep_within_limits<T: Real, const R: usize, const N: usize>(
    qdot: &mut [T; N],
    q: &[T; N],
    qm: &SMatrix<T, R, N>,
    lower: &[f64; N],
    upper: &[f64; N],
) -> T::Mask {
    let mut held = [T::Mask::default(); N];
    let mut any = T::Mask::default();
    for pass in 0..=N {
        let mut delta = zeros::<T, N, 1>();
        let mut new = T::Mask::default();
        for j in 0..N {
            let (lo, hi) = limit_bounds(q[j], lower[j], upper[j]);
            let (over, under) = ((qdot[j] - hi).positive(), (lo - qdot[j]).positive());
            let target = T::select(over, hi, T::select(under, lo, qdot[j]));
            delta[j] = target - qdot[j];
            qdot[j] = target;
            held[j] |= over | under;
            new |= over | under;
        }
        any |= new;
        if pass == N || !T::any(new) {
            break;
        }
        let qw = SMatrix::<T, R, N>::from_fn(|i, j| T::select(held[j], T::zero(), qm[(i, j)]));
        // Jacobi-scaled (unit diagonal), so the damping schedule sees each row at its own
        // scale: a leg whose hip is held keeps a well-conditioned block however small its
        // wheel's entries are beside another leg's. A row no free joint reaches (its
        // diagonal at rounding level) is left out: what the held joints did there is slip.
        let a = qw * qm.transpose();
        let r = qm * delta;
        let mut top = T::zero();
        for i in 0..R {
            top = T::select((a[(i, i)] - top).positive(), a[(i, i)], top);
        }
        let live: [T::Mask; R] = core::array::from_fn(|i| (a[(i, i)] - top * 1e-12).positive());
        let sc = SVector::<T, R>::from_fn(|i, _| T::select(live[i], a[(i, i)].sqrt(), T::one()));
        let a = SMatrix::<T, R, R>::from_fn(|i, j| {
            let v = a[(i, j)] / (sc[i] * sc[j]);
            let one = if i == j { T::one() } else { T::zero() };
            T::select(live[i], T::select(live[j], v, T::zero()), one)
        });
        let r = SVector::<T, R>::from_fn(|i, _| T::select(live[i], r[i] / sc[i], T::zero()));
        let (y, _) = solve_damped(&a, &r);
        let y = SVector::<T, R>::from_fn(|i, _| y[i] / sc[i]);
        let d = qw.transpose() * y;
        for j in 0..N {
            qdot[j] -= d[j];
        }
    }
    any
}

/// `report.limited |= held` for each of four configurations.
#[inline(always)]
pub fn note_limited_lanes(reports: &mut [StepReport; 4], held: Mask4) {
    for (r, d) in reports.iter_mut().zip(held.0) {
        r.limited |= d;
    }
}

/// Scheme II in one group (Eq. 23 rearranged): with `P_g` (R×B), `Q_g` (R×C), the desired
/// twist and `Z_g`, the correction `Q_gᵀ (Q_g Q_gᵀ + λ²I)⁻¹ (P_g Ẋ − Q_g Z_g)` to add to
/// `Z_g`, and whether damping was active.
#[must_use]
#[inline(always)]
pub fn scheme2_group<T: Real, const R: usize, const C: usize, const B: usize>(
    pg: &SMatrix<T, R, B>,
    qg: &SMatrix<T, R, C>,
    xd: &SVector<T, B>,
    zg: &SVector<T, C>,
) -> (SVector<T, C>, T::Mask) {
    let (y, damped) = solve_damped(&(qg * qg.transpose()), &(pg * xd - qg * zg));
    (qg.transpose() * y, damped)
}

/// Scheme I in one group (Eq. 17–21): the solved joints' rates from
/// `Q_C q̇_C = P_g Ẋ − Q_H η̇` (`Q_C` R×R square, `Q_H` the group's posture columns), by the
/// damped normal equations; and whether damping was active.
#[must_use]
#[inline(always)]
pub fn scheme1_group<T: Real, const R: usize, const H: usize, const B: usize>(
    pg: &SMatrix<T, R, B>,
    qc: &SMatrix<T, R, R>,
    qh: &SMatrix<T, R, H>,
    xd: &SVector<T, B>,
    eh: &SVector<T, H>,
) -> (SVector<T, R>, T::Mask) {
    let rhs = pg * xd - qh * eh;
    let (y, damped) = solve_damped(&(qc * qc.transpose()), &rhs);
    (qc.transpose() * y, damped)
}

/// Scheme I in one group whose `Q_C` is a permuted diagonal (the ROAMeR's `diag(−r, −l2)`):
/// `d` holds the diagonal entry of each row, solved row by row with the damping of
/// `diag(d²)`; and whether damping was active.
#[must_use]
#[inline(always)]
pub fn scheme1_group_diagonal<T: Real, const R: usize, const H: usize, const B: usize>(
    pg: &SMatrix<T, R, B>,
    d: &SVector<T, R>,
    qh: &SMatrix<T, R, H>,
    xd: &SVector<T, B>,
    eh: &SVector<T, H>,
) -> (SVector<T, R>, T::Mask) {
    let rhs = pg * xd - qh * eh;
    let a = d.component_mul(d);
    let lambda = T::damping(a.product(), a.sum(), R);
    let x = SVector::<T, R>::from_fn(|i, _| d[i] * rhs[i] / (a[i] + lambda));
    (x, lambda.positive())
}

/// Scheme I in one group whose `Q_C` is a permuted diagonal of known constants: `inv` holds
/// the reciprocal of each row's entry, so each rate is one multiplication.
#[must_use]
#[inline(always)]
pub fn scheme1_group_constant<T: Real, const R: usize, const H: usize, const B: usize>(
    pg: &SMatrix<T, R, B>,
    inv: &[f64; R],
    qh: &SMatrix<T, R, H>,
    xd: &SVector<T, B>,
    eh: &SVector<T, H>,
) -> SVector<T, R> {
    let rhs = pg * xd - qh * eh;
    SVector::<T, R>::from_fn(|i, _| rhs[i] * inv[i])
}

/// Least squares in one group: the rates `x` with `Q_g x` closest to `t` (`t = P_g Ẋ`, less
/// what other joints already do), of least norm among those — by the damped normal
/// equations `(Q_gᵀQ_g + λ²I) x = Q_gᵀ t` when the group has at most as many joints as rows
/// (a fixed wheel, a skid-steer's, a castor), else `x = Q_gᵀ (Q_g Q_gᵀ + λ²I)⁻¹ t`. Returns
/// `(x, damped)`; the residual `t − Q_g x` is the slip the constraints cannot avoid.
#[must_use]
#[inline(always)]
pub fn least_squares_group<T: Real, const R: usize, const C: usize>(
    qg: &SMatrix<T, R, C>,
    t: &SVector<T, R>,
) -> (SVector<T, C>, T::Mask) {
    if C <= R {
        solve_damped(&(qg.transpose() * qg), &(qg.transpose() * t))
    } else {
        let (y, damped) = solve_damped(&(qg * qg.transpose()), t);
        (qg.transpose() * y, damped)
    }
}

/// Below this squared speed (of the unit of `Ẋ`, so 10⁻⁹ m/s) a wheel is asked not to move
/// and its steering holds.
pub const STEER_DEADBAND2: f64 = 1e-18;

/// A steered wheel's angle error: `t_x`, `t_y` are the velocity its contact point must have,
/// along its rolling and lateral directions (the rows `P Ẋ`, summed over the wheels of one
/// module); the error is `atan2(t_y, t_x)` folded into `(−π/2, π/2]` — the shorter way,
/// driving the wheel backwards rather than steering it more than 90° (the WPILib module
/// optimisation). Zero when the wheel is asked not to move.
#[must_use]
#[inline]
pub fn steering_error(tx: f64, ty: f64) -> f64 {
    if tx * tx + ty * ty <= STEER_DEADBAND2 {
        return 0.0;
    }
    let d = libm::atan2(ty, tx);
    let half = core::f64::consts::FRAC_PI_2;
    if d > half {
        d - core::f64::consts::PI
    } else if d <= -half {
        d + core::f64::consts::PI
    } else {
        d
    }
}

/// Below this `|∂φ/∂β|` (the turn of a wheel's desired-velocity direction, in its contact
/// frame, per radian of its steering joint; ±1 for a wheel whose contact frame turns with
/// the joint) the steering joint does not turn the direction it must follow, and
/// [`steering_feedforward`] gives nothing.
pub const FEEDFORWARD_MIN_TURN: f64 = 0.1;

/// The steering-rate feed-forward of a steered wheel (docs/control.md): the rate `β̇` at
/// which its steering joint must turn for the angle error [`steering_error`] to stay where
/// it is while the desired chassis twist changes. `t = (t_x, t_y)` is the velocity its
/// contact point must have (the rows `P V`, as for [`steering_error`]), `a` the same rows
/// of `P V̇` (the desired chassis acceleration), `d` the same rows of `Ṗ V` with every
/// steering joint turning at unit rate and no other joint moving (the second-order
/// constraints: how the steering turns the rows). The direction `φ = atan2(t_y, t_x)`
/// changes at `φ̇ = (t × a + (t × d) β̇) / |t|²`; `φ̇ = 0` gives
/// `β̇ = −(t × a) / (t × d)`. Zero inside the dead band ([`STEER_DEADBAND2`]) and where
/// `|t × d| / |t|²` is below [`FEEDFORWARD_MIN_TURN`]; bounded by `±max` (a wheel whose
/// contact must pass through rest would need an unbounded rate: the callers give
/// `k_steer · π/2`, the largest feedback rate, so the feed-forward never asks for more
/// than the feedback can).
#[must_use]
#[inline]
pub fn steering_feedforward(t: [f64; 2], a: [f64; 2], d: [f64; 2], max: f64) -> f64 {
    let n2 = t[0] * t[0] + t[1] * t[1];
    if n2 <= STEER_DEADBAND2 {
        return 0.0;
    }
    let turn = t[0] * d[1] - t[1] * d[0];
    if turn.is_nan() || turn.abs() < FEEDFORWARD_MIN_TURN * n2 {
        return 0.0;
    }
    let rate = -(t[0] * a[1] - t[1] * a[0]) / turn;
    let max = max.abs();
    if rate > max {
        max
    } else if rate < -max {
        -max
    } else {
        rate
    }
}

/// [`steering_error`] of four configurations.
#[must_use]
#[inline(always)]
pub fn steering_error_lanes(tx: F64x4, ty: F64x4) -> F64x4 {
    let e = |l: usize| steering_error(tx.0[l], ty.0[l]);
    F64x4([e(0), e(1), e(2), e(3)])
}

/// [`finish_step`] of four configurations: `rates[j].0[l]` is joint `j`'s rate of
/// configuration `l`, each configuration checked and scaled on its own.
#[inline(always)]
pub fn finish_step_lanes<const N: usize>(
    rates: &mut [F64x4; N],
    limits: &[f64; N],
    reports: [StepReport; 4],
) -> [StepReport; 4] {
    // Configuration by configuration: a vector form (the finiteness test, the scale and the
    // multiplication as selects across lanes) measured slower, 28.7 against 24.3 ns per
    // configuration for the ROAMeR's Scheme I lanes.
    per_lane(rates, reports, |r, report| finish_step(r, limits, report))
}

/// Runs a scalar step end on each of the four configurations of `rates` in turn (lane `l`
/// gathered into an array, finished, and scattered back).
#[inline(always)]
fn per_lane<const N: usize>(
    rates: &mut [F64x4; N],
    reports: [StepReport; 4],
    mut finish: impl FnMut(&mut [f64; N], StepReport) -> StepReport,
) -> [StepReport; 4] {
    let mut out = reports;
    for (l, report) in out.iter_mut().enumerate() {
        let mut r = [0.0; N];
        for (dst, v) in r.iter_mut().zip(rates.iter()) {
            *dst = v.0[l];
        }
        *report = finish(&mut r, *report);
        for (dst, v) in rates.iter_mut().zip(r) {
            dst.0[l] = v;
        }
    }
    out
}

/// `report.damped |= damped` for each of four configurations.
#[inline(always)]
pub fn note_damped_lanes(reports: &mut [StepReport; 4], damped: Mask4) {
    for (r, d) in reports.iter_mut().zip(damped.0) {
        r.damped |= d;
    }
}

/// `report.residual = √res2` for each of four configurations.
#[inline(always)]
pub fn note_residual_lanes(reports: &mut [StepReport; 4], res2: F64x4) {
    for (r, v) in reports.iter_mut().zip(res2.0) {
        r.residual = libm::sqrt(v);
    }
}

/// `‖v‖²`, summed in index order (the residual of the inverse and steered steps, the same
/// operations in both forms).
#[must_use]
#[inline(always)]
pub fn norm_squared<T: Real, const R: usize>(v: &SVector<T, R>) -> T {
    v.iter().fold(T::zero(), |acc, e| acc + *e * *e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feedforward_keeps_the_direction_of_a_turning_twist() {
        // A wheel whose contact frame turns with its steering angle β: the rows are
        // t = R(−β) w for the velocity w its contact must have in the chassis frame. w turns
        // at ω (and grows at 0.3 /s): steering at the feed-forward keeps the error
        // atan2(t_y, t_x) constant, checked by stepping β and w by a small time step.
        let (omega, h) = (0.7, 1e-6);
        let w = |tau: f64| {
            let (s, c) = (0.4 + omega * tau).sin_cos();
            let m = 1.5 + 0.3 * tau;
            [m * c, m * s]
        };
        let rot = |b: f64, v: [f64; 2]| {
            let (s, c) = b.sin_cos();
            [c * v[0] + s * v[1], -s * v[0] + c * v[1]]
        };
        let beta = 0.1;
        let t = rot(beta, w(0.0));
        let wd = [
            (w(h)[0] - w(-h)[0]) / (2.0 * h),
            (w(h)[1] - w(-h)[1]) / (2.0 * h),
        ];
        let a = rot(beta, wd);
        let d = {
            let (p, m) = (rot(beta + h, w(0.0)), rot(beta - h, w(0.0)));
            [(p[0] - m[0]) / (2.0 * h), (p[1] - m[1]) / (2.0 * h)]
        };
        let rate = steering_feedforward(t, a, d, 100.0);
        assert!((rate - omega).abs() < 1e-6, "{rate}");
        let err = |tau: f64, b: f64| {
            let t = rot(b, w(tau));
            steering_error(t[0], t[1])
        };
        let drift = (err(1e-4, beta + rate * 1e-4) - err(0.0, beta)) / 1e-4;
        assert!(drift.abs() < 1e-3, "{drift}");
        // Without it the error drifts at ω.
        assert!(((err(1e-4, beta) - err(0.0, beta)) / 1e-4 - omega).abs() < 1e-3);
        // Bounded, nothing at rest, nothing where the steering does not turn the rows, a
        // zero acceleration gives zero.
        assert_eq!(steering_feedforward(t, a, d, 0.5), 0.5);
        assert_eq!(steering_feedforward([0.0, 0.0], a, d, 100.0), 0.0);
        assert_eq!(steering_feedforward(t, a, [0.0, 0.0], 100.0), 0.0);
        assert_eq!(steering_feedforward(t, [0.0, 0.0], d, 100.0), 0.0);
    }

    #[test]
    fn closed_forms_equal_cholesky() {
        // A well-conditioned SPD 3×3 and 2×2: the closed forms equal nalgebra's solve.
        let a3 = SMatrix::<f64, 3, 3>::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let r3 = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let (y, damped) = solve_damped(&a3, &r3);
        let want = a3.cholesky().unwrap().solve(&r3);
        assert!(!damped);
        assert!((y - want).norm() < 1e-14, "{y} vs {want}");
        // 4×4 goes through Cholesky with the same damping schedule.
        let a4 = SMatrix::<f64, 4, 4>::identity() * 2.0;
        let (y4, _) = solve_damped(&a4, &SVector::<f64, 4>::repeat(1.0));
        assert!((y4 - SVector::<f64, 4>::repeat(0.5)).norm() < 1e-15);
        // Larger systems: the kernel's own Cholesky against nalgebra's, undamped.
        let m = SMatrix::<f64, 6, 6>::from_fn(|i, j| ((i * 5 + j * 2) as f64).cos());
        let a6 = m * m.transpose() + SMatrix::<f64, 6, 6>::identity();
        let r6 = SVector::<f64, 6>::from_fn(|i, _| 1.0 - 0.3 * i as f64);
        let (y6, damped) = solve_damped(&a6, &r6);
        let want = a6.cholesky().unwrap().solve(&r6);
        assert!(!damped);
        assert!((y6 - want).norm() < 1e-12 * want.norm(), "{y6} vs {want}");
        let (l, bad) = cholesky(&a6);
        assert!(!bad && (l * l.transpose() - a6).norm() < 1e-13);
        // Not positive definite: the factor says so; the solve damps and its rates are zero.
        let indefinite = a6 - SMatrix::<f64, 6, 6>::identity() * 50.0;
        let (_, bad) = cholesky(&indefinite);
        assert!(bad);
        let (y, damped) = solve_damped(&indefinite, &r6);
        assert!(damped && y.iter().all(|v| *v == 0.0));
    }

    #[test]
    fn singular_systems_are_damped_not_nan() {
        let a = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
        let (y, damped) = solve_damped(&a, &SVector::<f64, 2>::new(1.0, 1.0));
        assert!(damped);
        assert!(y.iter().all(|v| v.is_finite()));
        assert_eq!(damping(1.0, 2.0, 2), 0.0);
        assert!(damping(0.0, 2.0, 2) > 0.0);
    }

    #[test]
    fn finish_step_scales_and_degrades() {
        let mut r = [2.0, -1.0];
        let rep = finish_step(&mut r, &[1.0, 10.0], StepReport::default());
        assert!(rep.scaled && (rep.scale - 0.5).abs() < 1e-15);
        assert_eq!(r, [1.0, -0.5]);
        let mut r = [f64::NAN, 1.0];
        assert!(finish_step(&mut r, &[1.0; 2], StepReport::default()).degraded);
        assert_eq!(r, [0.0, 0.0]);
    }

    #[test]
    fn least_squares_is_exact_when_feasible_and_minimal_otherwise() {
        // A diff-drive wheel: Q = [−r; 0], rows (x, y). Feasible t: exact; infeasible
        // (lateral) part left as residual.
        let q = SMatrix::<f64, 2, 1>::new(-0.1, 0.0);
        let (x, _) = least_squares_group(&q, &SVector::<f64, 2>::new(0.5, 0.0));
        assert!((x[0] + 5.0).abs() < 1e-12);
        let (x, _) = least_squares_group(&q, &SVector::<f64, 2>::new(0.5, 0.3));
        assert!((x[0] + 5.0).abs() < 1e-12);
        // Wide: minimum norm (Scheme II with Z = 0).
        let q = SMatrix::<f64, 1, 2>::new(1.0, 1.0);
        let (x, _) = least_squares_group(&q, &SVector::<f64, 1>::new(2.0));
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn steering_takes_the_shorter_way() {
        let pi = core::f64::consts::PI;
        assert!((steering_error(1.0, 1.0) - pi / 4.0).abs() < 1e-15);
        // Asked to go backwards-left: turn −45° and drive backwards, not +135°.
        assert!((steering_error(-1.0, 1.0) + pi / 4.0).abs() < 1e-15);
        assert!((steering_error(-1.0, 0.0)).abs() < 1e-15);
        assert_eq!(steering_error(0.0, 0.0), 0.0);
        assert!((steering_error(0.0, 1.0) - pi / 2.0).abs() < 1e-15);
    }

    /// `A = M Mᵀ` of size `K` per lane: lane 0 regular, lane 1 singular (a zero row), lane 2
    /// nearly singular (damped), lane 3 zero.
    fn lane_system<const K: usize>(seed: f64) -> (SMatrix<F64x4, K, K>, SVector<F64x4, K>) {
        let m = |l: usize| {
            SMatrix::<f64, K, K>::from_fn(|i, j| {
                let v = ((i * 7 + j * 3) as f64 + seed).sin() + if i == j { 1.5 } else { 0.0 };
                match (l, i) {
                    (1, 0) => 0.0,
                    (2, 0) => 1e-4 * v,
                    (3, _) => 0.0,
                    _ => v,
                }
            })
        };
        let a: [SMatrix<f64, K, K>; 4] = core::array::from_fn(|l| m(l) * m(l).transpose());
        let r = SVector::<F64x4, K>::from_fn(|i, _| F64x4::splat(1.0 + i as f64));
        (
            SMatrix::from_fn(|i, j| F64x4(core::array::from_fn(|l| a[l][(i, j)]))),
            r,
        )
    }

    fn lanes_equal_scalar<const K: usize>(seed: f64) -> [bool; 4] {
        let (a, r) = lane_system::<K>(seed);
        let (y, d) = solve_damped(&a, &r);
        for l in 0..4 {
            let (yl, dl) = solve_damped(&a.map(|e| e.0[l]), &r.map(|e| e.0[l]));
            assert_eq!(d.0[l], dl, "K {K} lane {l}");
            for i in 0..K {
                assert_eq!(
                    y[i].0[l].to_bits(),
                    yl[i].to_bits(),
                    "K {K} lane {l} entry {i}"
                );
            }
        }
        d.0
    }

    #[test]
    fn lane_kernels_equal_the_scalar_kernels_lane_by_lane() {
        // Closed forms (K ≤ 3) and Cholesky (K = 4), regular, singular, damped and zero
        // systems side by side: every lane is the scalar solve bit for bit.
        // Damped: the singular and the nearly singular lanes from K = 2 on (for K = 1 a
        // scalar's normalised determinant is 1, and the zero one has no size to damp by);
        // the zero lane only where the factorisation fails (K = 4; for K ≤ 3 its trace is 0,
        // so no damping, and its zero determinant gives zero rates).
        for seed in [0.1, 0.7, 2.3] {
            assert_eq!(lanes_equal_scalar::<1>(seed), [false; 4]);
            assert_eq!(lanes_equal_scalar::<2>(seed), [false, true, true, false]);
            assert_eq!(lanes_equal_scalar::<3>(seed), [false, true, true, false]);
            assert_eq!(lanes_equal_scalar::<4>(seed), [false, true, true, true]);
        }
        // The step's end per lane: lane 1 scaled, lane 2 degraded.
        let mut rates = [
            F64x4([0.5, 4.0, f64::NAN, -1.0]),
            F64x4([0.1, -1.0, 0.0, 0.2]),
        ];
        let reps = finish_step_lanes(&mut rates, &[1.0, 2.0], [StepReport::default(); 4]);
        assert!(!reps[0].scaled && reps[1].scaled && reps[2].degraded && !reps[3].scaled);
        assert_eq!(rates[0].0, [0.5, 1.0, 0.0, -1.0]);
        assert_eq!(rates[1].0, [0.1, -0.25, 0.0, 0.2]);
        // Each lane as the scalar `finish_step` of that configuration.
        let mut rates = [
            F64x4([0.5, 4.0, f64::NAN, -3.0]),
            F64x4([2.5, -1.0, 0.0, 0.2]),
        ];
        let lims = [1.0, 2.0];
        let reps = finish_step_lanes(&mut rates, &lims, [StepReport::default(); 4]);
        let before = [[0.5, 2.5], [4.0, -1.0], [f64::NAN, 0.0], [-3.0, 0.2]];
        for (l, b) in before.iter().enumerate() {
            let mut r = *b;
            assert_eq!(reps[l], finish_step(&mut r, &lims, StepReport::default()));
            assert_eq!([rates[0].0[l], rates[1].0[l]], r);
        }
    }

    #[test]
    fn diagonal_scheme1_equals_dense() {
        let pg = SMatrix::<f64, 2, 3>::new(1.0, 0.2, 0.3, -0.4, 1.0, 0.1);
        let qh = SMatrix::<f64, 2, 1>::new(0.3, -0.2);
        let (xd, eh) = (
            SVector::<f64, 3>::new(0.1, 0.2, 0.3),
            SVector::<f64, 1>::new(0.5),
        );
        let d = SVector::<f64, 2>::new(-0.05, -0.3);
        let qc = SMatrix::<f64, 2, 2>::from_diagonal(&d);
        let (a, _) = scheme1_group_diagonal(&pg, &d, &qh, &xd, &eh);
        let (b, _) = scheme1_group(&pg, &qc, &qh, &xd, &eh);
        let c = scheme1_group_constant(&pg, &[1.0 / d[0], 1.0 / d[1]], &qh, &xd, &eh);
        assert!((a - b).norm() < 1e-12 && (a - c).norm() < 1e-12);
    }
}
