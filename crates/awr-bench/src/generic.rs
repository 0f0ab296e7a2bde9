//! A straightforward generic implementation, the way a user would write it with nalgebra's
//! dynamic matrices: walk each branch with 4×4 homogeneous transforms, build the contact
//! frame, map every joint's unit twist to it with a 6×6 adjoint, keep the rolling rows.
//! Works for any robot awr-model loads; a test holds it to the interpreted path.

use awr_model::{Elementary, JointKind, Robot};
use nalgebra::{DMatrix, DVector};

fn rot(axis: [f64; 3], a: f64) -> DMatrix<f64> {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let k = nalgebra::Vector3::new(axis[0] / n, axis[1] / n, axis[2] / n);
    let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(k), a);
    let mut t = DMatrix::identity(4, 4);
    t.view_mut((0, 0), (3, 3)).copy_from(r.matrix());
    t
}

fn trans(p: [f64; 3]) -> DMatrix<f64> {
    let mut t = DMatrix::identity(4, 4);
    for i in 0..3 {
        t[(i, 3)] = p[i];
    }
    t
}

fn elementary(robot: &Robot, es: &[Elementary]) -> DMatrix<f64> {
    let mut t = DMatrix::identity(4, 4);
    for e in es {
        t = match e {
            Elementary::Translate(v) => {
                t * trans([robot.value(&v[0]), robot.value(&v[1]), robot.value(&v[2])])
            }
            Elementary::RotX(a) => t * rot([1.0, 0.0, 0.0], robot.value(a)),
            Elementary::RotY(a) => t * rot([0.0, 1.0, 0.0], robot.value(a)),
            Elementary::RotZ(a) => t * rot([0.0, 0.0, 1.0], robot.value(a)),
        };
    }
    t
}

fn skew(p: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_row_slice(
        3,
        3,
        &[0.0, -p[2], p[1], p[2], 0.0, -p[0], -p[1], p[0], 0.0],
    )
}

/// Adjoint of a homogeneous transform, for twists ordered (v, ω).
fn adjoint(t: &DMatrix<f64>) -> DMatrix<f64> {
    let r = t.view((0, 0), (3, 3)).into_owned();
    let p = t.view((0, 3), (3, 1)).column(0).into_owned();
    let mut ad = DMatrix::zeros(6, 6);
    ad.view_mut((0, 0), (3, 3)).copy_from(&r);
    ad.view_mut((3, 3), (3, 3)).copy_from(&r);
    ad.view_mut((0, 3), (3, 3)).copy_from(&(skew(&p) * &r));
    ad
}

fn cross(a: &DVector<f64>, b: &DVector<f64>) -> DVector<f64> {
    DVector::from_vec(vec![
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ])
}

