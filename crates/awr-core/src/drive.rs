//! The drive layer: what stands between a stream of chassis commands and the joint drives
//! on a real robot. [`DriveLayer::step`] takes the latest timestamped chassis command (a
//! body twist, [`DriveLayer::command`]) and the measured joint state, and produces the
//! joint-rate command of one control period by calling any [`Controller`] (a generated
//! module or the interpreted one), with
//!
//! - chassis limits per twist axis ([`AxisLimits`]: velocity, acceleration, deceleration,
//!   jerk), applied as ros2_controllers' speed limiter applies them (jerk, then
//!   acceleration, then velocity);
//! - joint limits: every joint rate within its `<limit velocity>`
//!   ([`Structure::rate_limits`](crate::Structure)) and every change of rate within the
//!   joint's acceleration limit times the period, each by ONE common factor over all
//!   joints, so the commanded twist keeps its direction (WPILib's `desaturateWheelSpeeds`,
//!   extended to acceleration as a blend from the previous command towards the new one);
//! - a command timeout: a command older than [`DriveConfig::timeout`] is replaced by rest,
//!   which the chassis limits ramp down to within their deceleration (and the posture-joint
//!   rates and null-space vector of Schemes I/II by zeros, within the joint acceleration
//!   limits);
//! - steering that respects its joints: the steered family folds a wheel's angle error
//!   into ±90° (reversing the wheel rather than turning it further); where that target lies
//!   outside the steering joint's own lower/upper limits and the other choice (turning the
//!   wheel round, not reversing it) lies inside, the drive layer takes the other choice.
//!   Joint angles are used unwrapped (a continuous joint has no limits, a revolute joint's
//!   limits may span more than a turn). The steering angle is held when the twist is zero
//!   (no snap to straight ahead) and a wheel still turning is driven at the cosine of its
//!   error (both done by the steered family, kept through the drive layer);
//! - an optional feed-forward: joint rates added to the controller's before the
//!   saturation (a steering-rate feed-forward, say).
//!
//! No allocation: the state lives in fixed-size arrays (`J` is the largest number of
//! joints the layer serves), the matrices of the steering check in a buffer the caller
//! lends ([`DriveLayer::scratch_len`]). `no_std`.

use crate::kernels::steering_error;
use crate::{
    ConstraintSystem, ControlError, Controller, DimError, Dims, Family, StepInput, StepReport,
    Structure, check_len,
};
use core::fmt;

/// Limits of one chassis twist axis (`vx`, `vy`, `wz`, …), each a magnitude;
/// `f64::INFINITY` where there is none. The unit is the axis's (m/s or rad/s, per s, per s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLimits {
    /// Largest speed `|v|`.
    pub max_velocity: f64,
    /// Largest rate of change while the speed grows (or the sign changes).
    pub max_acceleration: f64,
    /// Largest rate of change while the speed falls towards zero.
    pub max_deceleration: f64,
    /// Largest change of the acceleration, in ros2_controllers' convention: between
    /// consecutive periods the velocity change may differ by at most `2 · max_jerk · dt²`.
    pub max_jerk: f64,
}

impl AxisLimits {
    /// No limit at all.
    pub const NONE: AxisLimits = AxisLimits {
        max_velocity: f64::INFINITY,
        max_acceleration: f64::INFINITY,
        max_deceleration: f64::INFINITY,
        max_jerk: f64::INFINITY,
    };

    /// The velocity `v` wanted now, limited given the two previous outputs `v0` (one period
    /// ago) and `v1` (two periods ago) and the period `dt`: jerk, then acceleration and
    /// deceleration, then velocity.
    #[must_use]
    #[inline]
    pub fn limit(&self, v: f64, v0: f64, v1: f64, dt: f64) -> f64 {
        let v = self.limit_jerk(v, v0, v1, dt);
        let v = self.limit_acceleration(v, v0, dt);
        self.limit_velocity(v)
    }

    /// `v` clamped to `±max_velocity`.
    #[must_use]
    #[inline]
    pub fn limit_velocity(&self, v: f64) -> f64 {
        v.clamp(-self.max_velocity, self.max_velocity)
    }

    /// `v` such that the change from `v0` over `dt` respects the deceleration while the
    /// speed falls (`v0` and the change of opposite signs) and the acceleration otherwise.
    #[must_use]
    #[inline]
    pub fn limit_acceleration(&self, v: f64, v0: f64, dt: f64) -> f64 {
        let (acc, dec) = (self.max_acceleration * dt, self.max_deceleration * dt);
        let (lo, hi) = if v0 > 0.0 {
            (-dec, acc)
        } else if v0 < 0.0 {
            (-acc, dec)
        } else {
            (-acc, acc)
        };
        if lo.is_nan() || hi.is_nan() {
            // dt = 0 with an infinite limit: no change allowed only where a limit is finite.
            return if self.max_acceleration.is_finite() || self.max_deceleration.is_finite() {
                v0
            } else {
                v
            };
        }
        v0 + (v - v0).clamp(lo, hi)
    }

    /// `v` such that the velocity change `v − v0` differs from the previous one `v0 − v1`
    /// by at most `2 · max_jerk · dt²`, but never past `v` itself: where keeping the
    /// previous change would overshoot the wanted velocity (a stop at full deceleration),
    /// the result is the wanted velocity. (ros2_controllers' limiter overshoots there and
    /// oscillates about a stop.)
    #[must_use]
    #[inline]
    pub fn limit_jerk(&self, v: f64, v0: f64, v1: f64, dt: f64) -> f64 {
        if !self.max_jerk.is_finite() {
            return v;
        }
        let da = 2.0 * self.max_jerk * dt * dt;
        let dv0 = v0 - v1;
        let limited = v0 + dv0 + ((v - v0) - dv0).clamp(-da, da);
        if (v0 <= v && limited > v) || (v0 >= v && limited < v) {
            v
        } else {
            limited
        }
    }

    /// Whether the limits are valid: none negative or NaN.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        [
            self.max_velocity,
            self.max_acceleration,
            self.max_deceleration,
            self.max_jerk,
        ]
        .iter()
        .all(|x| *x >= 0.0)
    }
}

