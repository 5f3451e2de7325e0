//! Integration tests of strokex-encode: one test binary, one module per
//! concern.

mod corpus;
mod culling;
mod errors;
mod features;
mod invariants;
mod model;
mod monoid;
mod props;
mod roundtrip;
mod stats;
