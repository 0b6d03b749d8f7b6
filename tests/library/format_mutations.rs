//! Property tests: random mutations of valid files (bit flips, truncations, insertions, sizes
//! overwritten with extreme values, and for JSON stray tokens) never make a reader panic —
//! each input goes through the fuzz targets' own functions (`tests/fuzz_support/formats.rs`)
//! and may give `Ok` or `Err`. A few hundred cases per format, fast enough for every CI run.

use crate::fuzz_formats as formats;

use proptest::prelude::*;
use std::path::PathBuf;

#[derive(Clone, Debug)]
enum Mutation {
    /// Flip bit `bit` of the byte at `at` (positions are taken modulo the length).
    Flip { at: usize, bit: u8 },
    /// Keep only the first `len` bytes.
    Truncate { len: usize },
    /// Insert bytes at `at`.
    Insert { at: usize, bytes: Vec<u8> },
    /// Overwrite `width` bytes at `at` with the little-endian `value` (a size field, say).
    Overwrite { at: usize, value: u64, width: usize },
}

fn extreme() -> impl Strategy<Value = u64> {
    prop_oneof![
        Just(0),
        Just(1),
        Just(u64::from(u16::MAX)),
        Just(u64::from(u32::MAX)),
        Just(1 << 40),
        Just(u64::MAX),
        any::<u64>(),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::Flip { at, bit }),
        any::<usize>().prop_map(|len| Mutation::Truncate { len }),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, bytes)| Mutation::Insert { at, bytes }),
        (
            any::<usize>(),
            extreme(),
            prop_oneof![Just(1), Just(2), Just(4), Just(8)]
        )
            .prop_map(|(at, value, width)| Mutation::Overwrite { at, value, width }),
    ]
}

/// Tokens that break JSON structure or push numbers to their edges.
const TOKENS: [&str; 12] = [
    "[",
    "]",
    "{",
    "}",
    ",",
    "\"",
    "-1",
    "1e308",
    "1e999",
    "NaN",
    "18446744073709551615",
    "0",
];

fn json_mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        mutation(),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, t)| Mutation::Insert {
            at,
            bytes: TOKENS[t].as_bytes().to_vec(),
        }),
    ]
}

fn apply(data: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut d = data.to_vec();
    for m in mutations {
        let len = d.len().max(1);
        match m {
            Mutation::Flip { at, bit } => {
                if let Some(b) = d.get_mut(at % len) {
                    *b ^= 1 << bit;
                }
            }
            Mutation::Truncate { len: keep } => d.truncate(keep % len),
            Mutation::Insert { at, bytes } => {
                let at = at % (d.len() + 1);
                d.splice(at..at, bytes.iter().copied());
            }
            Mutation::Overwrite { at, value, width } => {
                let at = at % len;
                for (i, b) in value.to_le_bytes()[..*width].iter().enumerate() {
                    if let Some(slot) = d.get_mut(at + i) {
                        *slot = *b;
                    }
                }
            }
        }
    }
    d
}

fn read(rel: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn mutated_compressed_npz_never_panics(ms in prop::collection::vec(mutation(), 1..6)) {
        let npz = read("tests/formats_support/pair_compressed.npz");
        formats::npz(&apply(&npz, &ms));
    }

    #[test]
    fn mutated_stored_npz_never_panics(ms in prop::collection::vec(mutation(), 1..6)) {
        let npz = read("tests/formats_support/ego_stored.npz");
        formats::npz(&apply(&npz, &ms));
    }

    #[test]
    fn mutated_checkpoints_never_panic(ms in prop::collection::vec(mutation(), 1..6)) {
        let pth = read("tests/formats_support/tiny.pth");
        formats::pth(&apply(&pth, &ms));
    }

    #[test]
    fn mutated_safetensors_never_panic(ms in prop::collection::vec(mutation(), 1..6)) {
        let st = read("tests/formats_support/small.safetensors");
        formats::safetensors_weights(&apply(&st, &ms));
    }
}

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn mutated_scene_json_never_panics(ms in prop::collection::vec(json_mutation(), 1..6)) {
        let json = read("examples/intersection.json");
        formats::scene_json(&apply(&json, &ms));
    }

    #[test]
    fn mutated_metrics_json_never_panics(ms in prop::collection::vec(json_mutation(), 1..6)) {
        let json = read("examples/metrics_case.json");
        formats::metrics_json(&apply(&json, &ms));
    }
}
