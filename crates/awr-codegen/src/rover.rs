//! The generated spatial rover step of a spatial robot (awr-core's [`awr_core::rover`]):
//! the columns by role as constants (`ROVER_WHEELS`, `ROVER_STEERING`, `ROVER_PASSIVE`,
//! `SUSPENSION`) and the system's static sizes (`ROVER_ROWS`, `ROVER_UNKNOWNS`), the
//! allocation-free `rover_step` (awr-core's system filled from `constraints`, solved by the
//! pseudo-inverse of the static matrix) and the `awr_core::rover::SpatialRover` impl.
//! Emitted for every spatial robot with wheels whose module has controllers.

use awr_kin::ConstraintModel;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The module constants, the robot struct's method and the trait impl.
pub(crate) struct RoverStep {
    pub consts: TokenStream,
    pub method: TokenStream,
    pub trait_impl: TokenStream,
}

fn lits(v: &[usize]) -> Vec<Literal> {
    v.iter().map(|&x| Literal::usize_unsuffixed(x)).collect()
}

/// The spatial rover step of `model` (`None`: a planar robot, or no wheels).
pub(crate) fn rover_step(
    model: &ConstraintModel,
    robot_ty: &proc_macro2::Ident,
) -> Option<RoverStep> {
    let s = model.layout.suspension.as_ref()?;
    if s.wheels.is_empty() {
        return None;
    }
    let view = awr_core::rover::Suspension {
        wheels: &s.wheels,
        steering: &s.steering,
        passive: &s.passive,
        differential: s.differential,
    };
    let rows = Literal::usize_unsuffixed(view.rows(model.layout.rows.len()));
    let unknowns = Literal::usize_unsuffixed(view.unknowns());
    let (nw, ns, np) = (
        Literal::usize_unsuffixed(s.wheels.len()),
        Literal::usize_unsuffixed(s.steering.len()),
        Literal::usize_unsuffixed(s.passive.len()),
    );
    let (wheels, steering, passive) = (lits(&s.wheels), lits(&s.steering), lits(&s.passive));
    let differential = match s.differential {
        Some((l, r, sign)) => {
            let (l, r) = (Literal::usize_unsuffixed(l), Literal::usize_unsuffixed(r));
            let sign = Literal::f64_unsuffixed(sign);
            quote!(Some((#l, #r, #sign)))
        }
        None => quote!(None),
    };
    let consts = quote! {
        /// The spatial rover step's drive wheels (columns, wheel order): the rates it solves.
        pub const ROVER_WHEELS: [usize; #nw] = [#(#wheels),*];
        /// The spatial rover step's steering joints (columns): their rates are its input.
        pub const ROVER_STEERING: [usize; #ns] = [#(#steering),*];
        /// The spatial rover step's passive suspension joints (columns): never commanded.
        pub const ROVER_PASSIVE: [usize; #np] = [#(#passive),*];
        /// The columns by role, with the differential of two rockers (`q̇_l + s q̇_r = 0`).
        pub const SUSPENSION: ::awr_core::rover::Suspension<'static> = ::awr_core::rover::Suspension {
            wheels: &ROVER_WHEELS,
            steering: &ROVER_STEERING,
            passive: &ROVER_PASSIVE,
            differential: #differential,
        };
        /// Rows of the spatial rover system (the constraints' and the differential's).
        pub const ROVER_ROWS: usize = #rows;
        /// Unknowns of the spatial rover system: wheel rates, `(v_z, ω_x, ω_y)`, passive rates.
        pub const ROVER_UNKNOWNS: usize = #unknowns;
    };
    let method = quote! {
        /// The spatial rover step (`awr_core::rover`): the task fixes the chassis'
        /// `(v_x, v_y, ω_z)` (`task`); the wheel rates are solved with the passive rates and
        /// the free `(v_z, ω_x, ω_y)` from
        /// `Q_w q̇_w + Q_p q̇_p − P_free Ẋ_free = P_task Ẋ_task − Q_s q̇_s`, least norm among
        /// the exact solutions; the steering rates are read from `steering_rates` at
        /// [`ROVER_STEERING`]. Returns every joint rate (passive ones zero) and the residual.
        /// No allocation.
        #[must_use]
        pub fn rover_step(&self, q: &Joints, gamma: &Gammas, task: &[f64; 3], steering_rates: &Joints) -> (Joints, ::awr_core::StepReport) {
            let (p, qm) = self.constraints(q, gamma);
            let input = ::awr_core::rover::RoverInput { q, gamma, task: *task, steering_rates };
            let mut m = ::nalgebra::SMatrix::<f64, ROVER_ROWS, ROVER_UNKNOWNS>::zeros();
            let mut b = ::nalgebra::SVector::<f64, ROVER_ROWS>::zeros();
            ::awr_core::rover::spatial_rover_system(&p, &qm, &SUSPENSION, &input, &mut m, &mut b);
            let smax = m.norm();
            let x = match m.pseudo_inverse(::awr_core::rover::RANK_TOL * smax) {
                Ok(pi) => pi * b,
                Err(_) => ::nalgebra::SVector::<f64, ROVER_UNKNOWNS>::zeros(),
            };
            let mut out = [0.0; NUM_JOINTS];
            let report = ::awr_core::rover::spatial_rover_finish(&SUSPENSION, &input, &m, &b, &x, &mut out);
            (out, report)
        }
    };
    let trait_impl = quote! {
        impl ::awr_core::rover::SpatialRover for #robot_ty {
            fn suspension(&self) -> ::awr_core::rover::Suspension<'_> {
                SUSPENSION
            }
            fn spatial_step_into(&self, input: &::awr_core::rover::RoverInput<'_>, out: &mut [f64]) -> Result<::awr_core::StepReport, ::awr_core::ControlError> {
                ::awr_core::rover::check_input(input, out, NUM_JOINTS, NUM_WHEELS)?;
                let mut qa = [0.0; NUM_JOINTS];
                qa.copy_from_slice(input.q);
                let mut ga = [0.0; NUM_WHEELS];
                ga.copy_from_slice(input.gamma);
                let mut sa = [0.0; NUM_JOINTS];
                sa.copy_from_slice(input.steering_rates);
                let (qd, report) = self.rover_step(&qa, &ga, &input.task, &sa);
                out.copy_from_slice(&qd);
                Ok(report)
            }
        }
    };
    Some(RoverStep {
        consts,
        method,
        trait_impl,
    })
}
