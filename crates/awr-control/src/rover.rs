//! The spatial rover step for any [`ConstraintSystem`] (the interpreted path, dynamic
//! matrices): awr-core's spatial rover system ([`awr_core::rover`]) filled from the model's
//! `P`, `Q` and solved by the pseudo-inverse. Generated modules of spatial robots have the
//! same step with static sizes; both solve the same system in the same order.

use awr_core::rover::{RANK_TOL, RoverInput, SpatialRover, Suspension};
use awr_core::{ConstraintSystem, ControlError, StepReport};
use nalgebra::{DMatrix, DVector};

/// The spatial rover step of a spatial robot, interpreted: its model and its columns by
/// role (owned).
pub struct GenericRover<'a> {
    sys: &'a dyn ConstraintSystem,
    wheels: Vec<usize>,
    steering: Vec<usize>,
    passive: Vec<usize>,
    differential: Option<(usize, usize, f64)>,
}

impl<'a> GenericRover<'a> {
    /// The step of `sys` with the columns of `suspension`.
    #[must_use]
    pub fn new(sys: &'a dyn ConstraintSystem, suspension: &Suspension<'_>) -> Self {
        GenericRover {
            sys,
            wheels: suspension.wheels.to_vec(),
            steering: suspension.steering.to_vec(),
            passive: suspension.passive.to_vec(),
            differential: suspension.differential,
        }
    }
}

impl SpatialRover for GenericRover<'_> {
    fn suspension(&self) -> Suspension<'_> {
        Suspension {
            wheels: &self.wheels,
            steering: &self.steering,
            passive: &self.passive,
            differential: self.differential,
        }
    }

    fn spatial_step_into(
        &self,
        input: &RoverInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let d = self.sys.dims();
        awr_core::rover::check_input(input, out, d.joints, d.wheels)?;
        let s = self.suspension();
        let most = s.wheels.iter().chain(s.steering).chain(s.passive).max();
        if let Some(&c) = most.filter(|&&c| c >= d.joints) {
            return Err(ControlError::Dim(awr_core::DimError {
                argument: "suspension columns",
                expected: d.joints,
                got: c + 1,
            }));
        }
        if d.body != 6 {
            return Err(ControlError::Dim(awr_core::DimError {
                argument: "body (the spatial rover step is for spatial robots)",
                expected: 6,
                got: d.body,
            }));
        }
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        self.sys.eval_into(input.q, input.gamma, &mut p, &mut qm)?;
        let p = DMatrix::from_vec(d.rows, d.body, p);
        let qm = DMatrix::from_vec(d.rows, d.joints, qm);
        let mut m = DMatrix::zeros(s.rows(d.rows), s.unknowns());
        let mut b = DVector::zeros(s.rows(d.rows));
        awr_core::rover::spatial_rover_system(&p, &qm, &s, input, &mut m, &mut b);
        let smax = m.norm();
        let x = m
            .clone()
            .pseudo_inverse(RANK_TOL * smax)
            .map(|pi| pi * &b)
            .unwrap_or_else(|_| DVector::zeros(s.unknowns()));
        Ok(awr_core::rover::spatial_rover_finish(
            &s, input, &m, &b, &x, out,
        ))
    }
}
