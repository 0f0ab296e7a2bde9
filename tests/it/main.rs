//! End-to-end tests of the `awr` package, one binary (one module per area): the CLI, the
//! rolling constraints against independent references, fixtures, the real-URDF corpus,
//! generation, analysis, simulation and the benchmark command.

mod analyze;
mod architecture;
mod cli;
mod common;
mod constraints;
mod fuzz_corpus;
mod generate;
mod hostile;
mod joint_limits;
mod mesh;
mod model_fixtures;
mod odometry;
mod plan;
mod real_urdf;
mod reference;
mod simulate;
mod urdf_interop;
mod wpilib;