impl Default for AxisLimits {
    fn default() -> Self {
        AxisLimits::NONE
    }
}

/// What the drive layer is configured with (besides the joint acceleration limits,
/// [`DriveLayer::set_joint_accelerations`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveConfig {
    /// The controller family the layer runs.
    pub family: Family,
    /// Limits per body-twist axis, body order (`[vx, vy, wz]` for planar robots; the
    /// entries past the robot's twist size are ignored).
    pub axes: [AxisLimits; 6],
    /// A command older than this (s) is stale and replaced by rest; `f64::INFINITY` for
    /// none.
    pub timeout: f64,
}

impl DriveConfig {
    /// `family` with no chassis limits and no timeout.
    #[must_use]
    pub const fn new(family: Family) -> DriveConfig {
        DriveConfig {
            family,
            axes: [AxisLimits::NONE; 6],
            timeout: f64::INFINITY,
        }
    }
    /// The same with the limits of axis `i` (body order).
    #[must_use]
    pub const fn with_axis(mut self, i: usize, limits: AxisLimits) -> DriveConfig {
        self.axes[i] = limits;
        self
    }
    /// The same with a command timeout (s).
    #[must_use]
    pub const fn with_timeout(mut self, timeout: f64) -> DriveConfig {
        self.timeout = timeout;
        self
    }
}

/// Why the drive layer refused a configuration or a step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum DriveError {
    /// The robot has more joints than the layer's capacity `J`.
    TooManyJoints {
        /// The robot's joints.
        joints: usize,
        /// The layer's capacity.
        capacity: usize,
    },
    /// A limit is negative or NaN (`what` names it: `axis 0`, `joint 3`, `timeout`).
    BadLimit {
        /// Which limit.
        what: &'static str,
        /// Its index (axis or joint).
        index: usize,
        /// The value.
        value: f64,
    },
    /// The controller step failed.
    Control(ControlError),
}

impl From<ControlError> for DriveError {
    fn from(e: ControlError) -> Self {
        DriveError::Control(e)
    }
}

impl From<DimError> for DriveError {
    fn from(e: DimError) -> Self {
        DriveError::Control(ControlError::Dim(e))
    }
}

impl fmt::Display for DriveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DriveError::TooManyJoints { joints, capacity } => write!(
                f,
                "the robot has {joints} joints, the drive layer room for {capacity}"
            ),
            DriveError::BadLimit { what, index, value } => {
                write!(f, "{what} {index}: limit {value} is negative or NaN")
            }
            DriveError::Control(e) => e.fmt(f),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for DriveError {}

/// What one drive step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveReport {
    /// The twist handed to the controller: the command (or rest, when stale) after the
    /// chassis limits. Entries past the robot's twist size are zero.
    pub twist: [f64; 6],
    /// The command was stale (older than the timeout, or none yet): the layer drove
    /// towards rest.
    pub stale: bool,
    /// Some chassis limit changed the twist.
    pub twist_limited: bool,
    /// The common factor that brought every joint rate within its velocity limit (1 when
    /// none was exceeded).
    pub velocity_scale: f64,
    /// The common fraction of the way from the previous joint-rate command to the new one
    /// that the joint acceleration limits allowed (1 when none bound).
    pub acceleration_scale: f64,
    /// Steering joints whose target the layer moved to the other choice to stay within
    /// their position limits.
    pub steering_unfolded: usize,
    /// The controller's own report.
    pub step: StepReport,
}

/// The drive layer of a robot with at most `J` joints: chassis limits, joint limits,
/// command timeout, steering within the joint limits and feed-forward around any
/// [`Controller`] (see the module documentation). Owns its state, allocates nothing.
#[derive(Debug, Clone)]
pub struct DriveLayer<const J: usize> {
    config: DriveConfig,
    body: usize,
    joints: usize,
    rows: usize,
    joint_accel: [f64; J],
    /// The latest command and its time (NaN: none yet).
    target: [f64; 6],
    target_t: f64,
    /// The limited twist one and two periods ago.
    v0: [f64; 6],
    v1: [f64; 6],
    /// Time of the previous step (NaN: none yet).
    t_last: f64,
    /// The previous joint-rate command.
    rates: [f64; J],
    /// Axes whose limits are all infinite: the limiter is skipped there.
    free_axes: [bool; 6],
    /// The robot's joint-rate limits and actuated joints, copied from its
    /// [`Structure`] at the first step (`joint_limits_read`), so the passes of every step
    /// run over the layer's own arrays.
    rate_limits: [f64; J],
    actuated: [bool; J],
    /// The family is the steered one and some steering joint has position limits.
    steer_check: bool,
    joint_limits_read: bool,
}

impl<const J: usize> DriveLayer<J> {
    /// A layer for a robot of sizes `dims` (of its `ConstraintSystem`), at rest, with no
    /// joint acceleration limits. Refuses more joints than `J` and invalid limits.
    pub fn new(dims: Dims, config: DriveConfig) -> Result<Self, DriveError> {
        if dims.joints > J {
            return Err(DriveError::TooManyJoints {
                joints: dims.joints,
                capacity: J,
            });
        }
        for (i, a) in config.axes.iter().enumerate() {
            if !a.is_valid() {
                let value = [
                    a.max_velocity,
                    a.max_acceleration,
                    a.max_deceleration,
                    a.max_jerk,
                ]
                .into_iter()
                .find(|x| x.is_nan() || *x < 0.0)
                .unwrap_or(f64::NAN);
                return Err(DriveError::BadLimit {
                    what: "axis",
                    index: i,
                    value,
                });
            }
        }
        if config.timeout.is_nan() || config.timeout < 0.0 {
            return Err(DriveError::BadLimit {
                what: "timeout",
                index: 0,
                value: config.timeout,
            });
        }
        Ok(DriveLayer {
            config,
            body: dims.body.min(6),
            joints: dims.joints,
            rows: dims.rows,
            joint_accel: [f64::INFINITY; J],
            target: [0.0; 6],
            target_t: f64::NAN,
            v0: [0.0; 6],
            v1: [0.0; 6],
            t_last: f64::NAN,
            rates: [0.0; J],
            free_axes: config.axes.map(|a| a == AxisLimits::NONE),
            rate_limits: [f64::INFINITY; J],
            actuated: [false; J],
            steer_check: false,
            joint_limits_read: false,
        })
    }

