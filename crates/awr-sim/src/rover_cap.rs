//! The rover's wheel-speed cap (scenario key `wheel_speed_cap`): the joint-rate command
//! scaled as a whole, wheels and steering together, so that no wheel's rim turns faster
//! than the cap times the commanded forward speed.
//!
//! Where a wheel meets a step's face its contact jumps round the rim (γ 0 → −0.97 rad at
//! the shipped step) and the spatial model's exact rates ask that wheel to climb the face
//! at once: 2 → 25 rad/s in one control step on `robots/rocker_bogie.urdf` on rapier, the
//! other wheels 2 → 6 rad/s. Ideal drives follow (the kinematic plant rolls through
//! exactly); on rapier the wheel spins on the face (by its own traction a friction
//! coefficient of 0.8 carries a wheel up no contact steeper than 39°; the face is 56°).
//! Scaling the whole command keeps its direction — the same exact motion, slower — so the
//! rover slows while a wheel climbs instead of spinning it, and the jump in the command is
//! bounded by the cap. The naive controller (every wheel at `v / r`)
//! never reaches a cap of 1 or more.

/// Scale the actuated part of `u` (every column not in `passive`) by one factor so that
/// no wheel (`wheels[i]`, radius `radii[i]`) turns its rim faster than `cap · |v|` (m/s),
/// `v` the commanded forward speed; `cap` 0 (or `v` 0): no cap. Returns the factor
/// applied (1: none).
pub fn cap_wheel_speeds(
    u: &mut [f64],
    wheels: &[usize],
    radii: &[f64],
    passive: &[usize],
    v: f64,
    cap: f64,
) -> f64 {
    let most = wheels
        .iter()
        .zip(radii)
        .map(|(&c, r)| (u[c] * r).abs())
        .fold(0.0, f64::max);
    let limit = cap * v.abs();
    if cap <= 0.0 || limit <= 0.0 || most <= limit {
        return 1.0;
    }
    let f = limit / most;
    for (j, x) in u.iter_mut().enumerate() {
        if !passive.contains(&j) {
            *x *= f;
        }
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_is_scaled_as_a_whole_only_past_the_cap() {
        // Columns: wheel 0 (r 0.1), steering 1, passive 2, wheel 3 (r 0.05).
        let (wheels, radii, passive) = ([0, 3], [0.1, 0.05], [2]);
        let mut u = [2.0, 0.3, 7.0, 4.0];
        // Rims at 0.2 m/s: under a cap of 2 × 0.2 m/s nothing changes.
        assert_eq!(
            cap_wheel_speeds(&mut u, &wheels, &radii, &passive, 0.2, 2.0),
            1.0
        );
        assert_eq!(u, [2.0, 0.3, 7.0, 4.0]);
        // Wheel 0 at 25 rad/s (2.5 m/s): scaled by 0.4 / 2.5, the steering with it, the
        // passive column untouched.
        let mut u = [25.0, 0.3, 7.0, -6.0];
        let f = cap_wheel_speeds(&mut u, &wheels, &radii, &passive, -0.2, 2.0);
        assert!((f - 0.16).abs() < 1e-12, "{f}");
        let want = [4.0, 0.048, 7.0, -0.96];
        for (a, b) in u.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{u:?}");
        }
        // No cap.
        let mut u = [25.0, 0.3, 7.0, -6.0];
        assert_eq!(
            cap_wheel_speeds(&mut u, &wheels, &radii, &passive, 0.2, 0.0),
            1.0
        );
        assert_eq!(u, [25.0, 0.3, 7.0, -6.0]);
    }
}
