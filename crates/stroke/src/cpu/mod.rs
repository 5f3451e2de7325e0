//! The CPU twin of the GPU stroke expansion pipeline: tag scan
//! ([`pathtag_scan`]), the per-tag flatten kernel ([`flatten`]) with its
//! joins, caps and round arcs, and the CPU-only dash pass ([`dash`]).

pub mod arc;
pub mod cap;
pub mod curve;
pub mod dash;
pub mod emit;
pub mod flatten;
pub mod join;
pub mod pathtag_scan;
pub mod tangent;
