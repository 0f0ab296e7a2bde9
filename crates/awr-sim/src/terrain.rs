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

    /// Where a ball (centre `c`, radius `r`, world frame) touches the ground or comes
    /// within `margin` of it: every local minimum of the distance from `c` to the surface
    /// `z = h(x, y)` (one on smooth ground, two where the ball sits in a concave corner such
    /// as the foot of a step), each as the nearest surface point, the unit normal there
    /// (from the surface towards `c`) and the signed distance `|c − p| − r` (negative: the
    /// ball is in the ground). The minima are found by a scan along x through the centre
    /// (the features vary along x; across, only the bumps do, smoothly), each refined by
    /// alternating golden sections in x and y. Ordered by x.
    #[must_use]
    pub fn ball_contacts(&self, c: [f64; 3], r: f64, margin: f64) -> Vec<BallContact> {
        let reach = r + margin.max(0.0);
        let d2 = |x: f64, y: f64| {
            let dz = self.height(x, y) - c[2];
            (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + dz * dz
        };
        const N: usize = 64;
        let h = 2.0 * reach / N as f64;
        let (x0, x1) = (c[0] - reach, c[0] + reach);
        let scan: Vec<f64> = (0..=N).map(|k| d2(x0 + h * k as f64, c[1])).collect();
        let mut out: Vec<BallContact> = Vec::new();
        for k in 0..=N {
            // A discrete local minimum (a plateau counts once, at its first sample; the
            // ends count: a narrow feature's nearest point can lie past the last sample
            // inside reach).
            let below = k == 0 || scan[k] < scan[k - 1];
            let above = k == N || scan[k] <= scan[k + 1];
            if !(below && above) {
                continue;
            }
            let xk = x0 + h * k as f64;
            let (mut x, mut y) = (xk, c[1]);
            let (mut wx, wy) = (h, 0.5 * reach);
            for _ in 0..2 {
                x = golden_min(|x| d2(x, y), (x - wx).max(x0), (x + wx).min(x1));
                y = golden_min(|y| d2(x, y), y - wy, y + wy);
                wx = 0.25 * h;
            }
            let p = [x, y, self.height(x, y)];
            let v = [c[0] - p[0], c[1] - p[1], c[2] - p[2]];
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if len < 1e-12 || len - r > margin {
                continue;
            }
            // Below the surface the nearest point's normal points down: the ball is in the
            // ground by more than its radius.
            let (normal, dist) = if v[2] >= 0.0 {
                (v.map(|a| a / len), len - r)
            } else {
                (v.map(|a| -a / len), -len - r)
            };
            if out
                .iter()
                .any(|o| (o.point[0] - p[0]).hypot(o.point[1] - p[1]) < 1e-4)
            {
                continue;
            }
            out.push(BallContact {
                point: p,
                normal,
                dist,
            });
        }
        out
    }
}

/// A ball's contact with the ground ([`Terrain::ball_contacts`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallContact {
    /// The nearest surface point (world, m).
    pub point: [f64; 3],
    /// The surface normal there, towards the ball's centre.
    pub normal: [f64; 3],
    /// Distance from the ball's surface to the ground (m; negative: penetration).
    pub dist: f64,
}

/// The minimum of `f` on `[lo, hi]` by golden-section search (f unimodal there).
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut m1, mut m2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
    let (mut f1, mut f2) = (f(m1), f(m2));
    for _ in 0..40 {
        if f1 < f2 {
            hi = m2;
            m2 = m1;
            f2 = f1;
            m1 = hi - phi * (hi - lo);
            f1 = f(m1);
        } else {
            lo = m1;
            m1 = m2;
            f1 = f2;
            m2 = lo + phi * (hi - lo);
            f2 = f(m2);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ball_touches_flat_ground_straight_below_and_a_step_foot_twice() {
        let flat = Terrain::default();
        let c = flat.ball_contacts([0.3, -0.2, 0.099], 0.1, 0.002);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0].dist + 0.001).abs() < 1e-9, "{c:?}");
        assert!((c[0].point[0] - 0.3).abs() < 1e-8 && (c[0].normal[2] - 1.0).abs() < 1e-12);
        // Out of reach: nothing.
        assert!(flat.ball_contacts([0.0, 0.0, 0.2], 0.1, 0.002).is_empty());
        // A 0.1 m step with a sharp (1 cm) edge at x = 0; the ball on the ground against
        // it (its front 3 mm before the top of the edge) touches the ground below and the
        // edge in front.
        let step = Terrain {
            features: vec![Feature::Step {
                x: 0.0,
                height: 0.1,
                edge: 0.01,
            }],
        };
        let c = step.ball_contacts([-0.097, 0.0, 0.1], 0.1, 0.002);
        assert_eq!(c.len(), 2, "{c:?}");
        assert!(c[0].normal[2] > 0.999 && c[0].dist.abs() < 1e-6, "{c:?}");
        assert!(c[1].point[0] > 0.0 && c[1].point[0] < 0.005, "{c:?}");
        assert!(c[1].normal[0] < -0.99 && c[1].dist.abs() < 0.002, "{c:?}");
    }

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
