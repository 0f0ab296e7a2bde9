//! Rough ground for spatial robots: an analytic height field `h(x, y)` made of features
//! (steps, ramps, bumps), and where a wheel touches it — the contact point, its contact
//! angle γ in the wheel frame (docs/conventions.md, "Contact") and the gap between the disk
//! and the ground. Used by the rover simulation ([`crate::rover`]).

use serde::Deserialize;

/// One terrain feature; heights add up. In YAML: `{kind: step, x: …, height: …, edge: …}`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Feature {
    /// A step up by `height` (m) at `x` (m), its edge rounded over `edge` (m).
    Step {
        /// Where (m).
        x: f64,
        /// Height (m, negative: a step down).
        height: f64,
        /// Width of the rounded edge (m).
        edge: f64,
    },
    /// A ramp of `angle` (rad) from `x` over `length` (m), flat after it.
    Ramp {
        /// Start (m).
        x: f64,
        /// Slope (rad).
        angle: f64,
        /// Horizontal length (m).
        length: f64,
    },
    /// Bumps `amplitude · sin²(π (x − x0) / wavelength)` between `x0` and `x1`, scaled
    /// across the path by `1 + side · sin(2π y / wavelength)` so the two sides differ.
    Bumps {
        /// Start (m).
        x0: f64,
        /// End (m).
        x1: f64,
        /// Height (m).
        amplitude: f64,
        /// Length of one bump (m).
        wavelength: f64,
        /// Left–right variation (0: the same on both sides).
        #[serde(default)]
        side: f64,
    },
}

/// A height field made of features (flat at z = 0 elsewhere).
#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Terrain {
    /// The features.
    pub features: Vec<Feature>,
}

fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl Terrain {
    /// Height at `(x, y)` (m).
    #[must_use]
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.features
            .iter()
            .map(|f| match *f {
                Feature::Step {
                    x: x0,
                    height,
                    edge,
                } => height * smoothstep((x - x0) / edge.max(1e-6) + 0.5),
                Feature::Ramp {
                    x: x0,
                    angle,
                    length,
                } => angle.tan() * (x - x0).clamp(0.0, length),
                Feature::Bumps {
                    x0,
                    x1,
                    amplitude,
                    wavelength,
                    side,
                } => {
                    if x < x0 || x > x1 {
                        0.0
                    } else {
                        let s = (std::f64::consts::PI * (x - x0) / wavelength).sin();
                        amplitude
                            * s
                            * s
                            * (1.0 + side * (std::f64::consts::TAU * y / wavelength).sin())
                    }
                }
            })
            .sum()
    }

    /// Where a wheel (centre `c`, unit axle `a`, radius `r`, world frame) touches: the point
    /// of its lower rim that the ground is closest to vertically — the point a disk lowered
    /// onto the height field touches first. Returns `(gap, contact point, unit direction
    /// from the centre to it)`; `gap` is negative when the rim is below ground.
    #[must_use]
    pub fn contact(&self, c: [f64; 3], a: [f64; 3], r: f64) -> (f64, [f64; 3], [f64; 3]) {
        // e1: world −z orthogonal to the axle; e2 = a × e1 (both in the wheel plane).
        let along = -a[2];
        let mut e1 = [-a[0] * along, -a[1] * along, -1.0 - a[2] * along];
        let n = (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2])
            .sqrt()
            .max(1e-12);
        e1 = e1.map(|x| x / n);
        let e2 = [
            a[1] * e1[2] - a[2] * e1[1],
            a[2] * e1[0] - a[0] * e1[2],
            a[0] * e1[1] - a[1] * e1[0],
        ];
        let rim = |t: f64| -> ([f64; 3], [f64; 3]) {
            let (s, co) = t.sin_cos();
            let d: [f64; 3] = std::array::from_fn(|i| co * e1[i] + s * e2[i]);
            (std::array::from_fn(|i| c[i] + r * d[i]), d)
        };
        let gap = |t: f64| {
            let (p, _) = rim(t);
            p[2] - self.height(p[0], p[1])
        };
        // Coarse scan of the lower rim (±100°), then golden-section refinement.
        let span = 100f64.to_radians();
        let n = 200;
        let mut best = (f64::INFINITY, 0.0);
        for k in 0..=n {
            let t = -span + 2.0 * span * k as f64 / n as f64;
            let g = gap(t);
            if g < best.0 {
                best = (g, t);
            }
        }
        let h = 2.0 * span / n as f64;
        let (mut lo, mut hi) = (best.1 - h, best.1 + h);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..40 {
            let (m1, m2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if gap(m1) < gap(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        let t = 0.5 * (lo + hi);
        let (p, d) = rim(t);
        (gap(t), p, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wheel_on_a_ramp_touches_where_the_normal_passes_through_its_centre() {
        let t = Terrain {
            features: vec![Feature::Ramp {
                x: -10.0,
                angle: 15f64.to_radians(),
                length: 20.0,
            }],
        };
        let (x, r) = (0.0, 0.1);
        let z = t.height(x, 0.0) + r / 15f64.to_radians().cos();
        let (gap, _, d) = t.contact([x, 0.0, z], [0.0, 1.0, 0.0], r);
        assert!(gap.abs() < 1e-9, "{gap}");
        // The contact direction is the ramp's downward normal: tilted back by 15°.
        let want = [15f64.to_radians().sin(), 0.0, -15f64.to_radians().cos()];
        for i in 0..3 {
            assert!((d[i] - want[i]).abs() < 1e-6, "{d:?}");
        }
    }
}
