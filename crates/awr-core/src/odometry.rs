//! Wheel odometry as a runtime type, `no_std` and allocation-free (the caller sizes the
//! buffers with [`Odometry::workspace_len`]), so a generated controller on a
//! microcontroller and `awr simulate` run the same estimator.
//!
//! Each update takes the encoder readings of one interval, `q0 → q1` over `dt`, and
//! - estimates the body twist from the rolling constraints `P V = Q q̇` at the midpoint
//!   configuration: the *measured* joints' mean rates `Δq/dt` are known, the body twist
//!   and the other joints' rates (driven wheels the user does not trust, passive joints
//!   without encoders) are unknowns, solved by weighted least squares;
//! - detects slip: the solve is repeated as iteratively reweighted least squares with
//!   Huber weights on each wheel's rolling residual, scaled by the median absolute
//!   residual (MAD); a wheel whose residual is an outlier is down-weighted and reported
//!   as slipped (`slipped[i]`, wheel order);
//! - fuses or replaces the heading with an IMU ([`Gyro`]): a yaw rate, or an absolute
//!   heading (as WPILib's gyro angle);
//! - integrates the twist exactly on SE(2) ([`se2_exp`], WPILib's `Pose2d.exp`) for planar
//!   robots and on SE(3) ([`se3_exp`]) for spatial ones;
//! - gives a covariance of the twist from the least-squares residual, and of the pose by
//!   propagation, both shaped as nav_msgs/Odometry: 6×6 row-major over
//!   `x, y, z, roll, pitch, yaw` (REP-103: x forward, y left, z up; the pose's in the
//!   world frame, the twist's in the body frame).
//!
//! The rows of wheel `i` are consecutive, in wheel order, `Structure::wheel_rows[i]` of
//! them (the assembly order of every `ConstraintSystem`).

use crate::{ConstraintSystem, DimError, check_len, sin_cos, sqrt, wrap_angle};

/// Variance reported for a component the robot cannot move along (a planar robot's `z`,
/// roll and pitch): zero, since the planar model holds them fixed.
pub const FIXED_VARIANCE: f64 = 0.0;

/// How the IMU reading of [`Gyro`] enters the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GyroMode {
    /// The IMU's yaw rate replaces the wheels' (the yaw rate is not an unknown of the
    /// solve; the other components are solved given it). With an absolute heading, the
    /// pose's yaw is the IMU heading plus the offset fixed at its first reading (WPILib).
    Replace,
    /// The IMU's yaw rate is one more equation `ω_z = ω_imu`, weighted by the ratio of the
    /// wheels' residual variance to `sigma²` (`sigma` in rad/s).
    Fuse {
        /// Standard deviation of the IMU yaw rate (rad/s).
        sigma: f64,
    },
}

/// An IMU reading for one update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gyro {
    /// No IMU: the wheels give the heading.
    None,
    /// Yaw rate about the body `z` axis over the interval (rad/s).
    YawRate(f64),
    /// Absolute heading at the end of the interval (rad); its change over the interval
    /// gives the yaw rate (the first reading only fixes the offset).
    Heading(f64),
}

/// Settings of the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometryConfig {
    /// Slip detection on (IRLS with Huber weights); off gives plain least squares.
    pub robust: bool,
    /// Huber threshold in units of the residual scale: a wheel whose residual exceeds
    /// `huber_k · scale` is down-weighted and reported as slipped.
    pub huber_k: f64,
    /// Floor of the residual scale (m/s): encoder quantisation and model error. Keeps
    /// perfectly consistent wheels from being flagged for rounding-level residuals and
    /// bounds the covariance below.
    pub min_sigma: f64,
    /// Reweighting passes after the first solve.
    pub iterations: usize,
    /// How an IMU reading is used.
    pub gyro: GyroMode,
}

impl Default for OdometryConfig {
    /// Robust, `huber_k = 2`, `min_sigma = 1 mm/s`, 8 passes, IMU replacing the heading.
    fn default() -> Self {
        OdometryConfig {
            robust: true,
            huber_k: 2.0,
            min_sigma: 1e-3,
            iterations: 8,
            gyro: GyroMode::Replace,
        }
    }
}