/// `P` and `Q` of any robot at joint values `q` (assembled order), contact angles 0.
pub fn pq(robot: &Robot, q: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let layout = awr_kin::Layout::new(robot);
    let nrows = layout.rows.len();
    let mut p = DMatrix::zeros(nrows, layout.col_sel.len());
    let mut qm = DMatrix::zeros(nrows, layout.joints.len());
    let value_of = |j: usize| {
        layout
            .joints
            .iter()
            .position(|&x| x == j)
            .map_or(0.0, |c| q[c])
    };
    for (bi, b) in robot.branches.iter().enumerate() {
        let mut t: DMatrix<f64> = DMatrix::identity(4, 4);
        let mut t_ref: DMatrix<f64> = DMatrix::identity(4, 4);
        let mut twists: Vec<(usize, DVector<f64>)> = Vec::new();
        let wheel = &robot.wheels[b.wheel];
        let mut wheel_frame = (t.clone(), t_ref.clone());
        for &j in &b.joints {
            let jt = &robot.joints[j];
            t *= elementary(robot, &jt.origin);
            t_ref *= elementary(robot, &jt.origin);
            if j == wheel.joint {
                wheel_frame = (t.clone(), t_ref.clone());
            }
            let a = t.view((0, 0), (3, 3)) * DVector::from_column_slice(&jt.axis);
            let o = t.view((0, 3), (3, 1)).column(0).into_owned();
            match jt.kind {
                JointKind::Prismatic => {
                    let mut xi = DVector::zeros(6);
                    xi.rows_mut(0, 3).copy_from(&a);
                    twists.push((j, xi));
                    t *= trans([
                        jt.axis[0] * value_of(j),
                        jt.axis[1] * value_of(j),
                        jt.axis[2] * value_of(j),
                    ]);
                }
                k if k.is_rotational() => {
                    let mut xi = DVector::zeros(6);
                    xi.rows_mut(0, 3).copy_from(&cross(&o, &a));
                    xi.rows_mut(3, 3).copy_from(&a);
                    twists.push((j, xi));
                    t *= rot(jt.axis, value_of(j));
                }
                _ => {}
            }
            t *= elementary(robot, &jt.post);
            t_ref *= elementary(robot, &jt.post);
        }
        // The contact: the disk point lowest at the reference configuration (γ = 0).
        let (tw, tw0) = wheel_frame;
        let axle = DVector::from_column_slice(&robot.joints[wheel.joint].axis);
        let down_ref: DVector<f64> =
            tw0.view((0, 0), (3, 3)).transpose() * DVector::from_vec(vec![0.0, 0.0, -1.0]);
        let d_local: DVector<f64> = &down_ref - &axle * down_ref.dot(&axle);
        let d_local = &d_local / d_local.norm();
        let rw = tw.view((0, 0), (3, 3)).into_owned();
        let centre: DVector<f64> =
            tw.view((0, 3), (3, 1)).column(0).into_owned() + &rw * &axle * wheel.axle_offset;
        let d: DVector<f64> = &rw * d_local;
        let pc = &centre + &d * robot.value(&wheel.radius);
        let cz = -&d;
        let wz: DVector<f64> = &rw * &axle;
        let cx = cross(&cz, &wz);
        let cx = &cx / cx.norm();
        let cy = cross(&cz, &cx);
        let mut t_bc = DMatrix::identity(4, 4);
        for i in 0..3 {
            t_bc[(i, 0)] = cx[i];
            t_bc[(i, 1)] = cy[i];
            t_bc[(i, 2)] = cz[i];
            t_bc[(i, 3)] = pc[i];
        }
        let ad = adjoint(&t_bc.try_inverse().expect("a rigid transform is invertible"));
        let rows = || layout.row_specs[bi].iter().zip(&layout.branch_rows[bi]);
        for (spec, &row) in rows() {
            for (ci, &c) in layout.col_sel.iter().enumerate() {
                p[(row, ci)] = spec.combine([&ad[(0, c)], &ad[(1, c)], &ad[(2, c)]]);
            }
        }
        for (j, xi) in &twists {
            let v = &ad * xi;
            let col = layout
                .joints
                .iter()
                .position(|x| x == j)
                .expect("branch joints are assembled");
            for (spec, &row) in rows() {
                qm[(row, col)] = -spec.combine([&v[0], &v[1], &v[2]]);
            }
        }
    }
    (p, qm)
}

/// Scheme II the generic way: `q̇ = Qᵀ(QQᵀ)⁻¹(P ẋ − Q z) + z` with a Cholesky solve of the
/// whole `QQᵀ` (no damping; `None` where it is singular).
pub fn scheme2(robot: &Robot, q: &[f64], xdot: &[f64], z: &[f64]) -> Option<DVector<f64>> {
    let (p, qm) = pq(robot, q);
    let z = DVector::from_column_slice(z);
    let e = &p * DVector::from_column_slice(xdot) - &qm * &z;
    let y = (&qm * qm.transpose()).cholesky()?.solve(&e);
    Some(qm.transpose() * y + z)
}
