//! Generates the ROAMeR (robots/roamer.yaml, with its controllers) and the rocker-bogie (a
//! spatial robot, constraints only: `controllers(false)`) into OUT_DIR for the `#![no_std]`
//! library.

fn main() {
    let builds = [
        ("../../robots/roamer.yaml", true),
        ("../../robots/rocker_bogie.urdf", false),
    ];
    for (file, controllers) in builds {
        if let Err(e) = awr_build::Builder::new()
            .source_root("../..")
            .controllers(controllers)
            .compile(&[file])
        {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