/// One interval's encoder readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometryInput<'a> {
    /// Joint values at the start of the interval (assembled order).
    pub q0: &'a [f64],
    /// Joint values at its end.
    pub q1: &'a [f64],
    /// Contact angles, one per wheel (spatial robots; empty for planar ones).
    pub gamma: &'a [f64],
    /// Interval (s), > 0.
    pub dt: f64,
    /// Which joints are measured (one per column); the others' rates are unknowns.
    pub measured: &'a [bool],
    /// The IMU reading, if any.
    pub gyro: Gyro,
}

/// What one update estimated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometryUpdate {
    /// Body twist `[vx, vy, vz, wx, wy, wz]` (REP-103 body axes; m/s, rad/s).
    pub twist: [f64; 6],
    /// Its covariance, 6×6 row-major (nav_msgs/Odometry `twist.covariance`).
    pub twist_covariance: [f64; 36],
    /// The residual scale of the wheels (m/s): `1.4826 · median` of the wheels' rolling
    /// residuals, at least `min_sigma`.
    pub scale: f64,
    /// Number of wheels flagged as slipped.
    pub slipped: usize,
}

/// Why an update could not run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OdometryError {
    /// A slice has the wrong length (or the workspace is too short).
    Dim(DimError),
    /// `dt` is not a positive finite number, or a reading is not finite.
    NotFinite,
    /// Too few equations for the unknowns (too few measured joints).
    Underdetermined {
        /// Equations.
        equations: usize,
        /// Unknowns.
        unknowns: usize,
    },
}

impl From<DimError> for OdometryError {
    fn from(e: DimError) -> Self {
        OdometryError::Dim(e)
    }
}

