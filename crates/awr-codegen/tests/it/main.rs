//! Tests of the generator, one binary: hygiene of generated names under random adversarial
//! descriptions (property tests); the order of the lane functions' stores.

mod names;
mod store_order;
