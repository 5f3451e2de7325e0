//! Debug aid: one row of a suite file as the reference PNG, resvg 0.50 and
//! the engine (through the test compositor) have it:
//! `suite_row FILE.svg Y X0 X1` (un-premultiplied RGBA).
#[path = "../tests/harness/mod.rs"]
mod harness;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let path = std::path::Path::new(&a[0]);
    let y: u32 = a[1].parse().unwrap();
    let (x0, x1): (u32, u32) = (a[2].parse().unwrap(), a[3].parse().unwrap());
    let reference = harness::load_png(&path.with_extension("png")).unwrap();
    let fonts = path.parent().unwrap().join("../../../fonts");
    let tree = harness::parse(path, &fonts).unwrap();
    let (w, h, ts) = harness::sizing(&tree, reference.width).unwrap();
    let ours = harness::demultiply(&harness::render_engine(&tree, w, h, ts).0);
    let theirs = harness::demultiply(&harness::render_resvg(&tree, w, h, ts));
    let px = |img: &harness::Rgba, x: u32| {
        let i = ((y * img.width + x) * 4) as usize;
        [
            img.data[i],
            img.data[i + 1],
            img.data[i + 2],
            img.data[i + 3],
        ]
    };
    if a.len() > 4 {
        // `suite_row FILE.svg 0 0 0 diffs`: the first pixels off by > 16.
        let mut n = 0;
        for yy in 0..h {
            for xx in 0..w {
                let i = ((yy * w + xx) * 4) as usize;
                let (p, q) = (&ours.data[i..i + 4], &reference.data[i..i + 4]);
                if (p[3] > 0 || q[3] > 0) && p.iter().zip(q).any(|(a, b)| a.abs_diff(*b) > 16) {
                    if n < 30 {
                        println!(
                            "{xx},{yy} ref {q:?} resvg {:?} ours {p:?}",
                            &theirs.data[i..i + 4]
                        );
                    }
                    n += 1;
                }
            }
        }
        println!("{n} pixels off by > 16");
        return;
    }
    for x in x0..x1 {
        println!(
            "{x:4} ref {:?} resvg {:?} ours {:?}",
            px(&reference, x),
            px(&theirs, x),
            px(&ours, x)
        );
    }
}
