//! Generates the ROAMeR (robots/roamer.yaml, with its controllers) and the rocker-bogie (a
//! spatial robot, with its controllers: the spatial rover step) and the tricycle (the drive-loop
//! example of docs/deploy.md) into OUT_DIR for the `#![no_std]`
//! library.

fn main() {
    let builds = [
        ("../../robots/roamer.yaml", true),
        ("../../robots/rocker_bogie.urdf", true),
        ("../../robots/tricycle.urdf", true),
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