impl core::fmt::Display for OdometryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            OdometryError::Dim(e) => write!(f, "{e}"),
            OdometryError::NotFinite => f.write_str("odometry input is not finite (or dt ≤ 0)"),
            OdometryError::Underdetermined {
                equations,
                unknowns,
            } => write!(
                f,
                "odometry has {equations} equations for {unknowns} unknowns: measure more joints"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for OdometryError {}

/// The pose `[x, y, ψ]` moved by the body twist `v = [vx, vy, ω]` held over `dt`, exactly
/// (the SE(2) exponential, as WPILib's `Pose2d.exp`).
#[must_use]
pub fn se2_exp(pose: [f64; 3], v: [f64; 3], dt: f64) -> [f64; 3] {
    let (dx, dy, dth) = (v[0] * dt, v[1] * dt, v[2] * dt);
    let (s, c) = if libm::fabs(dth) < 1e-9 {
        (1.0 - dth * dth / 6.0, 0.5 * dth)
    } else {
        let (sn, cs) = sin_cos(dth);
        (sn / dth, (1.0 - cs) / dth)
    };
    let (bx, by) = (s * dx - c * dy, c * dx + s * dy);
    let (sp, cp) = sin_cos(pose[2]);
    [
        pose[0] + cp * bx - sp * by,
        pose[1] + sp * bx + cp * by,
        pose[2] + dth,
    ]
}

/// The body twist `[vx, vy, ω]` that, held over `dt`, moves the pose by `delta =
/// [dx, dy, dψ]` (in the start pose's frame): the inverse of [`se2_exp`] (WPILib's
/// `Pose2d.log`, divided by `dt`).
#[must_use]
pub fn se2_log(delta: [f64; 3], dt: f64) -> [f64; 3] {
    let th = delta[2];
    let half = 0.5 * th;
    let (sn, cs) = sin_cos(th);
    // (θ/2)·sinθ/(1 − cosθ), → 1 − θ²/12 near 0.
    let k = if libm::fabs(cs - 1.0) < 1e-9 {
        1.0 - th * th / 12.0
    } else {
        half * sn / (1.0 - cs)
    };
    [
        (k * delta[0] + half * delta[1]) / dt,
        (k * delta[1] - half * delta[0]) / dt,
        th / dt,
    ]
}

/// The body twist to command over a control step `dt` so that, held constant over the
/// step, the chassis reaches where the twist `v` would take it if its world-frame velocity
/// were held (WPILib's `ChassisSpeeds.discretize`): `se2_log(v·dt) / dt`.
#[must_use]
pub fn discretize(v: [f64; 3], dt: f64) -> [f64; 3] {
    se2_log([v[0] * dt, v[1] * dt, v[2] * dt], dt)
}

/// Row-major 3×3 product.
fn mul3(a: &[f64; 9], b: &[f64; 9]) -> [f64; 9] {
    core::array::from_fn(|k| {
        let (i, j) = (k / 3, k % 3);
        (0..3).map(|l| a[3 * i + l] * b[3 * l + j]).sum()
    })
}

/// The pose (rotation `r`, world from body, row-major; position `p`) moved by the body
/// twist `v = [vx, vy, vz, wx, wy, wz]` held over `dt`, exactly (the SE(3) exponential).
#[must_use]
pub fn se3_exp(r: [f64; 9], p: [f64; 3], v: [f64; 6], dt: f64) -> ([f64; 9], [f64; 3]) {
    let u = [v[0] * dt, v[1] * dt, v[2] * dt];
    let w = [v[3] * dt, v[4] * dt, v[5] * dt];
    let th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let th = sqrt(th2);
    // a = sinθ/θ, b = (1 − cosθ)/θ², c = (θ − sinθ)/θ³, by series near 0.
    let (a, b, c) = if th < 1e-6 {
        (1.0 - th2 / 6.0, 0.5 - th2 / 24.0, 1.0 / 6.0 - th2 / 120.0)
    } else {
        let (s, co) = sin_cos(th);
        (s / th, (1.0 - co) / th2, (th - s) / (th2 * th))
    };
    let k = [0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0];
    let k2 = mul3(&k, &k);
    let id = |i: usize| if i.is_multiple_of(4) { 1.0 } else { 0.0 };
    let e: [f64; 9] = core::array::from_fn(|i| id(i) + a * k[i] + b * k2[i]);
    let vm: [f64; 9] = core::array::from_fn(|i| id(i) + b * k[i] + c * k2[i]);
    let d: [f64; 3] = core::array::from_fn(|i| (0..3).map(|j| vm[3 * i + j] * u[j]).sum());
    let dw: [f64; 3] = core::array::from_fn(|i| (0..3).map(|j| r[3 * i + j] * d[j]).sum());
    (mul3(&r, &e), core::array::from_fn(|i| p[i] + dw[i]))
}

/// Roll, pitch, yaw (Z-Y-X, REP-103) of a row-major rotation matrix.
#[must_use]
pub fn rpy(r: &[f64; 9]) -> [f64; 3] {
    let pitch = libm::asin((-r[6]).clamp(-1.0, 1.0));
    [libm::atan2(r[7], r[8]), pitch, libm::atan2(r[3], r[0])]
}

/// Row-major rotation matrix of roll, pitch, yaw (Z-Y-X).
#[must_use]
pub fn from_rpy(a: [f64; 3]) -> [f64; 9] {
    let (sr, cr) = sin_cos(a[0]);
    let (sp, cp) = sin_cos(a[1]);
    let (sy, cy) = sin_cos(a[2]);
    [
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    ]
}

/// The estimator's state: the pose, its covariance and the IMU heading offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    /// Settings.
    pub config: OdometryConfig,
    /// Position in the world (m).
    position: [f64; 3],
    /// Rotation, world from body, row-major (spatial robots).
    rotation: [f64; 9],
    /// Heading, unwrapped (planar robots).
    yaw: f64,
    /// Pose covariance, 6×6 row-major, world axes.
    pose_covariance: [f64; 36],
    /// The last IMU heading and the offset `yaw − heading` fixed at the first one.
    gyro_heading: Option<(f64, f64)>,
}

/// Index of the yaw-rate component in a planar or spatial body twist.
const fn wz_index(planar: bool) -> usize {
    if planar { 2 } else { 5 }
}

/// Where a body-twist component goes in the 6-vector `[vx, vy, vz, wx, wy, wz]`.
const fn rep103_index(planar: bool, i: usize) -> usize {
    if planar { [0, 1, 5][i] } else { i }
}

/// Median of `v` (sorted in place; insertion sort: a handful of wheels).
fn median(v: &mut [f64]) -> f64 {
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && v[j - 1] > v[j] {
            v.swap(j - 1, j);
            j -= 1;
        }
    }
    let n = v.len();
    if n == 0 {
        0.0
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Solve the symmetric positive (semi)definite `n × n` system `a x = b` in place (`a`
/// row-major, overwritten by its Cholesky factor; `b` by `x`), with a relative ridge of
/// `1e-15` of the largest diagonal entry so an unknown no equation sees stays at zero.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) {
    let top = (0..n).fold(0.0f64, |m, i| m.max(a[i * n + i]));
    let ridge = 1e-15 * top + f64::MIN_POSITIVE;
    for i in 0..n {
        a[i * n + i] += ridge;
    }
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        let d = sqrt(d.max(ridge));
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
}

/// Split `buf` into consecutive slices of the given lengths.
fn take<'a>(buf: &mut &'a mut [f64], n: usize) -> &'a mut [f64] {
    let (head, tail) = core::mem::take(buf).split_at_mut(n);
    *buf = tail;
    head
}

