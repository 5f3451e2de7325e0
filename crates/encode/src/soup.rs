//! Line soup: the output of stroke expansion (paper §8.1, "line soup"), the
//! input of rasterization. It lives here, with the other streams, because
//! both the stroker (which writes it) and the rasterizer (which reads it)
//! use it and neither depends on the other.
//!
//! Every flatten thread appends unordered directed lines in device pixels.
//! Under the nonzero rule the lines of one path form closed loops: every
//! line's end point is, bit for bit, the start point of another line of the
//! same subpath, so a rasterizer needs no ordering.
//!
//! GPU layout of [`Line`], shared with `shaders/flatten.wgsl` (5 × 32-bit
//! words, 20 bytes, 4-byte aligned, no padding):
//!
//! | byte offset | field | type |
//! |-------------|-------|------|
//! | 0  | `path_ix` | `u32`, index of the drawn path (draw order) |
//! | 4  | `p0.x`    | `f32`, device pixels |
//! | 8  | `p0.y`    | `f32` |
//! | 12 | `p1.x`    | `f32` |
//! | 16 | `p1.y`    | `f32` |

/// One directed line of the soup, device pixels. See the module docs for the
/// byte layout.
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Line {
    pub path_ix: u32,
    pub p0: [f32; 2],
    pub p1: [f32; 2],
}

/// The expanded scene: all lines, grouped by path in draw order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LineSoup {
    /// All lines; the lines of path `i` are
    /// `lines[path_start[i]..path_start[i] + path_counts[i]]`.
    pub lines: Vec<Line>,
    /// Number of lines of each path, one entry per drawn path.
    pub path_counts: Vec<u32>,
    /// Index of the first line of each path in `lines`.
    pub path_start: Vec<u32>,
}

impl LineSoup {
    /// The lines of path `path_ix` (empty for an out-of-range index).
    pub fn path_lines(&self, path_ix: usize) -> &[Line] {
        match (self.path_start.get(path_ix), self.path_counts.get(path_ix)) {
            (Some(&s), Some(&n)) => &self.lines[s as usize..(s + n) as usize],
            _ => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_is_20_bytes_in_the_documented_order() {
        assert_eq!(std::mem::size_of::<Line>(), 20);
        assert_eq!(std::mem::align_of::<Line>(), 4);
        let l = Line {
            path_ix: 7,
            p0: [1.0, 2.0],
            p1: [3.0, 4.0],
        };
        let words: &[u32] = bytemuck::cast_slice(std::slice::from_ref(&l));
        assert_eq!(words[0], 7);
        let floats: Vec<f32> = words[1..].iter().map(|w| f32::from_bits(*w)).collect();
        assert_eq!(floats, vec![1.0, 2.0, 3.0, 4.0]);
    }
}
