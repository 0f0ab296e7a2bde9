//! Tests of the generator, one binary: hygiene of generated names under random adversarial
//! descriptions (property tests).

mod names;
