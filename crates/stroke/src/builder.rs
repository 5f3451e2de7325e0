//! Building [`strokex_encode::Encoding`]s by hand, in exactly the stream
//! format of `strokex_encode::streams` (paper §8.2), for tests, the oracle
//! and the dash pass (which re-encodes dashed paths as open subpaths). The
//! builder is the encoder's own ([`strokex_encode::builder`], the one place
//! that writes the streams); this module names it where the stroker's code
//! looks for it.

pub use strokex_encode::builder::{black_draw, EncodingBuilder, Seg, Subpath};
