//! The order of the stores of a `--sincos simd` module's `constraints_lanes_into` (what
//! the batches run): every entry of `P` and `Q` written once, a matrix with computed
//! entries in storage order (column by column), a matrix of constants only row by row
//! (emit.rs `store_lanes`; BENCHMARKS.md measures both orders).

use std::path::Path;

/// `(matrix, i, j)` of every `out.K[(i, j)] = …;` in `constraints_lanes_into`, in order.
fn stores(file: &str) -> (Vec<(usize, usize, usize)>, usize, usize, usize) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots")
        .join(file);
    let robot = awr_model::load(&path, &Default::default()).expect("a built-in robot loads");
    let model = awr_kin::ConstraintModel::derive(&robot).expect("it derives");
    let opts = awr_codegen::Options {
        sincos: awr_codegen::SinCos::Simd,
        ..awr_codegen::Options::new(file)
    };
    let text = awr_codegen::generate(&model, &opts)
        .expect("it generates")
        .text;
    let start = text
        .find("fn constraints_lanes_into")
        .expect("a lane function");
    let body = &text[start..start + text[start..].find("fn lanes_reduced").expect("next fn")];
    let mut out = Vec::new();
    for line in body.lines().map(str::trim) {
        let Some(rest) = line.strip_prefix("out.") else {
            continue;
        };
        let k: usize = rest[..1].parse().expect("out.0 or out.1");
        let idx = &rest[rest.find("[(").expect("an index") + 2..rest.find(")]").expect("end")];
        let (i, j) = idx.split_once(", ").expect("(i, j)");
        out.push((k, i.parse().expect("row"), j.parse().expect("column")));
    }
    let dim = |name: &str| -> usize {
        let at = text
            .find(&format!("pub const {name}: usize = "))
            .expect(name);
        let rest = &text[at..];
        let v = &rest[rest.find("= ").expect("=") + 2..rest.find(';').expect(";")];
        v.parse().expect("a number")
    };
    (out, dim("NUM_ROWS"), dim("NUM_BODY"), dim("NUM_JOINTS"))
}

fn column_major(k: usize, rows: usize, cols: usize) -> Vec<(usize, usize, usize)> {
    (0..cols)
        .flat_map(|j| (0..rows).map(move |i| (k, i, j)))
        .collect()
}

fn row_major(k: usize, rows: usize, cols: usize) -> Vec<(usize, usize, usize)> {
    (0..rows)
        .flat_map(|i| (0..cols).map(move |j| (k, i, j)))
        .collect()
}

#[test]
fn computed_matrices_are_stored_column_by_column() {
    // The ROAMeR's P and Q both have computed entries.
    let (s, nr, nb, nj) = stores("roamer.yaml");
    let mut want = column_major(0, nr, nb);
    want.extend(column_major(1, nr, nj));
    assert_eq!(s, want);
}

#[test]
fn a_matrix_of_constants_is_stored_row_by_row() {
    // The swerve's Q is zeros and wheel radii only; its P is computed.
    let (s, nr, nb, nj) = stores("swerve.urdf");
    let mut want = column_major(0, nr, nb);
    want.extend(row_major(1, nr, nj));
    assert_eq!(s, want);
}