impl Odometry {
    /// An estimator at the pose `[x, y, z, roll, pitch, yaw]` (planar robots use
    /// `x, y, yaw`), with zero covariance (the start pose is known).
    #[must_use]
    pub fn new(config: OdometryConfig, pose: [f64; 6]) -> Self {
        Odometry {
            config,
            position: [pose[0], pose[1], pose[2]],
            rotation: from_rpy([pose[3], pose[4], pose[5]]),
            yaw: pose[5],
            pose_covariance: [0.0; 36],
            gyro_heading: None,
        }
    }

    /// Take `heading` (rad) as the IMU's reading at the current pose: later
    /// [`Gyro::Heading`] readings are relative to it (the offset WPILib keeps).
    pub fn set_gyro_heading(&mut self, heading: f64) {
        self.gyro_heading = Some((heading, self.yaw - heading));
    }

    /// Length of the `f64` workspace an update of `sys` needs.
    #[must_use]
    pub fn workspace_len(sys: &dyn ConstraintSystem) -> usize {
        let d = sys.dims();
        let (m, b, n) = (d.rows, d.body, d.joints);
        let k = b + n;
        m * b + m * n + 2 * n + (m + 1) * k + 3 * (m + 1) + k + k * k + 2 * d.wheels
    }

    /// The planar pose `[x, y, ψ]` (ψ unwrapped).
    #[must_use]
    pub fn pose2(&self) -> [f64; 3] {
        [self.position[0], self.position[1], self.yaw]
    }

    /// The pose `[x, y, z, roll, pitch, yaw]` (for a planar robot roll = pitch = 0 and the
    /// yaw unwrapped; for a spatial one read off the rotation, in (−π, π]).
    #[must_use]
    pub fn pose(&self, planar: bool) -> [f64; 6] {
        let a = if planar {
            [0.0, 0.0, self.yaw]
        } else {
            rpy(&self.rotation)
        };
        [
            self.position[0],
            self.position[1],
            self.position[2],
            a[0],
            a[1],
            a[2],
        ]
    }

    /// The pose covariance, 6×6 row-major (nav_msgs/Odometry `pose.covariance`; world
    /// axes, small-angle orientation errors).
    #[must_use]
    pub fn pose_covariance(&self) -> [f64; 36] {
        self.pose_covariance
    }

