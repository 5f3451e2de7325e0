//! Dispatch sizes: a 1-D count of workgroups laid out on the 2-D grid that
//! the device's per-dimension limit allows. The kernels of every stage
//! (stroke and raster) dispatch this way and skip the excess threads.

/// Workgroups (x, y) covering `total` workgroups with at most `max_dim` per
/// dimension: x = min(total, max_dim), y = ⌈total / x⌉ (the shader skips
/// the excess threads). `None` when y would exceed `max_dim` too.
pub fn grid(total: u32, max_dim: u32) -> Option<(u32, u32)> {
    let max_dim = max_dim.max(1);
    let x = total.clamp(1, max_dim);
    let y = total.div_ceil(x).max(1);
    (y <= max_dim).then_some((x, y))
}

#[cfg(test)]
mod tests {
    use super::grid;

    #[test]
    fn grid_covers_the_total_within_the_limit() {
        assert_eq!(grid(0, 65535), Some((1, 1)));
        assert_eq!(grid(1, 65535), Some((1, 1)));
        assert_eq!(grid(65536, 65535), Some((65535, 2)));
        assert_eq!(grid(65535, 65535), Some((65535, 1)));
        assert_eq!(grid(5, 3), Some((3, 2)));
        assert_eq!(grid(4, 2), Some((2, 2)));
        assert_eq!(grid(5, 2), None);
        assert_eq!(grid(u32::MAX, 65535), None);
        for max_dim in 1..6u32 {
            for total in 0..40u32 {
                if let Some((x, y)) = grid(total, max_dim) {
                    assert!(x <= max_dim && y <= max_dim);
                    assert!(u64::from(x) * u64::from(y) >= u64::from(total));
                    // No whole row of workgroups is wasted.
                    assert!(u64::from(x) * u64::from(y - 1) < u64::from(total.max(1)));
                } else {
                    assert!(u64::from(total) > u64::from(max_dim) * u64::from(max_dim));
                }
            }
        }
    }
}
