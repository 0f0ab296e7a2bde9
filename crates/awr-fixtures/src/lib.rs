//! awr-fixtures: generated modules that only tests and benchmarks use, kept out of
//! awr-robots (which the `awr` CLI links, so it does not compile them):
//!
//! - [`simd`]: every built-in robot of `robots/` generated again with `--sincos simd` (every
//!   angle of a function in one vectorized `sin_cos_n` call, the lane functions and
//!   steps; docs/simd.md), in `awr_robots::BUILTIN` order;
//! - `adversarial` (feature `adversarial`, which only awr-robots' tests turn on): the adversarial-name fixtures of `tests/fixtures/names/` (parameters
//!   named like joints, like generator locals, like keywords; Unicode and dashes), with
//!   runtime and with baked parameters, compiled and compared with the interpreted model
//!   by awr-robots' tests;
//! - `rovers` (feature `rovers`, awr-robots' tests): the third-party rovers of
//!   `tests/fixtures/real-urdf/` (the Curio), whose spatial rover step the tests hold to the
//!   interpreted one.
#![warn(missing_docs)]

use awr_core::ConstraintSystem;

/// A constructor of a default instance of a generated robot.
pub type MakeSystem = fn() -> Box<dyn ConstraintSystem>;

include!(concat!(env!("OUT_DIR"), "/simd.rs"));

/// The adversarial-name fixtures (see the crate docs; feature `adversarial`).
#[cfg(feature = "adversarial")]
#[allow(missing_docs)]
pub mod adversarial {
    include!(concat!(env!("OUT_DIR"), "/adversarial.rs"));
}

/// The third-party rovers (see the crate docs; feature `rovers`).
#[cfg(feature = "rovers")]
#[allow(missing_docs)]
pub mod rovers {
    include!(concat!(env!("OUT_DIR"), "/rovers.rs"));
}
