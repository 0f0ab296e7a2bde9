//! Generates the ROAMeR with its parameters baked in as constants (the generator's
//! `bake_params` option) into `OUT_DIR`, for the benchmarks' "generated, baked" rows; the
//! same with vectorized sines and cosines (`--sincos simd`) into `OUT_DIR/simd`.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let root = manifest.join("../..");
    let files = [root.join("robots/roamer.yaml")];
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    for (mode, dir) in [
        (awr_build::SinCos::Scalar, out.clone()),
        (awr_build::SinCos::Simd, out.join("simd")),
    ] {
        if let Err(e) = awr_build::Builder::new()
            .source_root(&root)
            .bake_params(true)
            .sincos(mode)
            .out_dir(dir)
            .compile(&files)
        {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
