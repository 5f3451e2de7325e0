//! Rasterizer input: directed lines in device pixels, grouped by path.
//!
//! The stroker's line soup (paper §8.1) is unordered; the rasterizer needs
//! no order either, only that the lines of one path form closed loops (every
//! end point is the start point of another line of the path). Binning
//! (see [`crate::bin`]) relies on closure: it reads winding changes off the
//! boundary points of the per-tile pieces, which cancel in the interior of
//! a closed chain.
//!
//! [`LineSource`] decouples the rasterizer from the stroker's buffer layout:
//! anything that can hand out the lines of path `i` will do.

/// One directed line, device pixels (y down).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct LineSeg {
    pub p0: [f32; 2],
    pub p1: [f32; 2],
}

impl LineSeg {
    pub const fn new(p0: [f32; 2], p1: [f32; 2]) -> LineSeg {
        LineSeg { p0, p1 }
    }

    pub fn is_finite(&self) -> bool {
        self.p0.iter().chain(&self.p1).all(|v| v.is_finite())
    }
}

/// Anything with two end points in device pixels.
pub trait AsLine {
    fn p0(&self) -> [f32; 2];
    fn p1(&self) -> [f32; 2];
}

impl AsLine for LineSeg {
    fn p0(&self) -> [f32; 2] {
        self.p0
    }
    fn p1(&self) -> [f32; 2] {
        self.p1
    }
}

/// The stroker's soup line (`path_ix` is implied by where it is stored).
impl AsLine for strokex_encode::Line {
    fn p0(&self) -> [f32; 2] {
        self.p0
    }
    fn p1(&self) -> [f32; 2] {
        self.p1
    }
}

/// The lines of every drawn path of an encoding, indexed by draw order.
pub trait LineSource {
    type Line: AsLine;
    /// Lines of path `path_ix`; empty when the path has none (or the index
    /// is out of range).
    fn path_lines(&self, path_ix: usize) -> &[Self::Line];
}

impl<L: AsLine> LineSource for [Vec<L>] {
    type Line = L;
    fn path_lines(&self, path_ix: usize) -> &[L] {
        self.get(path_ix).map(Vec::as_slice).unwrap_or(&[])
    }
}

impl<L: AsLine> LineSource for Vec<Vec<L>> {
    type Line = L;
    fn path_lines(&self, path_ix: usize) -> &[L] {
        self.as_slice().path_lines(path_ix)
    }
}

/// The stroker's output, grouped by path in draw order
/// (`strokex_encode::LineSoup`, what the stroker writes).
impl LineSource for strokex_encode::LineSoup {
    type Line = strokex_encode::Line;
    fn path_lines(&self, path_ix: usize) -> &[strokex_encode::Line] {
        strokex_encode::LineSoup::path_lines(self, path_ix)
    }
}

/// Groups a flat soup of `(path_ix, p0, p1)` lines by path, keeping the
/// soup's order within each path. Lines whose `path_ix >= n_paths` are
/// returned as an error (they name a path the encoding does not have).
pub fn group_by_path(
    lines: impl IntoIterator<Item = (u32, [f32; 2], [f32; 2])>,
    n_paths: usize,
) -> Result<Vec<Vec<LineSeg>>, crate::RasterError> {
    let mut out = vec![Vec::new(); n_paths];
    for (ix, p0, p1) in lines {
        let slot = out
            .get_mut(ix as usize)
            .ok_or(crate::RasterError::PathIndex {
                path_ix: ix,
                n_paths,
            })?;
        slot.push(LineSeg { p0, p1 });
    }
    Ok(out)
}

/// Closed polygon through `pts` (the closing line is added), handy for
/// tests and examples.
pub fn polygon(pts: &[[f32; 2]]) -> Vec<LineSeg> {
    let n = pts.len();
    (0..n)
        .map(|i| LineSeg::new(pts[i], pts[(i + 1) % n]))
        .collect()
}
