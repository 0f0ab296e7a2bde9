//! Tests of awr-core, one binary: the vector sin/cos kernel against a high-precision
//! reference.

mod sincos;
