// One line of the soup, the flatten kernel's output: 5 × 32-bit words, 20
// bytes (the points as arrays: a vec2<f32> would be 8-byte aligned).
//
// twin: crates/stroke/src/soup.rs

// rust: crate::soup::Line
struct Line {
    path_ix: u32,
    p0: array<f32, 2>,
    p1: array<f32, 2>,
}