    /// The layer's configuration.
    #[must_use]
    pub fn config(&self) -> &DriveConfig {
        &self.config
    }

    /// Acceleration limit of every joint (rad/s² or m/s², one per joint;
    /// `f64::INFINITY` for none).
    pub fn set_joint_accelerations(&mut self, limits: &[f64]) -> Result<(), DriveError> {
        check_len("joint accelerations", limits.len(), self.joints)?;
        if let Some((index, &value)) = limits
            .iter()
            .enumerate()
            .find(|(_, x)| x.is_nan() || **x < 0.0)
        {
            return Err(DriveError::BadLimit {
                what: "joint",
                index,
                value,
            });
        }
        self.joint_accel[..self.joints].copy_from_slice(limits);
        Ok(())
    }

    /// Length of the scratch buffer [`DriveLayer::step`] needs: room for `P` and `Q` when
    /// some steering joint has position limits (the steering check evaluates them), else 0.
    #[must_use]
    pub fn scratch_len(&self, sys: &dyn ConstraintSystem) -> usize {
        self.scratch_len_of(&sys.structure())
    }

    /// [`DriveLayer::scratch_len`] of a robot of structure `st`.
    fn scratch_len_of(&self, st: &Structure<'_>) -> usize {
        let limited = st.steering.iter().any(|s| {
            st.lower_limits.get(s.joint).is_some_and(|l| l.is_finite())
                || st.upper_limits.get(s.joint).is_some_and(|u| u.is_finite())
        });
        if limited && self.config.family == Family::Steered {
            self.rows * (self.body + self.joints)
        } else {
            0
        }
    }

    /// A chassis command: body twist `twist` (body frame, one entry per twist component)
    /// wanted from time `t` (s) on.
    pub fn command(&mut self, t: f64, twist: &[f64]) -> Result<(), DimError> {
        check_len("twist", twist.len(), self.body)?;
        self.target[..self.body].copy_from_slice(twist);
        self.target_t = t;
        Ok(())
    }

    /// The previous joint-rate command (one per joint).
    #[must_use]
    pub fn rates(&self) -> &[f64] {
        &self.rates[..self.joints]
    }

