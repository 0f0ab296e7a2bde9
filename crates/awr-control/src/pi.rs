//! The per-joint PI velocity loop with anti-windup (conditional integration and clamping).

/// A PI velocity controller: `u = kp·e + ki·∫e`, output clamped to `±u_max`; the integral
/// stops growing while the output saturates in the direction of the error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pi {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain.
    pub ki: f64,
    /// Output limit (`f64::INFINITY` for none).
    pub u_max: f64,
    /// Integral state.
    pub integral: f64,
}

impl Pi {
    /// A loop with zero integral.
    pub fn new(kp: f64, ki: f64, u_max: f64) -> Pi {
        Pi {
            kp,
            ki,
            u_max,
            integral: 0.0,
        }
    }
    /// One step: error `e = desired − measured` over `dt`; returns the command.
    pub fn step(&mut self, e: f64, dt: f64) -> f64 {
        self.step_parts(e, e, dt, false)
    }
    /// One step whose proportional term acts on the error `e` and whose integral integrates
    /// `e_int` (a part of `e`, e.g. the part the plant can remove); with `hold` the integral
    /// is held (the actuator is at a limit the loop does not see, such as its effort limit,
    /// in the direction of `e_int`). `step(e, dt)` is
    /// `step_parts(e, e, dt, false)`.
    pub fn step_parts(&mut self, e: f64, e_int: f64, dt: f64, hold: bool) -> f64 {
        let candidate = self.integral + e_int * dt;
        let u = self.kp * e + self.ki * candidate;
        if !hold && (u.abs() <= self.u_max || u.signum() != e_int.signum()) {
            self.integral = candidate;
            u.clamp(-self.u_max, self.u_max)
        } else {
            (self.kp * e + self.ki * self.integral).clamp(-self.u_max, self.u_max)
        }
    }
    /// Reset the integral.
    pub fn reset(&mut self) {
        self.integral = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integral_removes_steady_error_and_does_not_wind_up() {
        let mut pi = Pi::new(1.0, 5.0, 2.0);
        // Plant: y' = u - 0.5 (a constant disturbance); target 1.
        let mut y = 0.0;
        for _ in 0..20_000 {
            let u = pi.step(1.0 - y, 1e-3);
            y += (u - 0.5 - y) * 1e-3 * 10.0;
        }
        assert!((y - 1.0).abs() < 1e-3, "{y}");
        // Saturated for a long time: the integral stays bounded.
        let mut sat = Pi::new(1.0, 5.0, 0.1);
        for _ in 0..100_000 {
            sat.step(10.0, 1e-3);
        }
        assert!(sat.integral.abs() < 1.0, "{}", sat.integral);
    }

    #[test]
    fn step_parts_integrates_its_part_and_holds() {
        let (mut a, mut b) = (Pi::new(2.0, 10.0, 5.0), Pi::new(2.0, 10.0, 5.0));
        // step(e) is step_parts(e, e, ·, false), bit for bit.
        for k in 0..100 {
            let e = (k as f64 * 0.37).sin();
            assert_eq!(a.step(e, 1e-3), b.step_parts(e, e, 1e-3, false));
        }
        // The proportional term acts on e, the integral on e_int only.
        let mut p = Pi::new(2.0, 10.0, 5.0);
        let u = p.step_parts(1.0, 0.25, 0.1, false);
        assert!(
            (p.integral - 0.025).abs() < 1e-15 && (u - 2.25).abs() < 1e-12,
            "{u}"
        );
        // Held: no integration at all.
        let u = p.step_parts(1.0, 0.25, 0.1, true);
        assert!(
            (p.integral - 0.025).abs() < 1e-15 && (u - 2.25).abs() < 1e-12,
            "{u}"
        );
    }
}
