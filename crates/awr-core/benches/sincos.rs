//! `cargo bench -p awr-core`: `n` scalar `libm::sincos` calls against one `n`-angle
//! `sin_cos_n` call (n = 6, the ROAMeR's angles; 8, 12, 16), and a 1024-angle slice.

use std::hint::black_box;

fn main() {
    divan::main();
}

fn angles<const N: usize>(k: usize) -> [f64; N] {
    std::array::from_fn(|i| ((i * 7 + k * 13) % 97) as f64 * 0.0647 - 3.1)
}

#[divan::bench(consts = [6, 8, 12, 16])]
fn scalar_libm<const N: usize>(b: divan::Bencher) {
    let xs: Vec<[f64; N]> = (0..64).map(angles::<N>).collect();
    let mut k = 0;
    b.bench_local(|| {
        k = (k + 1) & 63;
        let x = black_box(&xs[k]);
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        for i in 0..N {
            (s[i], c[i]) = libm::sincos(x[i]);
        }
        black_box((s, c))
    });
}

#[divan::bench(consts = [6, 8, 12, 16])]
fn vector<const N: usize>(b: divan::Bencher) {
    let xs: Vec<[f64; N]> = (0..64).map(angles::<N>).collect();
    let mut k = 0;
    b.bench_local(|| {
        k = (k + 1) & 63;
        black_box(awr_core::sin_cos_n(*black_box(&xs[k])))
    });
}

#[divan::bench]
fn slice_1024(b: divan::Bencher) {
    let x: Vec<f64> = (0..1024).map(|i| (i % 97) as f64 * 0.0647 - 3.1).collect();
    let (mut s, mut c) = (vec![0.0; 1024], vec![0.0; 1024]);
    b.bench_local(|| {
        awr_core::sin_cos_slice(black_box(&x), &mut s, &mut c).unwrap();
        black_box((&s, &c));
    });
}
