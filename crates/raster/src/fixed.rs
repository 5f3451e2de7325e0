//! Fixed-point and rounding helpers shared by binning ([`crate::bin`]) and
//! the fine stage ([`crate::fine`]), each the expression its WGSL twin
//! evaluates (`shaders/bin.wgsl`, `shaders/fine.wgsl`).

/// Fixed-point units per unit of area: accumulated area is an `i32` in
/// units of 2⁻²⁰ pixel ([`crate::fine`], "Fixed point").
pub const AREA_ONE: f32 = 1_048_576.0;

/// `⌊y⌋` for `|y| < 2³¹`, with neither a libm call (the x86-64 baseline has
/// no rounding instruction, so `f64::floor` is a function call there) nor
/// a saturating float-to-int conversion (Rust's `as`, which costs compares
/// and branches): adding `1.5 · 2⁵²` rounds `y` to the nearest integer
/// (ties to even) and leaves it in the low bits of the sum, and one compare
/// steps down where that rounded up.
#[inline]
fn floor_f64(y: f64) -> i32 {
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    let t = y + MAGIC;
    let nearest = t.to_bits() as u32 as i32;
    nearest - i32::from(t - MAGIC > y)
}

/// `⌊v⌋` for `|v| < 2³¹`: equal to WGSL's `floor` for those values.
#[inline]
pub fn floor_i32(v: f32) -> i32 {
    floor_f64(f64::from(v))
}

/// An area in fixed point: `⌊v · 2²⁰ + ½⌋`, the expression of `fine.wgsl`
/// (the sum is rounded to f32 first, as there). Areas here lie in
/// `[−2, 2]`.
#[inline]
pub fn quantize(v: f32) -> i32 {
    floor_i32(v * AREA_ONE + 0.5)
}
