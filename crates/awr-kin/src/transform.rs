//! Homogeneous transforms (paper Eq. 2–3), their inverses and adjoints (Eq. 8), generic over
//! the scalar.

use crate::scalar::Scalar;

/// 3-vector.
pub type V3<S> = [S; 3];
/// 3×3 matrix, row-major.
pub type M3<S> = [[S; 3]; 3];

/// A rigid transform `ᵃA_b`: rotation `r` and position `p` of frame b in frame a.
#[derive(Debug, Clone)]
pub struct Transform<S> {
    /// Rotation.
    pub r: M3<S>,
    /// Translation.
    pub p: V3<S>,
}

fn zero<S: Scalar>() -> S {
    S::constant(0.0)
}

/// `a · b` for 3-vectors.
pub fn dot<S: Scalar>(a: &V3<S>, b: &V3<S>) -> S {
    a[0].mul(&b[0]).add(&a[1].mul(&b[1])).add(&a[2].mul(&b[2]))
}

/// `a × b`.
pub fn cross<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

/// `m · v`.
pub fn mul_mv<S: Scalar>(m: &M3<S>, v: &V3<S>) -> V3<S> {
    std::array::from_fn(|i| dot(&m[i], v))
}

/// `a · b`.
pub fn mul_mm<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            a[i][0]
                .mul(&b[0][j])
                .add(&a[i][1].mul(&b[1][j]))
                .add(&a[i][2].mul(&b[2][j]))
        })
    })
}

/// Transpose.
pub fn transpose<S: Scalar>(m: &M3<S>) -> M3<S> {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i].clone()))
}

/// The skew matrix `p̂` with `p̂ x = p × x`.
pub fn hat<S: Scalar>(p: &V3<S>) -> M3<S> {
    [
        [zero(), p[2].neg(), p[1].clone()],
        [p[2].clone(), zero(), p[0].neg()],
        [p[1].neg(), p[0].clone(), zero()],
    ]
}

impl<S: Scalar> Transform<S> {
    /// Identity.
    pub fn identity() -> Self {
        let o = || S::constant(1.0);
        Transform {
            r: [
                [o(), zero(), zero()],
                [zero(), o(), zero()],
                [zero(), zero(), o()],
            ],
            p: [zero(), zero(), zero()],
        }
    }
    /// Translation.
    pub fn translation(p: V3<S>) -> Self {
        Transform {
            p,
            ..Self::identity()
        }
    }
    /// Rotation by `angle` about a constant unit axis (Rodrigues, with exact zeros for the
    /// coordinate axes).
    pub fn rotation(axis: [f64; 3], angle: &S) -> Self {
        let (s, c) = (angle.sin(), angle.cos());
        let one_c = S::constant(1.0).sub(&c);
        let k = |x: f64| S::constant(x);
        let [x, y, z] = axis;
        let e = |i: usize, j: usize| -> S {
            let a = [x, y, z];
            // R = c I + s [a]x + (1 - c) a aᵀ
            let diag = if i == j { c.clone() } else { zero() };
            let cross_ij = match (i, j) {
                (0, 1) => -z,
                (0, 2) => y,
                (1, 0) => z,
                (1, 2) => -x,
                (2, 0) => -y,
                (2, 1) => x,
                _ => 0.0,
            };
            let mut v = diag;
            if cross_ij != 0.0 {
                v = v.add(&s.mul(&k(cross_ij)));
            }
            let outer = a[i] * a[j];
            if outer != 0.0 {
                v = v.add(&one_c.mul(&k(outer)));
            }
            v
        };
        Transform {
            r: std::array::from_fn(|i| std::array::from_fn(|j| e(i, j))),
            p: [zero(), zero(), zero()],
        }
    }
    /// Composition `self · o`.
    pub fn then(&self, o: &Self) -> Self {
        let p = mul_mv(&self.r, &o.p);
        Transform {
            r: mul_mm(&self.r, &o.r),
            p: std::array::from_fn(|i| p[i].add(&self.p[i])),
        }
    }
    /// Inverse `[Rᵀ, −Rᵀp]`.
    pub fn inverse(&self) -> Self {
        let rt = transpose(&self.r);
        let p = mul_mv(&rt, &self.p);
        Transform {
            r: rt,
            p: p.map(|x| x.neg()),
        }
    }
    /// Map a point.
    pub fn point(&self, v: &V3<S>) -> V3<S> {
        let r = mul_mv(&self.r, v);
        std::array::from_fn(|i| r[i].add(&self.p[i]))
    }
    /// The adjoint `ᵃAd_b = [[R, p̂R], [0, R]]` for `[v; ω]` twists (Eq. 8), applied to a
    /// twist: returns `Ad · [v; ω]`.
    pub fn adjoint_apply(&self, v: &V3<S>, w: &V3<S>) -> (V3<S>, V3<S>) {
        let rw = mul_mv(&self.r, w);
        let rv = mul_mv(&self.r, v);
        let prw = cross(&self.p, &rw);
        (std::array::from_fn(|i| rv[i].add(&prw[i])), rw)
    }
    /// The top three rows of the adjoint, `[R, p̂R]` (3×6): `Sᵀ·Ad` of Eq. 11–12.
    pub fn adjoint_top(&self) -> [[S; 6]; 3] {
        let phr = mul_mm(&hat(&self.p), &self.r);
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if j < 3 {
                    self.r[i][j].clone()
                } else {
                    phr[i][j - 3].clone()
                }
            })
        })
    }
}
