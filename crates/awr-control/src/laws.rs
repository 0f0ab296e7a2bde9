//! Error-space task laws (paper Eq. 19, 20, 22), planar, and Scheme II's null-space vector
//! (Eq. 24).

/// `ξ̇_d = K_ξ(ξ_r − ξ) + ξ̇_r` (Eq. 20) with the heading error wrapped to (−π, π], then
/// `Ẋ_db = ᴮR_F ξ̇_d` (Eq. 22): the desired body twist `[vx, vy, wz]`.
pub fn path_following(
    k_xi: [f64; 3],
    xi: [f64; 3],
    xi_r: [f64; 3],
    xi_r_dot: [f64; 3],
) -> [f64; 3] {
    let mut e = [xi_r[0] - xi[0], xi_r[1] - xi[1], xi_r[2] - xi[2]];
    e[2] = wrap_angle(e[2]);
    let d: [f64; 3] = std::array::from_fn(|i| k_xi[i] * e[i] + xi_r_dot[i]);
    body_from_world(xi[2], d)
}

/// `ᴮR_F v` for a planar world velocity `[ẋ, ẏ, ψ̇]` at heading `psi`.
pub fn body_from_world(psi: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = psi.sin_cos();
    [c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]]
}

/// `ᶠR_B v`: body twist to world velocity.
pub fn world_from_body(psi: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = psi.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

/// `η̇_d = K_η(η_r − η) + η̇_r` (Eq. 19), per posture joint.
pub fn posture_regulation(
    k_eta: f64,
    eta: &[f64],
    eta_r: &[f64],
    eta_r_dot: &[f64],
    out: &mut [f64],
) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = k_eta * (eta_r[i] - eta[i]) + eta_r_dot[i];
    }
}

pub use awr_core::wrap_angle;

/// `Z = −∇V` for `V = K Σ (η_i − η_i^d)²` (Eq. 24): `−2K(η_i − η_i^d)` on posture joints,
/// zero elsewhere.
pub fn posture_gradient(
    structure: &awr_core::Structure<'_>,
    q: &[f64],
    eta_target: &[f64],
    k: f64,
    z: &mut [f64],
) {
    z.iter_mut().for_each(|x| *x = 0.0);
    for (i, &c) in structure.posture.iter().enumerate() {
        if let (Some(qc), Some(t), Some(zc)) = (q.get(c), eta_target.get(i), z.get_mut(c)) {
            *zc = -2.0 * k * (qc - t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_invert() {
        let v = [0.3, -0.2, 0.7];
        let w = world_from_body(1.1, body_from_world(1.1, v));
        for i in 0..3 {
            assert!((w[i] - v[i]).abs() < 1e-15);
        }
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-15);
    }

    #[test]
    fn zero_error_gives_the_feedforward() {
        let d = path_following([2.0; 3], [1.0, 2.0, 0.0], [1.0, 2.0, 0.0], [0.5, 0.0, 0.1]);
        assert_eq!(d, [0.5, 0.0, 0.1]);
    }
}
