//! The layer a filter reads and writes: premultiplied RGBA8, row-major,
//! 4 bytes a pixel, the layout resvg/tiny-skia layers use.
//!
//! Allocation goes through `try_reserve_exact`, so a size the machine
//! cannot hold is a `None`, not an abort.

/// Premultiplied RGBA8, row-major, 4 bytes a pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pixmap {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

/// The byte length of a `width` x `height` RGBA8 image, when both sides are
/// positive and the length fits an `isize` (what a `Vec` can hold).
pub(crate) fn byte_len(width: u32, height: u32) -> Option<usize> {
    if width == 0 || height == 0 {
        return None;
    }
    let len = (width as u64).checked_mul(height as u64)?.checked_mul(4)?;
    if len > isize::MAX as u64 {
        return None;
    }
    usize::try_from(len).ok()
}

/// A zeroed byte vector of `len`, or `None` when the allocation fails.
pub(crate) fn try_zeroed(len: usize) -> Option<Vec<u8>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).ok()?;
    v.resize(len, 0);
    Some(v)
}

impl Pixmap {
    /// A transparent `w` x `h` pixmap; `None` for a zero side or a size
    /// that cannot be allocated.
    pub fn new(w: u32, h: u32) -> Option<Pixmap> {
        let len = byte_len(w, h)?;
        Some(Pixmap {
            width: w,
            height: h,
            data: try_zeroed(len)?,
        })
    }

    /// Wraps `data` (premultiplied RGBA8, `w * h * 4` bytes); `None` when
    /// the length does not match or a side is zero.
    pub fn from_vec(w: u32, h: u32, data: Vec<u8>) -> Option<Pixmap> {
        if byte_len(w, h)? != data.len() {
            return None;
        }
        Some(Pixmap {
            width: w,
            height: h,
            data,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, 4 bytes each (R, G, B, A premultiplied), row after row.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// The pixels, mutable.
    pub fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// The pixel bytes, giving up the pixmap.
    pub fn into_vec(self) -> Vec<u8> {
        self.data
    }

    /// Makes every pixel transparent black.
    pub fn clear(&mut self) {
        self.data.fill(0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes() {
        assert!(Pixmap::new(0, 5).is_none());
        assert!(Pixmap::new(5, 0).is_none());
        let p = Pixmap::new(3, 2).unwrap();
        assert_eq!(p.data().len(), 24);
        assert!(p.data().iter().all(|&b| b == 0));
        assert!(Pixmap::from_vec(2, 2, vec![0; 15]).is_none());
        assert!(Pixmap::from_vec(2, 2, vec![0; 16]).is_some());
        // 2^32 x 2^32 x 4 overflows u64 arithmetic before any allocation.
        assert!(Pixmap::new(u32::MAX, u32::MAX).is_none());
    }
}
