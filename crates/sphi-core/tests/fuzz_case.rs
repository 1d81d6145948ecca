//! Fuzzing the case parser and set-up: random edits of the shipped case (characters
//! deleted, inserted or replaced, lines duplicated or dropped, numbers changed) must give
//! Ok or a CaseError — never a panic. The fast suite runs 2,000 inputs; the long fuzz run
//! (docs/VALIDATION.md) is
//!     PROPTEST_CASES=100000 cargo test --release -p sphi-core --test fuzz_case
//! Inputs that once broke something live in tests/bad_inputs/ (checked by the CLI tests).

use proptest::prelude::*;
use sphi_core::case::Case;

const BASE: &str = include_str!("../../../cases/hydrostatic.toml");
const ALPHABET: &[u8] = b"[]{}=.,\"'#-+0123456789eE_ abcdnxyz\n\t";

#[derive(Clone, Debug)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, Vec<u8>),
    Replace(usize, u8),
    DuplicateLine(usize),
    DropLine(usize),
    Number(usize, String),
}

fn edit() -> impl Strategy<Value = Edit> {
    let any_number = prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("-0.0".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("1e-300".to_string()),
        Just("99999999999999999999".to_string()),
        (-1.0e3f64..1.0e3).prop_map(|x| format!("{x}")),
        (0u64..100).prop_map(|x| x.to_string()),
    ];
    prop_oneof![
        (any::<usize>(), 1usize..8).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), proptest::collection::vec(proptest::sample::select(ALPHABET), 1..6)).prop_map(|(a, s)| Edit::Insert(a, s)),
        (any::<usize>(), proptest::sample::select(ALPHABET)).prop_map(|(a, c)| Edit::Replace(a, c)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        any::<usize>().prop_map(Edit::DropLine),
        (any::<usize>(), any_number).prop_map(|(a, s)| Edit::Number(a, s)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut b: Vec<u8> = text.as_bytes().to_vec();
    for e in edits {
        let n = b.len().max(1);
        match e {
            Edit::Delete(a, k) => {
                let s = a % n;
                let t = (s + k).min(b.len());
                b.drain(s.min(b.len())..t);
            }
            Edit::Insert(a, s) => {
                let at = a % (b.len() + 1);
                b.splice(at..at, s.iter().copied());
            }
            Edit::Replace(a, c) => {
                if !b.is_empty() {
                    let at = a % b.len();
                    b[at] = *c;
                }
            }
            Edit::DuplicateLine(a) | Edit::DropLine(a) => {
                let s = String::from_utf8_lossy(&b).into_owned();
                let mut lines: Vec<&str> = s.lines().collect();
                if !lines.is_empty() {
                    let at = a % lines.len();
                    if matches!(e, Edit::DuplicateLine(_)) {
                        lines.insert(at, lines[at]);
                    } else {
                        lines.remove(at);
                    }
                }
                b = lines.join("\n").into_bytes();
            }
            Edit::Number(a, s) => {
                // replace the a-th number-looking token
                let text = String::from_utf8_lossy(&b).into_owned();
                let starts: Vec<usize> = text
                    .char_indices()
                    .filter(|(i, c)| c.is_ascii_digit() && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_alphanumeric() && text.as_bytes()[i - 1] != b'.'))
                    .map(|(i, _)| i)
                    .collect();
                if !starts.is_empty() {
                    let st = starts[a % starts.len()];
                    let en = st + text[st..].find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-')).unwrap_or(text.len() - st);
                    b = format!("{}{}{}", &text[..st], s, &text[en..]).into_bytes();
                }
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// A fixed seed (the fast suite must not be flaky) unless FUZZ_SEED=random or a number.
fn seed() -> proptest::test_runner::RngSeed {
    use proptest::test_runner::RngSeed;
    match std::env::var("FUZZ_SEED").as_deref() {
        Ok("random") => RngSeed::Random,
        Ok(s) => s.parse().map(RngSeed::Fixed).unwrap_or(RngSeed::Fixed(0x5eed)),
        Err(_) => RngSeed::Fixed(0x5eed),
    }
}

/// 2,000 unless PROPTEST_CASES says otherwise.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(2000)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, rng_seed: seed(), ..ProptestConfig::default() })]

    #[test]
    fn mutated_cases_never_panic(edits in proptest::collection::vec(edit(), 1..6)) {
        let text = apply(BASE, &edits);
        if let Ok(case) = Case::from_toml_str(&text, &[]) {
            // set-up of a valid case: particles, walls, kernel tables (no time steps)
            let _ = sphi_core::setup::build::<2>(&case);
        }
    }

    #[test]
    fn random_overrides_never_panic(key in "[a-z_]{1,12}(\\.[a-z0-9_]{1,10}){0,2}", value in "[-+0-9a-z.\\[\\],\" ]{0,16}") {
        let _ = Case::from_toml_str(BASE, &[format!("{key}={value}")]);
    }
}
