//! Numbers a real robot cannot have, checked the same way for URDF and YAML after parsing:
//! a negative mass, an inertia matrix that is not positive semi-definite (an error) or
//! whose principal moments violate the triangle inequality (a warning: physically
//! impossible for a rigid body, but written by hand in many files), a Swedish roller along
//! the axle (the wheel's spin then moves no constrained direction), and a wheel radius no
//! wheel has (a file written in millimetres: a warning).

use crate::error::Sink;
use crate::{ANGLE_TOL, Link};

/// A wheel radius (m) above which awr warns that the file may be in millimetres: the
/// largest tyres made (mining trucks) are about 2 m in radius.
pub const LARGE_WHEEL_RADIUS: f64 = 5.0;

/// Relative tolerance of the inertia checks, against the largest entry of the matrix: URDF
/// files print inertias with a few digits, and their rounding must not fail a check.
const INERTIA_TOL: f64 = 1e-3;

/// Why a roller angle makes a Swedish wheel degenerate, if it does: rollers within
/// [`ANGLE_TOL`] of the axle (α = ±π/2) turn freely along the one direction the wheel's
/// spin moves its contact point, so the spin enters no constraint — the wheel can neither
/// drive nor be measured.
pub fn roller_problem(alpha: f64) -> Option<String> {
    (alpha.cos().abs() < ANGLE_TOL.sin()).then(|| {
        format!(
            "roller angle {alpha} rad puts the rollers along the axle (±pi/2): the wheel's spin then moves no constrained direction, so it can neither drive nor be measured (0 is an omni wheel, ±pi/4 a mecanum wheel)"
        )
    })
}

/// The principal moments (eigenvalues, ascending) of the symmetric inertia matrix
/// `[ixx, ixy, ixz, iyy, iyz, izz]` (the closed form for symmetric 3 × 3 matrices).
pub fn principal_moments(i: [f64; 6]) -> [f64; 3] {
    let [a, b, c, d, e, f] = i;
    let off = b * b + c * c + e * e;
    let mut out = if off == 0.0 {
        [a, d, f]
    } else {
        let q = (a + d + f) / 3.0;
        let p = (((a - q).powi(2) + (d - q).powi(2) + (f - q).powi(2) + 2.0 * off) / 6.0).sqrt();
        // B = (A − qI) / p; r = det(B) / 2 in [−1, 1].
        let (ba, bd, bf, bb, bc, be) = ((a - q) / p, (d - q) / p, (f - q) / p, b / p, c / p, e / p);
        let det = ba * (bd * bf - be * be) - bb * (bb * bf - be * bc) + bc * (bb * be - bd * bc);
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let e1 = q + 2.0 * p * phi.cos();
        let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
        [e1, 3.0 * q - e1 - e3, e3]
    };
    out.sort_by(f64::total_cmp);
    out
}

/// Masses and inertias: an error for a negative mass or an inertia that is not positive
/// semi-definite, a warning for principal moments that violate the triangle inequality
/// (`I₁ ≤ I₂ + I₃`). Links with non-finite numbers are left to the loaders' own messages.
pub(crate) fn check_inertials(links: &[Link], lines: &[Option<usize>], sink: &mut Sink) {
    for (k, link) in links.iter().enumerate() {
        let Some(i) = &link.inertial else { continue };
        if !(i.mass.is_finite() && i.inertia.iter().all(|x| x.is_finite())) {
            continue;
        }
        let line = lines.get(k).copied().flatten();
        let el = format!("link `{}`", link.name);
        if i.mass < 0.0 {
            sink.error(line, &el, format!("mass {} kg is negative", i.mass));
        }
        let scale = i.inertia.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if scale == 0.0 {
            continue;
        }
        let tol = INERTIA_TOL * scale;
        let [ixx, _, _, iyy, _, izz] = i.inertia;
        let m = principal_moments(i.inertia);
        if ixx < -tol || iyy < -tol || izz < -tol || m[0] < -tol {
            sink.error(
                line,
                &el,
                format!(
                    "the inertia [ixx ixy ixz iyy iyz izz] = {:?} kg m² is not positive semi-definite (principal moments {}, {}, {} kg m²): no body has a negative moment of inertia",
                    i.inertia, m[0], m[1], m[2]
                ),
            );
        } else if m[2] > m[0] + m[1] + tol {
            sink.warn(
                line,
                &el,
                format!(
                    "the principal moments of inertia {}, {}, {} kg m² violate the triangle inequality (the largest is more than the sum of the others): no rigid body has them; the rapier plant uses them as given",
                    m[0], m[1], m[2]
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_moments_of_known_matrices() {
        assert_eq!(
            principal_moments([1.0, 0.0, 0.0, 3.0, 0.0, 2.0]),
            [1.0, 2.0, 3.0]
        );
        // [[2, 1, 0], [1, 2, 0], [0, 0, 5]]: eigenvalues 1, 3, 5.
        let m = principal_moments([2.0, 1.0, 0.0, 2.0, 0.0, 5.0]);
        for (got, want) in m.iter().zip([1.0, 3.0, 5.0]) {
            assert!((got - want).abs() < 1e-12, "{m:?}");
        }
        // A rank-one matrix (a thin rod's): 0, 0, 3.
        let m = principal_moments([1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
        assert!(m[0].abs() < 1e-12 && m[1].abs() < 1e-12 && (m[2] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn rollers_along_the_axle_are_degenerate() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        assert!(roller_problem(FRAC_PI_2).is_some());
        assert!(roller_problem(-FRAC_PI_2).is_some());
        // As URDFs write π/2.
        #[allow(clippy::approx_constant)]
        let written = 1.5708;
        assert!(roller_problem(written).is_some());
        assert!(roller_problem(FRAC_PI_4).is_none());
        assert!(roller_problem(0.0).is_none());
        assert!(roller_problem(FRAC_PI_2 - 0.05).is_none());
    }
}
