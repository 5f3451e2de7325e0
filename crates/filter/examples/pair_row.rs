//! Debug aid: prints one row of a side-by-side pair PNG (as written by the
//! suite test's `STROKEX_FILTER_SUITE_OUT`): `pair_row FILE.png Y X0 X1`.
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let img = image::open(&a[0]).unwrap().to_rgba8();
    let y: u32 = a[1].parse().unwrap();
    let (x0, x1): (u32, u32) = (a[2].parse().unwrap(), a[3].parse().unwrap());
    let half = img.width() / 2;
    for x in x0..x1 {
        let p = img.get_pixel(x, y).0;
        let q = img.get_pixel(x + half, y).0;
        let d = p
            .iter()
            .zip(q.iter())
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap();
        println!(
            "{x:4} ref {p:?} ours {q:?} {}",
            if d > 16 { "<<" } else { "" }
        );
    }
}
