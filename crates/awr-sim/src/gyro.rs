//! A simulated gyro for the robust odometry of `awr simulate`: a scenario's `gyro:`
//! section. Each control step the gyro reads the plant's mean yaw rate over the step (the
//! change of the true heading over `dt`, what a rate-integrating IMU reports), plus a
//! constant bias and white Gaussian noise, and the robust odometry
//! (`crate::odometry::OdometryRunner`, awr-core's `Odometry`) takes it as its yaw rate
//! (`Gyro::YawRate`, `GyroMode::Replace`: the wheels give the translation, the gyro the
//! heading), as on a real robot with an IMU. Absent: the odometry has no gyro (the
//! default). The least-squares odometry never reads the gyro.

use crate::sim::Noise;
use serde::Deserialize;

/// The scenario's `gyro:` section.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyroSection {
    /// Standard deviation of the white noise of each reading (rad/s; default 0).
    #[serde(default)]
    pub sigma: f64,
    /// Constant bias of every reading (rad/s; default 0).
    #[serde(default)]
    pub bias: f64,
    /// Seed of the noise generator (default 1; its own, so the pose noise's draws do not
    /// change with the gyro).
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_seed() -> u64 {
    1
}

impl GyroSection {
    /// Every problem of the section, each with its key.
    pub(crate) fn check(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        if !(self.sigma.is_finite() && self.sigma >= 0.0) {
            bad.push((
                "gyro.sigma",
                "gyro.sigma must be finite and ≥ 0 (rad/s)".into(),
            ));
        }
        if !self.bias.is_finite() {
            bad.push(("gyro.bias", "gyro.bias must be finite (rad/s)".into()));
        }
        bad
    }
}

/// The gyro of one run: its section and its noise generator.
pub(crate) struct SimGyro {
    section: GyroSection,
    noise: Noise,
}

impl SimGyro {
    /// The gyro of `section`, its generator at its seed.
    pub(crate) fn new(section: GyroSection) -> SimGyro {
        SimGyro {
            section,
            noise: Noise(section.seed.max(1)),
        }
    }

    /// The reading over a step of `dt` in which the true heading went from `psi0` to
    /// `psi1` (rad): the mean yaw rate plus the bias and one noise draw (none when `sigma`
    /// is 0).
    pub(crate) fn read(&mut self, psi0: f64, psi1: f64, dt: f64) -> f64 {
        let rate = awr_core::wrap_angle(psi1 - psi0) / dt + self.section.bias;
        if self.section.sigma > 0.0 {
            rate + self.section.sigma * self.noise.gauss()
        } else {
            rate
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reading_is_the_mean_yaw_rate_plus_the_bias_across_the_wrap() {
        let s = GyroSection {
            sigma: 0.0,
            bias: 0.01,
            seed: 1,
        };
        let mut g = SimGyro::new(s);
        let pi = std::f64::consts::PI;
        // From just below +π to just above −π: 0.02 rad in 0.01 s.
        let r = g.read(pi - 0.01, -pi + 0.01, 0.01);
        assert!((r - 2.01).abs() < 1e-9, "{r}");
    }

    #[test]
    fn noise_has_the_configured_spread_and_is_deterministic() {
        let s = GyroSection {
            sigma: 0.1,
            bias: 0.0,
            seed: 7,
        };
        let (mut a, mut b) = (SimGyro::new(s), SimGyro::new(s));
        let ra: Vec<f64> = (0..4000).map(|_| a.read(0.0, 0.0, 0.01)).collect();
        let rb: Vec<f64> = (0..4000).map(|_| b.read(0.0, 0.0, 0.01)).collect();
        assert_eq!(ra, rb);
        let sd = (ra.iter().map(|x| x * x).sum::<f64>() / ra.len() as f64).sqrt();
        assert!((sd - 0.1).abs() < 0.01, "{sd}");
    }

    #[test]
    fn bad_values_are_named() {
        let s = GyroSection {
            sigma: -1.0,
            bias: f64::NAN,
            seed: 1,
        };
        let keys: Vec<&str> = s.check().iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, ["gyro.sigma", "gyro.bias"]);
    }
}
