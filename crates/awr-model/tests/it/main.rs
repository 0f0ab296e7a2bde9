//! Robustness: mutated and truncated versions of good descriptions never make a loader
//! panic; they load or return diagnostics that name the file.

mod big;
mod load_speed;
mod overlay;
mod yaml_features;

use awr_model::{LoadOptions, load_urdf_str, load_yaml_str};
use proptest::prelude::*;

const URDF: &str = include_str!("../../../../robots/roamer.urdf");
const YAML: &str = include_str!("../../../../robots/roamer.yaml");
const ROCKER: &str = include_str!("../../../../tests/fixtures/good/rocker.yaml");
const HUSKY: &str =
    include_str!("../../../../tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf");

#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    Delete(usize, usize),
    Replace(usize, u8),
    Duplicate(usize, usize),
    DeleteLine(usize),
    SwapDigits(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 1usize..40).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (
            any::<usize>(),
            prop::sample::select(b"<>/\"'=:-[]{}0123456789.e ,\nxnaN".to_vec())
        )
            .prop_map(|(a, b)| Mutation::Replace(a, b)),
        (any::<usize>(), 1usize..80).prop_map(|(a, n)| Mutation::Duplicate(a, n)),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::SwapDigits),
    ]
}

fn apply(text: &str, ms: &[Mutation]) -> String {
    let mut b = text.as_bytes().to_vec();
    for m in ms {
        if b.is_empty() {
            break;
        }
        let n = b.len();
        match *m {
            Mutation::Truncate(a) => b.truncate(a % n),
            Mutation::Delete(a, k) => {
                let a = a % n;
                b.drain(a..(a + k).min(n));
            }
            Mutation::Replace(a, c) => b[a % n] = c,
            Mutation::Duplicate(a, k) => {
                let a = a % n;
                let piece = b[a..(a + k).min(n)].to_vec();
                b.splice(a..a, piece);
            }
            Mutation::DeleteLine(a) => {
                let lines: Vec<&[u8]> = b.split(|&c| c == b'\n').collect();
                let k = a % lines.len();
                b = lines
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != k)
                    .flat_map(|(_, l)| l.iter().copied().chain([b'\n']))
                    .collect();
            }
            Mutation::SwapDigits(a) => {
                if let Some(p) = (0..n).map(|i| (a + i) % n).find(|&i| b[i].is_ascii_digit()) {
                    b[p] = b"9876543210"[(b[p] - b'0') as usize];
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

fn check_urdf(text: &str) {
    if let Err(e) = load_urdf_str("fuzz.urdf", text, &LoadOptions::default()) {
        assert!(!e.diagnostics.is_empty());
        assert!(e.diagnostics.iter().all(|d| d.file == "fuzz.urdf"));
    }
}

fn check_yaml(text: &str) {
    if let Err(e) = load_yaml_str("fuzz.yaml", text) {
        assert!(!e.diagnostics.is_empty());
        assert!(e.diagnostics.iter().all(|d| d.file == "fuzz.yaml"));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn urdf_mutations_never_panic(ms in prop::collection::vec(mutation(), 1..5)) {
        check_urdf(&apply(URDF, &ms));
        check_urdf(&apply(HUSKY, &ms));
    }

    #[test]
    fn yaml_mutations_never_panic(ms in prop::collection::vec(mutation(), 1..5)) {
        check_yaml(&apply(YAML, &ms));
        check_yaml(&apply(ROCKER, &ms));
    }
}

#[test]
fn every_truncation_of_the_roamer_is_handled() {
    for cut in (0..URDF.len()).step_by(7) {
        check_urdf(&URDF[..cut]);
    }
    for cut in 0..YAML.len() {
        if YAML.is_char_boundary(cut) {
            check_yaml(&YAML[..cut]);
        }
    }
}
