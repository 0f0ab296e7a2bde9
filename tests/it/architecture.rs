//! Architecture invariants that a refactoring could silently break, checked with cargo's own
//! view of the workspace: the no_std proof crate's dependency tree has no `std` feature, the
//! dependency edges ARCHITECTURE.md forbids are absent (and the one it requires, awr →
//! awr-bench, present), and the README's downstream recipe
//! lists exactly the dependencies `examples/downstream` uses.

use std::process::Command;

fn cargo_tree(package: &str, extra: &[&str]) -> String {
    let out = Command::new(env!("CARGO"))
        .args([
            "tree",
            "--offline",
            "-p",
            package,
            "--prefix",
            "none",
            "-e",
            "normal",
        ])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree -p {package}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn generated_modules_and_the_runtime_need_no_std() {
    let tree = cargo_tree("awr-nostd", &["-e", "features"]);
    let std_features: Vec<&str> = tree
        .lines()
        .filter(|l| l.contains("feature \"std\"") || l.contains("feature \"alloc\""))
        .collect();
    assert!(
        std_features.is_empty(),
        "std reaches the no_std crate: {std_features:?}"
    );
    assert!(tree.contains("awr-core") && tree.contains("nalgebra feature \"libm\""));
}

#[test]
fn forbidden_dependency_edges_are_absent() {
    for (package, forbidden) in [
        ("awr-codegen", "awr-control"),
        ("awr-core", "awr-kin"),
        ("awr-robots", "awr-control"),
        ("awr-control", "awr-kin"),
        ("awr-sym", "awr-model"),
        ("awr-model", "awr-sym"),
        ("awr-sim", "awr-sym"),
        ("awr-sim", "awr-analyze"),
        ("awr-sim", "awr-kin"),
        ("awr-sim", "rapier3d-f64"),
        ("awr-sim", "awr-physics"),
        // Posture planning reads geometry and runs no plant of its own.
        ("awr-plan", "awr-physics"),
        ("awr-plan", "rapier3d-f64"),
        ("awr-plan", "awr-kin"),
        ("awr-sim", "awr-plan"),
        // The built-in modules never depend on test fixtures.
        ("awr-robots", "awr-fixtures"),
    ] {
        let tree = cargo_tree(package, &[]);
        assert!(
            !tree
                .lines()
                .any(|l| l.starts_with(&format!("{forbidden} "))),
            "{package} depends on {forbidden}:\n{tree}"
        );
    }
}

/// `awr bench` runs the benchmarks linked into the CLI: the README's `cargo build --release`
/// then gives a working `awr bench` that measures the code it was built from (a separate
/// `awr-bench` binary was not built by it, and a stale one ran silently).
#[test]
fn the_cli_links_the_benchmarks() {
    let tree = cargo_tree("awr", &["--depth", "1"]);
    assert!(
        tree.lines().any(|l| l.starts_with("awr-bench ")),
        "awr does not depend on awr-bench:\n{tree}"
    );
}

/// The CLI reaches awr-fixtures only through awr-bench (the SIMD builds of the built-in
/// robots are what `awr bench` measures), and never with the adversarial-name test fixtures
/// or the third-party rovers.
#[test]
fn the_cli_compiles_no_test_fixtures() {
    let direct = cargo_tree("awr", &["--depth", "1"]);
    assert!(
        !direct.lines().any(|l| l.starts_with("awr-fixtures ")),
        "awr depends on awr-fixtures directly:\n{direct}"
    );
    let features = cargo_tree("awr", &["-e", "features", "-i", "awr-fixtures"]);
    assert!(
        features.contains("awr-fixtures") && !features.contains("feature \"adversarial\""),
        "the CLI compiles the adversarial fixtures:\n{features}"
    );
    assert!(
        !features.contains("feature \"rovers\""),
        "the CLI compiles the third-party rover fixtures:\n{features}"
    );
}

/// The crate names of a `[section]` in a Cargo.toml-like text (lines `name = …`).
fn section_names(text: &str, section: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        let l = line.trim();
        if l.starts_with('[') {
            inside = l == section;
        } else if inside && let Some((name, _)) = l.split_once('=') {
            names.push(name.trim().trim_end_matches(".workspace").to_string());
        }
    }
    names.sort();
    names
}

#[test]
fn readme_downstream_recipe_is_the_example() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let example = std::fs::read_to_string(root.join("examples/downstream/Cargo.toml")).unwrap();
    // The recipe is the first ```toml block after "downstream".
    let at = readme
        .find("examples/downstream")
        .expect("README names the example");
    let block = readme[at..]
        .split("```toml")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("a toml block follows");
    for section in ["[dependencies]", "[build-dependencies]"] {
        assert_eq!(
            section_names(block, section),
            section_names(&example, section),
            "README's {section} differs from examples/downstream/Cargo.toml"
        );
    }
}

#[test]
fn docs_stand_alone() {
    // Users of the repository do not have the team's specification: nothing may cite it.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut stack = vec![
        root.join("README.md"),
        root.join("ARCHITECTURE.md"),
        root.join("docs"),
        root.join("src"),
        root.join("crates"),
        root.join("robots"),
    ];
    let mut offenders = Vec::new();
    while let Some(p) = stack.pop() {
        if p.is_dir() {
            for e in std::fs::read_dir(&p).unwrap().flatten() {
                stack.push(e.path());
            }
        } else if matches!(
            p.extension().and_then(|e| e.to_str()),
            Some("md" | "rs" | "yaml" | "urdf" | "toml")
        ) {
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            if ["SPEC §", "SPEC's", "SPEC.md"]
                .iter()
                .any(|s| text.contains(s))
            {
                offenders.push(p.display().to_string());
            }
        }
    }
    assert!(offenders.is_empty(), "files citing SPEC: {offenders:?}");
}
