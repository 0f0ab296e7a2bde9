//! Tests of the symbolic engine, one binary: table-driven simplifications and property tests.

mod properties;
mod simplify;
