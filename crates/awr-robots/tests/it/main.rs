//! Tests of the generated robot modules, one binary: generated == interpreted, snapshots and
//! freshness, control steps, and the counting allocator that proves evaluation allocates
//! nothing.

mod adversarial;
mod control;
mod generated;
mod no_alloc;