    /// One interval: estimate the twist (writing each wheel's slip flag into `slipped`,
    /// wheel order), integrate it, propagate the covariance. `work` is at least
    /// [`Odometry::workspace_len`] long.
    // Index loops over the flat row-major buffers read as the linear algebra they are.
    #[allow(clippy::needless_range_loop)]
    pub fn update(
        &mut self,
        sys: &dyn ConstraintSystem,
        input: &OdometryInput<'_>,
        work: &mut [f64],
        slipped: &mut [bool],
    ) -> Result<OdometryUpdate, OdometryError> {
        let d = sys.dims();
        let planar = sys.planar();
        let (m, b, n) = (d.rows, d.body, d.joints);
        check_len("q0", input.q0.len(), n)?;
        check_len("q1", input.q1.len(), n)?;
        check_len("measured", input.measured.len(), n)?;
        check_len("slipped", slipped.len(), d.wheels)?;
        let need = Self::workspace_len(sys);
        if work.len() < need {
            return Err(DimError {
                argument: "work",
                expected: need,
                got: work.len(),
            }
            .into());
        }
        let dt = input.dt;
        let finite = input.q0.iter().chain(input.q1).all(|x| x.is_finite());
        if !(dt > 0.0 && dt.is_finite() && finite) {
            return Err(OdometryError::NotFinite);
        }
        let mut buf = &mut work[..need];
        let p = take(&mut buf, m * b);
        let qm = take(&mut buf, m * n);
        let mid = take(&mut buf, n);
        let rates = take(&mut buf, n);
        for j in 0..n {
            mid[j] = 0.5 * (input.q0[j] + input.q1[j]);
            rates[j] = (input.q1[j] - input.q0[j]) / dt;
        }
        sys.eval_into(mid, input.gamma, p, qm)?;

        // The IMU's yaw rate over the interval, and whether it replaces the wheels'.
        let wz = wz_index(planar);
        let imu_rate = match input.gyro {
            Gyro::None => None,
            Gyro::YawRate(w) => Some(w),
            Gyro::Heading(h) => match self.gyro_heading {
                Some((last, _)) => Some(wrap_angle(h - last) / dt),
                None => {
                    self.gyro_heading = Some((h, self.yaw - h));
                    None
                }
            },
        };
        if let (Gyro::Heading(h), Some((_, off))) = (input.gyro, self.gyro_heading) {
            self.gyro_heading = Some((h, off));
        }
        if imu_rate.is_some_and(|w| !w.is_finite()) {
            return Err(OdometryError::NotFinite);
        }
        let replace = imu_rate.filter(|_| self.config.gyro == GyroMode::Replace);
        let fuse_sigma = match (imu_rate, self.config.gyro) {
            (Some(_), GyroMode::Fuse { sigma }) => Some(sigma.max(1e-12)),
            _ => None,
        };

        // Unknowns: the body components (less ω_z when the IMU replaces it), then the
        // unmeasured joints' rates. cols[c] = body index (< b) or b + joint.
        let unmeasured = input.measured.iter().filter(|&&x| !x).count();
        let k = b - usize::from(replace.is_some()) + unmeasured;
        let rows = m + usize::from(fuse_sigma.is_some());
        if rows < k {
            return Err(OdometryError::Underdetermined {
                equations: rows,
                unknowns: k,
            });
        }
        let a = take(&mut buf, rows * k);
        let rhs = take(&mut buf, rows);
        let w = take(&mut buf, rows);
        let r = take(&mut buf, rows);
        let x = take(&mut buf, k);
        let nmat = take(&mut buf, k * k);
        let res = take(&mut buf, d.wheels);
        let sorted = take(&mut buf, d.wheels);
        // The column of unknown `c` (body index or b + joint).
        let col_of = |c: usize| -> usize {
            let mut seen = 0;
            for i in 0..b {
                if replace.is_some() && i == wz {
                    continue;
                }
                if seen == c {
                    return i;
                }
                seen += 1;
            }
            for j in 0..n {
                if !input.measured[j] {
                    if seen == c {
                        return b + j;
                    }
                    seen += 1;
                }
            }
            usize::MAX
        };
        for i in 0..m {
            let mut s = 0.0;
            for j in 0..n {
                if input.measured[j] {
                    s += qm[j * m + i] * rates[j];
                }
            }
            if let Some(wi) = replace {
                s -= p[wz * m + i] * wi;
            }
            rhs[i] = s;
            for c in 0..k {
                let col = col_of(c);
                a[i * k + c] = if col < b {
                    p[col * m + i]
                } else {
                    -qm[(col - b) * m + i]
                };
            }
        }
        if let (Some(wi), Some(_)) = (imu_rate, fuse_sigma) {
            for c in 0..k {
                a[m * k + c] = if col_of(c) == wz { 1.0 } else { 0.0 };
            }
            rhs[m] = wi;
        }
        w.fill(1.0);
        let floor = self.config.min_sigma.max(f64::MIN_POSITIVE);
        let mut scale = floor;
        let passes = if self.config.robust {
            1 + self.config.iterations
        } else {
            1
        };
        let st = sys.structure();
        let wheel_rows = st.wheel_rows;
        let mut ls = Ls {
            a,
            rhs,
            w,
            r,
            x,
            nmat,
            res,
            rows,
            k,
            m,
            wheel_rows,
        };
        // A robust start: with enough wheels, the fit that leaves one wheel out and whose
        // wheels then agree best (least median residual). Least squares would spread one
        // slipping wheel over the others and hide it from the scale.
        let mut seed: Option<(usize, f64)> = None;
        if self.config.robust && d.wheels > 2 {
            for out in 0..d.wheels {
                let (r0, r1) = wheel_span(wheel_rows, out, m);
                ls.w[..m].fill(1.0);
                ls.w[r0..r1].fill(0.0);
                if let Some(sg) = fuse_sigma {
                    ls.w[m] = (floor / sg) * (floor / sg);
                }
                if m - (r1 - r0) + usize::from(fuse_sigma.is_some()) < k {
                    continue;
                }
                ls.solve();
                sorted.copy_from_slice(ls.res);
                sorted.swap(out, d.wheels - 1);
                let med = median(&mut sorted[..d.wheels - 1]);
                if seed.is_none_or(|(_, best)| med < best) {
                    seed = Some((out, med));
                }
            }
        }
        ls.w.fill(1.0);
        if let Some((out, _)) = seed {
            // Back to that fit, then weights from its residuals.
            let (r0, r1) = wheel_span(wheel_rows, out, m);
            ls.w[r0..r1].fill(0.0);
            if let Some(sg) = fuse_sigma {
                ls.w[m] = (floor / sg) * (floor / sg);
            }
            ls.solve();
            sorted.copy_from_slice(ls.res);
            scale = (1.4826 * median(sorted)).max(floor);
            ls.huber(self.config.huber_k * scale);
        }
        for pass in 0..passes {
            if let Some(sg) = fuse_sigma {
                ls.w[m] = (scale / sg) * (scale / sg);
            }
            ls.solve();
            sorted.copy_from_slice(ls.res);
            scale = (1.4826 * median(sorted)).max(floor);
            if pass + 1 == passes {
                break;
            }
            ls.huber(self.config.huber_k * scale);
        }
        let Ls {
            a,
            rhs: _,
            w,
            r,
            x,
            nmat,
            res,
            ..
        } = ls;
        let t = self.config.huber_k * scale;
        let mut count = 0;
        for (s, &e) in slipped.iter_mut().zip(res.iter()) {
            *s = self.config.robust && e > t;
            count += usize::from(*s);
        }

        // Twist, and its covariance σ² (Aᵀ W A)⁻¹ with σ² the weighted residual variance.
        let mut twist = [0.0; 6];
        let mut body = [0.0; 6];
        for c in 0..k {
            let col = col_of(c);
            if col < b {
                body[col] = x[c];
            }
        }
        if let Some(wi) = replace {
            body[wz] = wi;
        }
        for (i, &v) in body.iter().enumerate().take(b) {
            twist[rep103_index(planar, i)] = v;
        }
        let wsum: f64 = (0..m).map(|l| w[l] * r[l] * r[l]).sum();
        let dof = rows.saturating_sub(k).max(1) as f64;
        let sigma2 = (wsum / dof).max(floor * floor);
        // Rebuild the normal matrix at the final weights and invert it column by column.
        let mut cov = [0.0; 36];
        for c in 0..k {
            let col = col_of(c);
            if col >= b {
                continue;
            }
            for i in 0..k {
                for j in 0..k {
                    nmat[i * k + j] = (0..rows).map(|l| a[l * k + i] * w[l] * a[l * k + j]).sum();
                }
            }
            x.fill(0.0);
            x[c] = 1.0;
            cholesky_solve(nmat, x, k);
            for c2 in 0..k {
                let col2 = col_of(c2);
                if col2 < b {
                    cov[6 * rep103_index(planar, col) + rep103_index(planar, col2)] =
                        sigma2 * x[c2];
                }
            }
        }
        if let (Some(_), GyroMode::Replace) = (replace, self.config.gyro) {
            // The IMU's own variance is not known in replace mode: the floor.
            let i = rep103_index(planar, wz);
            cov[6 * i + i] = floor * floor;
        }
        for i in 0..6 {
            if planar && matches!(i, 2..=4) {
                cov[6 * i + i] = FIXED_VARIANCE;
            }
        }

        // Integrate, and propagate the pose covariance: δp' = δp − [Δp]× δφ + R δv dt,
        // δφ' = δφ + R δω dt (world-frame errors).
        let r0 = if planar {
            from_rpy([0.0, 0.0, self.yaw])
        } else {
            self.rotation
        };
        let before = self.position;
        if planar {
            let q = se2_exp(self.pose2(), [body[0], body[1], body[2]], dt);
            self.position = [q[0], q[1], self.position[2]];
            self.yaw = q[2];
            if let (GyroMode::Replace, Gyro::Heading(h), Some((_, off))) =
                (self.config.gyro, input.gyro, self.gyro_heading)
            {
                self.yaw = h + off;
            }
            self.rotation = from_rpy([0.0, 0.0, self.yaw]);
        } else {
            let (rot, pos) = se3_exp(self.rotation, self.position, twist, dt);
            self.rotation = rot;
            self.position = pos;
        }
        let dp: [f64; 3] = core::array::from_fn(|i| self.position[i] - before[i]);
        let mut f = [0.0; 36];
        for i in 0..6 {
            f[6 * i + i] = 1.0;
        }
        // −[Δp]× in the position-by-orientation block.
        let cross = [0.0, dp[2], -dp[1], -dp[2], 0.0, dp[0], dp[1], -dp[0], 0.0];
        for i in 0..3 {
            for j in 0..3 {
                f[6 * i + 3 + j] = cross[3 * i + j];
            }
        }
        let mut g = [0.0; 36];
        for blk in 0..2 {
            for i in 0..3 {
                for j in 0..3 {
                    g[6 * (3 * blk + i) + 3 * blk + j] = r0[3 * i + j] * dt;
                }
            }
        }
        let fpf = sandwich(&f, &self.pose_covariance);
        let gcg = sandwich(&g, &cov);
        self.pose_covariance = core::array::from_fn(|i| fpf[i] + gcg[i]);
        if planar {
            for i in 2..=4 {
                for j in 0..6 {
                    self.pose_covariance[6 * i + j] = 0.0;
                    self.pose_covariance[6 * j + i] = 0.0;
                }
            }
        }
        Ok(OdometryUpdate {
            twist,
            twist_covariance: cov,
            scale,
            slipped: count,
        })
    }
}