    /// One control period at time `t` (s): `input` carries the measured state (`q`,
    /// `gamma`) and what the family reads besides the twist (`eta_dot`, `z`, `k_steer`);
    /// its `xdot` is ignored (the layer hands the controller the limited command).
    /// `feedforward` is empty or one joint rate per joint, added to the actuated joints
    /// before the saturation. `scratch` has at least [`DriveLayer::scratch_len`] entries.
    /// Writes the joint-rate command into `out` (one per joint). The first step, and a step
    /// at the time of the previous one, have a zero period: the twist and the rates stay
    /// where they were wherever a rate-of-change limit is finite. The joint-rate limits,
    /// the actuated joints and whether a steering joint has position limits are read from
    /// `sys` at the first step and kept: a layer serves the one robot it was made for.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        t: f64,
        controller: &dyn Controller,
        sys: &dyn ConstraintSystem,
        input: &StepInput<'_>,
        feedforward: &[f64],
        scratch: &mut [f64],
        out: &mut [f64],
    ) -> Result<DriveReport, DriveError> {
        let (nb, n) = (self.body, self.joints);
        check_len("out", out.len(), n)?;
        let with_feedforward = !feedforward.is_empty();
        if with_feedforward {
            check_len("feedforward", feedforward.len(), n)?;
        }
        if !self.joint_limits_read {
            self.read_joint_limits(&sys.structure());
        }
        let dt = if self.t_last.is_nan() {
            0.0
        } else {
            (t - self.t_last).max(0.0)
        };
        self.t_last = t;
        // Chassis: the command, or rest when stale, through the axis limits (skipped on
        // axes with none). (No command yet: the age is NaN, so stale.)
        let fresh = (t - self.target_t) <= self.config.timeout;
        let stale = !fresh;
        let mut twist = [0.0; 6];
        let mut twist_limited = false;
        let axes = twist
            .iter_mut()
            .zip(self.config.axes.iter().zip(&self.free_axes))
            .zip(self.v0.iter_mut().zip(&mut self.v1))
            .zip(&self.target)
            .take(nb);
        for (((v, (limits, &free)), (v0, v1)), &target) in axes {
            let want = if stale || !target.is_finite() {
                0.0
            } else {
                target
            };
            *v = if free {
                want
            } else {
                limits.limit(want, *v0, *v1, dt)
            };
            twist_limited |= *v != want;
            *v1 = *v0;
            *v0 = *v;
        }
        // The chassis acceleration for the steering feed-forward (`input.xddot`, when
        // given) is the caller's while the command passes unchanged; once the limits or the
        // timeout change the twist, it is the rate of the twist this layer commands (the
        // caller's would steer the wheels for a motion the layer does not command).
        let mut accel = [0.0; 6];
        let own_accel = !input.xddot.is_empty() && (stale || twist_limited);
        if own_accel && dt > 0.0 {
            for (i, a) in accel.iter_mut().enumerate().take(nb) {
                *a = (self.v0[i] - self.v1[i]) / dt;
            }
        }
        let xddot = if own_accel { &accel[..nb] } else { input.xddot };
        // Stale: the posture-joint rates and the null-space vector stop too.
        let zeros;
        let step_input = if stale {
            zeros = [0.0; J];
            StepInput {
                xdot: &twist[..nb],
                xddot,
                eta_dot: &zeros[..input.eta_dot.len().min(J)],
                z: &zeros[..input.z.len().min(J)],
                ..*input
            }
        } else {
            StepInput {
                xdot: &twist[..nb],
                xddot,
                ..*input
            }
        };
        let step = controller.step_into(self.config.family, &step_input, out)?;
        let steering_unfolded = if self.steer_check {
            let st = sys.structure();
            self.steer_within_limits(sys, &st, &step_input, step.scale, scratch, out)?
        } else {
            0
        };
        // The feed-forward on the actuated joints and the common factor of the joint
        // velocity limits (the twist keeps its direction) in one pass.
        let mut velocity_scale: f64 = 1.0;
        let mut finite = true;
        let joints = out
            .iter_mut()
            .zip(&self.rate_limits[..n])
            .zip(&self.actuated[..n]);
        if with_feedforward {
            for (((r, &l), &a), f) in joints.zip(feedforward) {
                if a {
                    *r += f;
                }
                finite &= r.is_finite();
                if r.abs() > l {
                    velocity_scale = smaller(velocity_scale, l / r.abs());
                }
            }
        } else {
            for ((r, &l), _) in joints {
                finite &= r.is_finite();
                if r.abs() > l {
                    velocity_scale = smaller(velocity_scale, l / r.abs());
                }
            }
        }
        if !finite {
            out.iter_mut().for_each(|x| *x = 0.0);
            velocity_scale = 1.0;
        }
        // The velocity factor applied and the joint acceleration limits' common fraction of
        // the way from the previous command found in one pass (both commands within the
        // velocity limits, so every blend is too); then the blend.
        let mut acceleration_scale: f64 = 1.0;
        let previous = self.rates[..n].iter().zip(&self.joint_accel[..n]);
        for (r, (r0, a)) in out.iter_mut().zip(previous) {
            if velocity_scale < 1.0 {
                *r *= velocity_scale;
            }
            let (change, room) = ((*r - r0).abs(), a * dt);
            if change > room {
                acceleration_scale = smaller(acceleration_scale, room / change);
            }
        }
        if acceleration_scale < 1.0 {
            for (r, r0) in out.iter_mut().zip(&mut self.rates[..n]) {
                *r = *r0 + acceleration_scale * (*r - *r0);
                *r0 = *r;
            }
        } else {
            self.rates[..n].copy_from_slice(out);
        }
        Ok(DriveReport {
            twist,
            stale,
            twist_limited,
            velocity_scale,
            acceleration_scale,
            steering_unfolded,
            step,
        })
    }

    /// Copies the robot's joint-rate limits and actuated joints from its structure `st`
    /// (once, at the first step) and whether the steering check has anything to check.
    fn read_joint_limits(&mut self, st: &Structure<'_>) {
        let n = self.joints;
        for (i, (l, a)) in self.rate_limits[..n]
            .iter_mut()
            .zip(&mut self.actuated[..n])
            .enumerate()
        {
            *l = st.rate_limits.get(i).copied().unwrap_or(f64::INFINITY);
            *a = st.actuated.get(i).copied().unwrap_or(false);
        }
        self.steer_check = self.scratch_len_of(st) > 0;
        self.joint_limits_read = true;
    }

    /// The steering joints with position limits: where the family's target (the wheel
    /// reversed rather than turned past 90°) lies outside the joint's limits and the other
    /// choice inside, aim at the other choice (at the family's gain and scale). Returns how
    /// many joints were so re-aimed.
    fn steer_within_limits(
        &self,
        sys: &dyn ConstraintSystem,
        st: &Structure<'_>,
        input: &StepInput<'_>,
        scale: f64,
        scratch: &mut [f64],
        out: &mut [f64],
    ) -> Result<usize, DriveError> {
        let need = self.scratch_len_of(st);
        if need == 0 {
            return Ok(0);
        }
        check_len("scratch", scratch.len().min(need), need)?;
        let (nr, nb) = (self.rows, self.body);
        let (p, rest) = scratch.split_at_mut(nr * nb);
        sys.eval_into(input.q, input.gamma, p, &mut rest[..nr * self.joints])?;
        // Row i of P·Ẋ (P column-major).
        let row = |i: usize| -> f64 { (0..nb).map(|c| p[c * nr + i] * input.xdot[c]).sum() };
        let mut unfolded = 0;
        let mut k = 0;
        while k < st.steering.len() {
            let (joint, sign) = (st.steering[k].joint, st.steering[k].sign);
            let (mut tx, mut ty) = (0.0, 0.0);
            while k < st.steering.len() && st.steering[k].joint == joint {
                let [x, y] = st.steering[k].rows;
                tx += row(x);
                ty += row(y);
                k += 1;
            }
            let lo = st
                .lower_limits
                .get(joint)
                .copied()
                .unwrap_or(f64::NEG_INFINITY);
            let up = st.upper_limits.get(joint).copied().unwrap_or(f64::INFINITY);
            let delta = sign * steering_error(tx, ty);
            let Some(&q) = input.q.get(joint) else {
                continue;
            };
            let target = q + delta;
            if delta == 0.0 || (lo..=up).contains(&target) {
                continue;
            }
            let other = target - core::f64::consts::PI * delta.signum();
            if (lo..=up).contains(&other) {
                out[joint] = input.k_steer * (other - q) * scale;
                unfolded += 1;
            }
        }
        Ok(unfolded)
    }
}

