//! Generates the ROAMeR (robots/roamer.yaml) and the rocker-bogie (a spatial robot) into
//! OUT_DIR for the `#![no_std]` library.

fn main() {
    if let Err(e) = awr_build::Builder::new()
        .source_root("../..")
        .compile(&["../../robots/roamer.yaml", "../../robots/rocker_bogie.urdf"])
    {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
