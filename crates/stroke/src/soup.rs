//! The stroker's output, [`Line`] and [`LineSoup`]. They are defined in
//! `strokex_encode::soup`, below both the stroker that writes them and the
//! rasterizer that reads them; this module names them where the stroker's
//! code looks for them.

pub use strokex_encode::soup::{Line, LineSoup};
