//! feTile (Filter Effects 1, §15.21): the input's subregion repeated over
//! the whole region, one copy with its origin at the subregion's origin,
//! the others at multiples of its size from there.

use rayon::prelude::*;

use crate::rect::IntRect;

/// Fills `out` (`w` x `h`) with copies of `src`'s `tile` rectangle (cut to
/// the image).
pub fn apply(src: &[u8], w: u32, h: u32, tile: IntRect, out: &mut [u8]) {
    let full = IntRect {
        x: 0,
        y: 0,
        width: w,
        height: h,
    };
    let Some(t) = tile.intersect(&full) else {
        out.fill(0);
        return;
    };
    let (tx, ty, tw, th) = (t.x as i64, t.y as i64, t.width as i64, t.height as i64);
    let row_len = w as usize * 4;
    out.par_chunks_exact_mut(row_len)
        .enumerate()
        .for_each(|(y, row)| {
            let sy = (ty + (y as i64 - ty).rem_euclid(th)) as usize;
            let src_row = &src[sy * row_len..(sy + 1) * row_len];
            for x in 0..w as i64 {
                let sx = (tx + (x - tx).rem_euclid(tw)) as usize;
                row[x as usize * 4..x as usize * 4 + 4]
                    .copy_from_slice(&src_row[sx * 4..sx * 4 + 4]);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeats_from_the_tile_origin() {
        // 5 x 1 image; tile = pixels 2..4 (values 2, 3).
        let src: Vec<u8> = (0..5).flat_map(|i| [i, 0, 0, 255]).collect();
        let mut out = vec![0; 20];
        apply(
            &src,
            5,
            1,
            IntRect::from_xywh(2, 0, 2, 1).unwrap(),
            &mut out,
        );
        let px: Vec<u8> = out.chunks(4).map(|p| p[0]).collect();
        // x = 0 -> 2 + (0 - 2) mod 2 = 2; x = 1 -> 3; ...
        assert_eq!(px, [2, 3, 2, 3, 2]);
    }
}
