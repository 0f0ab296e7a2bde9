//! Generates the ROAMeR with its parameters baked in as constants (the generator's
//! `bake_params` option) into `OUT_DIR`, for the benchmarks' "generated, baked" rows.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let root = manifest.join("../..");
    let files = [root.join("robots/roamer.yaml")];
    if let Err(e) = awr_build::Builder::new()
        .source_root(&root)
        .bake_params(true)
        .compile(&files)
    {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
