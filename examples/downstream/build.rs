//! The README's build script: generate the module of a robot that awr-robots does not
//! contain (the three-legged `tricopy` test fixture) into OUT_DIR.

fn main() {
    if let Err(e) = awr_build::Builder::new()
        .source_root("../..")
        .compile(&["../../tests/fixtures/good/tricopy.yaml"])
    {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