/// The rows `[r0, r1)` of wheel `i` (consecutive, in wheel order), within `m`.
fn wheel_span(wheel_rows: &[usize], i: usize, m: usize) -> (usize, usize) {
    let r0: usize = wheel_rows.iter().take(i).sum();
    let r1 = r0 + wheel_rows.get(i).copied().unwrap_or(0);
    (r0.min(m), r1.min(m))
}

/// One weighted least-squares problem over borrowed buffers: `A` (`rows × k`, row-major),
/// the right side, the row weights, and the results (solution, residuals, per-wheel
/// residual norms).
struct Ls<'a> {
    a: &'a mut [f64],
    rhs: &'a mut [f64],
    w: &'a mut [f64],
    r: &'a mut [f64],
    x: &'a mut [f64],
    nmat: &'a mut [f64],
    res: &'a mut [f64],
    rows: usize,
    k: usize,
    m: usize,
    wheel_rows: &'a [usize],
}

impl Ls<'_> {
    /// Solve `Aᵀ W A x = Aᵀ W rhs`; residuals `A x − rhs` and each wheel's residual norm.
    fn solve(&mut self) {
        let (rows, k) = (self.rows, self.k);
        for i in 0..k {
            for j in 0..k {
                self.nmat[i * k + j] = (0..rows)
                    .map(|l| self.a[l * k + i] * self.w[l] * self.a[l * k + j])
                    .sum();
            }
            self.x[i] = (0..rows)
                .map(|l| self.a[l * k + i] * self.w[l] * self.rhs[l])
                .sum();
        }
        cholesky_solve(self.nmat, self.x, k);
        for l in 0..rows {
            self.r[l] = (0..k).map(|c| self.a[l * k + c] * self.x[c]).sum::<f64>() - self.rhs[l];
        }
        for (i, e) in self.res.iter_mut().enumerate() {
            let (r0, r1) = wheel_span(self.wheel_rows, i, self.m);
            *e = sqrt(self.r[r0..r1].iter().map(|x| x * x).sum());
        }
    }
    /// Huber weights `min(1, t/e)` per wheel on its rows.
    fn huber(&mut self, t: f64) {
        for (i, &e) in self.res.iter().enumerate() {
            let (r0, r1) = wheel_span(self.wheel_rows, i, self.m);
            let h = if e <= t { 1.0 } else { t / e };
            self.w[r0..r1].fill(h);
        }
    }
}

/// `f c fᵀ` of 6×6 row-major matrices.
fn sandwich(f: &[f64; 36], c: &[f64; 36]) -> [f64; 36] {
    let fc: [f64; 36] =
        core::array::from_fn(|k| (0..6).map(|l| f[6 * (k / 6) + l] * c[6 * l + k % 6]).sum());
    core::array::from_fn(|k| {
        (0..6)
            .map(|l| fc[6 * (k / 6) + l] * f[6 * (k % 6) + l])
            .sum()
    })
}