/// The smaller of `a` and `b`, two numbers (never NaN: a limit over a larger magnitude):
/// a plain compare, not `f64::min`'s NaN handling (7 instructions per joint).
#[inline(always)]
fn smaller(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::finish_step_actuated;
    use crate::{Steering, Structure, WheelKind};

    const R: f64 = 0.1;

    /// The naming methods of a planar test system called `$name`.
    macro_rules! names {
        ($name:literal) => {
            fn name(&self) -> &str {
                $name
            }
            fn planar(&self) -> bool {
                true
            }
            fn body_name(&self, _: usize) -> &str {
                "v"
            }
            fn row_name(&self, _: usize) -> &str {
                "r"
            }
            fn joint_name(&self, _: usize) -> &str {
                "j"
            }
            fn wheel_name(&self, _: usize) -> &str {
                "w"
            }
        };
    }

    /// One centred steerable wheel at the body origin (joint 0 steers, joint 1 drives,
    /// wheel radius `R`), with the steered family's law: the steering joint towards the
    /// wheel's contact velocity at `k_steer`, folded into ±90°; the drive joint at the
    /// current steering (the cosine of the error). `lower`/`upper` are the steering joint's
    /// limits. The steered family's law is written here as the generated modules and the
    /// generic controller implement it.
    struct Wheel {
        limits: [f64; 2],
        lower: [f64; 2],
        upper: [f64; 2],
        actuated: [bool; 2],
    }

    const STEERING: [Steering; 1] = [Steering {
        joint: 0,
        sign: 1.0,
        rows: [0, 1],
    }];

    impl Wheel {
        fn new(lower: f64, upper: f64) -> Wheel {
            Wheel {
                limits: [f64::INFINITY; 2],
                lower: [lower, f64::NEG_INFINITY],
                upper: [upper, f64::INFINITY],
                actuated: [true; 2],
            }
        }
        fn contact(q: &[f64], xdot: &[f64]) -> (f64, f64) {
            let (s, c) = libm::sincos(q[0]);
            (c * xdot[0] + s * xdot[1], -s * xdot[0] + c * xdot[1])
        }
    }

    impl ConstraintSystem for Wheel {
        names!("wheel");
        fn dims(&self) -> Dims {
            Dims {
                rows: 2,
                body: 3,
                joints: 2,
                wheels: 1,
            }
        }
        fn structure(&self) -> Structure<'_> {
            Structure {
                wheel_kinds: &[WheelKind::Conventional],
                wheel_rows: &[2],
                group_rows: &[0, 1],
                group_row_ends: &[2],
                group_cols: &[0, 1],
                group_col_ends: &[2],
                posture: &[],
                rate_limits: &self.limits,
                lower_limits: &self.lower,
                upper_limits: &self.upper,
                actuated: &self.actuated,
                families: &[Family::Steered],
                steering: &STEERING,
            }
        }
        fn eval_into(
            &self,
            q: &[f64],
            _: &[f64],
            p: &mut [f64],
            qm: &mut [f64],
        ) -> Result<(), DimError> {
            let (s, c) = libm::sincos(q[0]);
            // P column-major (2 × 3): rows [c, s, 0], [−s, c, 0].
            p.copy_from_slice(&[c, -s, s, c, 0.0, 0.0]);
            qm.copy_from_slice(&[0.0, 0.0, R, 0.0]);
            Ok(())
        }
        fn eval_dot_into(
            &self,
            q: &[f64],
            _: &[f64],
            qdot: &[f64],
            _: &[f64],
            pdot: &mut [f64],
            qmdot: &mut [f64],
        ) -> Result<(), DimError> {
            // d/dt of P above (the steering angle q₀ turns it); Q is constant.
            let (s, c) = libm::sincos(q[0]);
            let w = qdot[0];
            pdot.copy_from_slice(&[-s * w, -c * w, c * w, -s * w, 0.0, 0.0]);
            qmdot.fill(0.0);
            Ok(())
        }
    }

    impl Controller for Wheel {
        fn step_into(
            &self,
            _: Family,
            input: &StepInput<'_>,
            out: &mut [f64],
        ) -> Result<StepReport, ControlError> {
            let (tx, ty) = Wheel::contact(input.q, input.xdot);
            out[0] = input.k_steer * steering_error(tx, ty);
            out[1] = tx / R;
            Ok(finish_step_actuated(
                out,
                &self.limits,
                &self.actuated,
                StepReport::default(),
            ))
        }
    }

    /// Three joints whose rates are a fixed linear map of the twist (`q̇ = M Ẋ`), with rate
    /// limits: for the saturation tests.
    struct Linear {
        limits: [f64; 3],
    }
    const M: [[f64; 3]; 3] = [[10.0, 0.0, 2.0], [10.0, 0.0, -2.0], [0.0, 5.0, 1.0]];

    impl ConstraintSystem for Linear {
        names!("linear");
        fn dims(&self) -> Dims {
            Dims {
                rows: 3,
                body: 3,
                joints: 3,
                wheels: 3,
            }
        }
        fn structure(&self) -> Structure<'_> {
            Structure {
                wheel_kinds: &[WheelKind::Swedish; 3],
                wheel_rows: &[1, 1, 1],
                group_rows: &[0, 1, 2],
                group_row_ends: &[3],
                group_cols: &[0, 1, 2],
                group_col_ends: &[3],
                posture: &[],
                rate_limits: &self.limits,
                lower_limits: &[f64::NEG_INFINITY; 3],
                upper_limits: &[f64::INFINITY; 3],
                actuated: &[true; 3],
                families: &[Family::Inverse],
                steering: &[],
            }
        }
        fn eval_into(
            &self,
            _: &[f64],
            _: &[f64],
            _: &mut [f64],
            _: &mut [f64],
        ) -> Result<(), DimError> {
            Ok(())
        }
        fn eval_dot_into(
            &self,
            _: &[f64],
            _: &[f64],
            _: &[f64],
            _: &[f64],
            pdot: &mut [f64],
            qmdot: &mut [f64],
        ) -> Result<(), DimError> {
            // Constant matrices.
            pdot.fill(0.0);
            qmdot.fill(0.0);
            Ok(())
        }
    }

    impl Controller for Linear {
        fn step_into(
            &self,
            _: Family,
            input: &StepInput<'_>,
            out: &mut [f64],
        ) -> Result<StepReport, ControlError> {
            for (o, m) in out.iter_mut().zip(M) {
                *o = (0..3).map(|c| m[c] * input.xdot[c]).sum();
            }
            // Joint 2 as a posture joint of Scheme I.
            out[2] += input.eta_dot.first().copied().unwrap_or(0.0);
            Ok(StepReport::default())
        }
    }

    fn linear(limits: [f64; 3], config: DriveConfig) -> (Linear, DriveLayer<4>) {
        let sys = Linear { limits };
        let layer = DriveLayer::new(sys.dims(), config).unwrap();
        (sys, layer)
    }

    fn axis(v: f64, a: f64, d: f64, j: f64) -> AxisLimits {
        AxisLimits {
            max_velocity: v,
            max_acceleration: a,
            max_deceleration: d,
            max_jerk: j,
        }
    }

    // ros2_controllers' speed limiter, its test numbers (control_toolbox
    // test/speed_limiter.cpp: a limiter with velocity 1, acceleration 1, deceleration 3,
    // jerk 5, dt = 0.5). The numbers are carried over; what `min_*` means there (a least
    // speed, not the reverse limit) is not: awr's limits are magnitudes.

    #[test]
    fn speed_limiter_velocity_as_control_toolbox_test_velocity_limits() {
        let l = axis(1.0, 1.0, 3.0, 5.0);
        assert_eq!(l.limit_velocity(10.0), 1.0);
        assert_eq!(l.limit_velocity(-10.0), -1.0);
        // limit(): acceleration binds first, 1.0 m/s² · 0.5 s.
        assert_eq!(l.limit(10.0, 0.0, 0.0, 0.5), 0.5);
        assert_eq!(l.limit(-10.0, 0.0, 0.0, 0.5), -0.5);
        assert_eq!(AxisLimits::NONE.limit(10.0, 0.0, 0.0, 0.5), 10.0);
    }

    #[test]
    fn speed_limiter_acceleration_and_deceleration_as_control_toolbox_tests() {
        let l = axis(f64::INFINITY, 1.0, 3.0, 5.0);
        // testAccelerationLimits: 10 from rest at 1 m/s² over 0.5 s.
        assert_eq!(l.limit_acceleration(10.0, 0.0, 0.5), 0.5);
        assert_eq!(l.limit_acceleration(-10.0, 0.0, 0.5), -0.5);
        // testDecelerationLimits: 0 from ±10 at 3 m/s² over 0.5 s is ±8.5.
        assert_eq!(l.limit_acceleration(0.0, 10.0, 0.5), 8.5);
        assert_eq!(l.limit_acceleration(0.0, -10.0, 0.5), -8.5);
        assert_eq!(l.limit(0.0, 10.0, 10.0, 0.5), 8.5);
        assert_eq!(l.limit(0.0, -10.0, -10.0, 0.5), -8.5);
        // The deceleration limit is not the acceleration limit (which would give 9.5).
        let sym = axis(f64::INFINITY, 1.0, 1.0, f64::INFINITY);
        assert_eq!(sym.limit_acceleration(0.0, 10.0, 0.5), 9.5);
    }

    #[test]
    fn speed_limiter_jerk_as_control_toolbox_test_jerk_limits() {
        let l = axis(f64::INFINITY, f64::INFINITY, f64::INFINITY, 5.0);
        // 5 m/s³ · 2 · 0.5 s · 0.5 s = 2.5.
        assert_eq!(l.limit_jerk(10.0, 0.0, 0.0, 0.5), 2.5);
        assert_eq!(l.limit_jerk(-10.0, 0.0, 0.0, 0.5), -2.5);
        assert_eq!(l.limit(10.0, 0.0, 0.0, 0.5), 2.5);
        // Never past the wanted velocity: braking at 1 per period, 0.3 left to go.
        assert_eq!(l.limit_jerk(0.0, 0.3, 1.3, 0.1), 0.0);
        // With acceleration 1 as well, acceleration binds (0.5).
        assert_eq!(
            axis(f64::INFINITY, 1.0, 3.0, 5.0).limit(10.0, 0.0, 0.0, 0.5),
            0.5
        );
    }

    #[test]
    fn bad_limits_are_refused() {
        let sys = Linear { limits: [1.0; 3] };
        let c = DriveConfig::new(Family::Inverse).with_axis(1, axis(-1.0, 1.0, 1.0, 1.0));
        assert!(matches!(
            DriveLayer::<4>::new(sys.dims(), c),
            Err(DriveError::BadLimit { index: 1, .. })
        ));
        let c = DriveConfig::new(Family::Inverse).with_timeout(f64::NAN);
        assert!(DriveLayer::<4>::new(sys.dims(), c).is_err());
        assert!(matches!(
            DriveLayer::<2>::new(sys.dims(), DriveConfig::new(Family::Inverse)),
            Err(DriveError::TooManyJoints {
                joints: 3,
                capacity: 2
            })
        ));
        let mut l = DriveLayer::<4>::new(sys.dims(), DriveConfig::new(Family::Inverse)).unwrap();
        assert!(l.set_joint_accelerations(&[1.0, f64::NAN, 1.0]).is_err());
        assert!(l.set_joint_accelerations(&[1.0]).is_err());
    }

    /// Steps `layer` at `dt` from `t0` to `t1` (exclusive), commanding `cmd` while `t <
    /// until`; returns the twists handed to the controller.
    #[allow(clippy::too_many_arguments)]
    fn run<S: ConstraintSystem + Controller>(
        layer: &mut DriveLayer<4>,
        sys: &S,
        q: &[f64],
        cmd: [f64; 3],
        until: f64,
        steps: usize,
        dt: f64,
        out: &mut [f64],
    ) -> std::vec::Vec<[f64; 6]> {
        let mut twists = std::vec::Vec::new();
        for k in 0..steps {
            let t = k as f64 * dt;
            if t < until {
                layer.command(t, &cmd).unwrap();
            }
            let input = StepInput::new(q, &[], &[0.0; 3]);
            let r = layer.step(t, sys, sys, &input, &[], &mut [], out).unwrap();
            twists.push(r.twist);
        }
        twists
    }

    #[test]
    fn chassis_acceleration_limit_ramps_the_twist_up() {
        let c = DriveConfig::new(Family::Inverse).with_axis(0, axis(1.0, 2.0, 4.0, f64::INFINITY));
        let (sys, mut layer) = linear([f64::INFINITY; 3], c);
        let mut out = [0.0; 3];
        let tw = run(
            &mut layer,
            &sys,
            &[0.0; 3],
            [5.0, 0.0, 0.0],
            1.0,
            60,
            0.01,
            &mut out,
        );
        // 2 m/s² · 0.01 s per period, then the velocity limit 1.
        assert!((tw[10][0] - 0.2).abs() < 1e-12, "{}", tw[10][0]);
        assert_eq!(tw[59][0], 1.0);
        assert_eq!(out[0], 10.0);
    }

    #[test]
    fn a_stale_command_ramps_to_rest_within_the_deceleration() {
        let (dec, timeout, dt) = (4.0, 0.05, 0.01);
        let c = DriveConfig::new(Family::Inverse)
            .with_axis(0, axis(f64::INFINITY, 100.0, dec, f64::INFINITY))
            .with_timeout(timeout);
        let (sys, mut layer) = linear([f64::INFINITY; 3], c);
        let mut out = [0.0; 3];
        let until = 0.5;
        let tw = run(
            &mut layer,
            &sys,
            &[0.0; 3],
            [1.0, 0.0, 0.0],
            until,
            100,
            dt,
            &mut out,
        );
        // Moving at 1 m/s until the last command (t < 0.5) plus the timeout …
        assert_eq!(tw[53][0], 1.0);
        // … then slowing at no more than `dec`, at rest after 1/dec s more.
        for w in tw.windows(2) {
            assert!(w[0][0] - w[1][0] <= dec * dt + 1e-12);
        }
        let rest = ((until - dt + timeout + 1.0 / dec) / dt).ceil() as usize + 1;
        assert_eq!(
            tw[rest][0],
            0.0,
            "at rest by step {rest}: {:?}",
            &tw[rest - 3..=rest]
        );
        assert!(tw[rest - 3][0] > 0.0);
        assert_eq!(out, [0.0; 3]);
    }

    #[test]
    fn the_feedforward_acceleration_is_the_commanded_twists_rate_once_it_is_limited() {
        // A controller that records the chassis acceleration it is handed.
        struct Recorder<'a>(&'a Linear, core::cell::Cell<f64>);
        impl Controller for Recorder<'_> {
            fn step_into(
                &self,
                family: Family,
                input: &StepInput<'_>,
                out: &mut [f64],
            ) -> Result<StepReport, ControlError> {
                self.1.set(input.xddot.first().copied().unwrap_or(f64::NAN));
                self.0.step_into(family, input, out)
            }
        }
        let (dec, dt) = (4.0, 0.01);
        let c = DriveConfig::new(Family::Inverse)
            .with_axis(0, axis(f64::INFINITY, 100.0, dec, f64::INFINITY))
            .with_timeout(0.05);
        let (sys, mut layer) = linear([f64::INFINITY; 3], c);
        let rec = Recorder(&sys, core::cell::Cell::new(0.0));
        let (q, xddot, mut out) = ([0.0; 3], [7.0, 0.0, 0.0], [0.0; 3]);
        let input = StepInput {
            xddot: &xddot,
            ..StepInput::new(&q, &[], &[0.0; 3])
        };
        for k in 0..=20 {
            let t = f64::from(k) * dt;
            layer.command(t, &[1.0, 0.0, 0.0]).unwrap();
            layer
                .step(t, &rec, &sys, &input, &[], &mut [], &mut out)
                .unwrap();
        }
        // The command passes unchanged: the caller's acceleration.
        assert_eq!(rec.1.get(), 7.0);
        // Stale, slowing at the deceleration limit: the rate of the twist the layer commands.
        for k in 21..=40 {
            layer
                .step(
                    f64::from(k) * dt,
                    &rec,
                    &sys,
                    &input,
                    &[],
                    &mut [],
                    &mut out,
                )
                .unwrap();
        }
        assert!((rec.1.get() + dec).abs() < 1e-9, "{}", rec.1.get());
    }

    #[test]
    fn a_stale_command_stops_the_posture_joints_too() {
        let c = DriveConfig::new(Family::Scheme1).with_timeout(0.1);
        let (sys, mut layer) = linear([f64::INFINITY; 3], c);
        let mut out = [0.0; 3];
        let q = [0.0; 3];
        let input = StepInput::new(&q, &[], &[0.0; 3]).with_eta_dot(&[2.0]);
        layer.command(0.0, &[0.0; 3]).unwrap();
        layer
            .step(0.05, &sys, &sys, &input, &[], &mut [], &mut out)
            .unwrap();
        assert_eq!(out[2], 2.0);
        let r = layer
            .step(0.2, &sys, &sys, &input, &[], &mut [], &mut out)
            .unwrap();
        assert!(r.stale);
        assert_eq!(out[2], 0.0);
    }

    #[test]
    fn an_axis_without_limits_passes_the_command_bit_for_bit() {
        // vx has limits, vy and wz none: vy's command passes as it is, even where the
        // limiter's `v0 + (v − v0)` would round (1 − 1e17 + 1e17 is 0, not 1).
        let c = DriveConfig::new(Family::Inverse).with_axis(0, axis(1.0, 2.0, 4.0, 8.0));
        let (sys, mut layer) = linear([f64::INFINITY; 3], c);
        let mut out = [0.0; 3];
        let input = StepInput::new(&[0.0; 3], &[], &[0.0; 3]);
        for (k, vy) in [1e17, 1.0, 0.3].into_iter().enumerate() {
            let t = k as f64 * 0.01;
            layer.command(t, &[0.0, vy, 0.1]).unwrap();
            let r = layer
                .step(t, &sys, &sys, &input, &[], &mut [], &mut out)
                .unwrap();
            assert_eq!(r.twist[1..3], [vy, 0.1], "step {k}");
            assert!(!r.twist_limited, "step {k}");
        }
    }

    #[test]
    fn joint_velocity_saturation_keeps_the_twist_direction() {
        let (sys, mut layer) = linear([5.0, 5.0, 5.0], DriveConfig::new(Family::Inverse));
        let mut out = [0.0; 3];
        layer.command(0.0, &[1.0, 0.2, 0.5]).unwrap();
        let input = StepInput::new(&[0.0; 3], &[], &[0.0; 3]);
        let r = layer
            .step(0.0, &sys, &sys, &input, &[], &mut [], &mut out)
            .unwrap();
        // Unlimited: [11, 9, 1.5]; one factor 5/11 for all.
        let want = [11.0, 9.0, 1.5].map(|x| x * 5.0 / 11.0);
        for (o, w) in out.iter().zip(want) {
            assert!((o - w).abs() < 1e-12, "{out:?}");
        }
        assert!((r.velocity_scale - 5.0 / 11.0).abs() < 1e-15);
    }

    #[test]
    fn joint_acceleration_saturation_is_one_common_fraction() {
        let (sys, mut layer) = linear([f64::INFINITY; 3], DriveConfig::new(Family::Inverse));
        layer
            .set_joint_accelerations(&[100.0, 100.0, 10.0])
            .unwrap();
        let mut out = [0.0; 3];
        let input = StepInput::new(&[0.0; 3], &[], &[0.0; 3]);
        // At rest first (t = 0), then the command at t = 0.01.
        layer
            .step(0.0, &sys, &sys, &input, &[], &mut [], &mut out)
            .unwrap();
        layer.command(0.01, &[1.0, 0.2, 0.5]).unwrap();
        let r = layer
            .step(0.01, &sys, &sys, &input, &[], &mut [], &mut out)
            .unwrap();
        // Wanted [11, 9, 1.5]; joint 0 may change by 1, joint 2 by 0.1: the fraction 1/15.
        let f = (10.0 * 0.01) / 1.5;
        assert!((r.acceleration_scale - f).abs() < 1e-12);
        for (o, w) in out.iter().zip([11.0, 9.0, 1.5]) {
            assert!((o - w * f).abs() < 1e-12, "{out:?}");
        }
        assert_eq!(layer.rates(), &out);
    }

    #[test]
    fn feedforward_is_added_before_the_saturation() {
        let (sys, mut layer) = linear(
            [f64::INFINITY, f64::INFINITY, 2.0],
            DriveConfig::new(Family::Inverse),
        );
        let mut out = [0.0; 3];
        layer.command(0.0, &[0.1, 0.0, 0.0]).unwrap();
        let input = StepInput::new(&[0.0; 3], &[], &[0.0; 3]);
        layer
            .step(0.0, &sys, &sys, &input, &[0.5, 0.0, 0.0], &mut [], &mut out)
            .unwrap();
        assert_eq!(out, [1.5, 1.0, 0.0]);
        // Feed-forward past a limit is scaled with everything else.
        layer
            .step(0.0, &sys, &sys, &input, &[0.0, 0.0, 4.0], &mut [], &mut out)
            .unwrap();
        assert_eq!(out, [0.5, 0.5, 2.0]);
        assert!(
            layer
                .step(0.0, &sys, &sys, &input, &[1.0], &mut [], &mut out)
                .is_err()
        );
    }

    fn wheel_step(wheel: &Wheel, beta: f64, xdot: [f64; 3]) -> ([f64; 2], DriveReport) {
        let mut layer =
            DriveLayer::<4>::new(wheel.dims(), DriveConfig::new(Family::Steered)).unwrap();
        let mut scratch = [0.0; 16];
        assert!(layer.scratch_len(wheel) <= scratch.len());
        let mut out = [0.0; 2];
        layer.command(0.0, &xdot).unwrap();
        let q = [beta, 0.0];
        let input = StepInput::new(&q, &[], &[0.0; 3]);
        let r = layer
            .step(0.0, wheel, wheel, &input, &[], &mut scratch, &mut out)
            .unwrap();
        (out, r)
    }

    #[test]
    fn steering_takes_the_other_way_when_the_reversal_leaves_the_joint_limits() {
        // At β = 1, asked to move towards −1.64 rad: the family reverses the wheel and
        // steers to 1.5 rad (+0.5), past the upper limit 1.2; turning round to −1.64 rad
        // is within [−2, 1.2], so the layer steers there instead.
        let phi = 1.5 - core::f64::consts::PI;
        let xdot = [libm::cos(phi), libm::sin(phi), 0.0];
        let wheel = Wheel::new(-2.0, 1.2);
        let mut bare = [0.0; 2];
        wheel
            .step_into(
                Family::Steered,
                &StepInput::new(&[1.0, 0.0], &[], &xdot),
                &mut bare,
            )
            .unwrap();
        assert!((bare[0] - 20.0 * 0.5).abs() < 1e-9, "{bare:?}");
        let (out, r) = wheel_step(&wheel, 1.0, xdot);
        assert_eq!(r.steering_unfolded, 1);
        assert!((out[0] - 20.0 * (phi - 1.0)).abs() < 1e-9, "{out:?}");
        // The drive at the current steering, as the family's (the cosine of the error).
        assert_eq!(out[1], bare[1]);
        // Within the limits (or with both choices outside) the family's choice stands.
        let (out, r) = wheel_step(&Wheel::new(-2.0, 2.0), 1.0, xdot);
        assert_eq!((r.steering_unfolded, out), (0, bare));
        let (out, r) = wheel_step(&Wheel::new(-1.2, 1.2), 1.0, xdot);
        assert_eq!((r.steering_unfolded, out), (0, bare));
    }

    #[test]
    fn steering_uses_unwrapped_angles() {
        // A revolute steering joint with limits [5, 8] rad (more than a turn from zero):
        // at β = 7.5 asked for the direction 7.5 + 1.0 − π·… — the folded target 8.0 + 0.5
        // is outside, the other one (8.5 − π ≈ 5.36) inside, in the same unwrapped angles.
        let beta = 7.5;
        let phi = beta + 1.0 - core::f64::consts::PI; // folded error +1.0 → target 8.5
        let xdot = [libm::cos(phi), libm::sin(phi), 0.0];
        let (out, r) = wheel_step(&Wheel::new(5.0, 8.0), beta, xdot);
        assert_eq!(r.steering_unfolded, 1);
        assert!((out[0] - 20.0 * (phi - beta)).abs() < 1e-9, "{out:?}");
    }

    #[test]
    fn steering_holds_at_zero_twist_and_drives_at_the_cosine() {
        let wheel = Wheel::new(-1.2, 1.2);
        let (out, _) = wheel_step(&wheel, 0.7, [0.0; 3]);
        assert_eq!(out, [0.0, 0.0]);
        // Aligned to 0 rad while at 0.5 rad: the wheel turns back and drives at cos 0.5.
        let (out, _) = wheel_step(&wheel, 0.5, [1.0, 0.0, 0.0]);
        assert!((out[0] + 20.0 * 0.5).abs() < 1e-9);
        assert!((out[1] - libm::cos(0.5) / R).abs() < 1e-12);
    }

    #[test]
    fn step_input_with_methods_set_each_field() {
        let (q, x, e, z) = ([1.0], [2.0], [3.0], [4.0]);
        let i = StepInput::new(&q, &[], &[])
            .with_xdot(&x)
            .with_eta_dot(&e)
            .with_z(&z)
            .with_k_steer(7.0);
        assert_eq!(
            (i.xdot, i.eta_dot, i.z, i.k_steer),
            (&x[..], &e[..], &z[..], 7.0)
        );
    }
}
