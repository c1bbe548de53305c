//! Fuzz targets of the checkpoint loader (`load_tensors`, then `Agent::load_tensors`):
//! arbitrary bytes; a real checkpoint with bits flipped, bytes cut, inserted or
//! overwritten; and well-formed checkpoints (valid checksum) whose tensors have wrong
//! names, shapes or lengths for the agent. Never a panic; a damaged file is an error
//! naming it, or loads as exactly what was saved; an agent takes only what fits it and
//! then acts.
//!
//! `scripts/fuzz.sh` runs these for longer (see `tests/fuzz/harness.rs`).

use std::collections::BTreeMap;
use std::path::Path;

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};
use rlpath_core::{Tensor, TensorMap};
use rlpath_train::files::safetensors::{parse_tensors, save_tensors, serialize_tensors};

use crate::harness::fuzz;

fn sac(form: SacForm) -> Sac {
    let config = SacConfig {
        hidden: vec![4, 3],
        ..SacConfig::default()
    };
    Sac::new(form, config, 4, 2, 8, &mut ChaCha8Rng::seed_from_u64(1))
}

fn td3() -> Td3 {
    let config = Td3Config {
        hidden: vec![5],
        ..Td3Config::default()
    };
    Td3::new("td3", config, 4, 2, 8, &mut ChaCha8Rng::seed_from_u64(2))
}

/// The bytes of a real, small checkpoint, and what it holds.
fn reference() -> (Vec<u8>, Vec<Tensor>) {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("ck.safetensors");
    let tensors = sac(SacForm::Modern).tensors();
    let meta = BTreeMap::from([("rlpath".to_string(), "{\"algo\":\"sac\"}".to_string())]);
    save_tensors(&p, &tensors, &meta).expect("save");
    (std::fs::read(&p).expect("read"), tensors)
}

const FILE: &str = "fuzz.safetensors";

/// Loads `bytes` as the file [`FILE`] (leniently, as PyTorch's files): an error must name
/// the file.
fn load_bytes(bytes: &[u8]) -> Result<Option<TensorMap>, TestCaseError> {
    match parse_tensors(bytes, Path::new(FILE), false) {
        Ok((t, _)) => Ok(Some(t)),
        Err(e) => {
            prop_assert!(e.to_string().contains(FILE), "{e}");
            Ok(None)
        }
    }
}

/// Every agent kind takes `tensors` or refuses them; after taking them it acts.
fn feed_agents(tensors: &TensorMap) {
    let mut agents: Vec<Box<dyn Agent>> = vec![
        Box::new(sac(SacForm::Modern)),
        Box::new(sac(SacForm::Paper)),
        Box::new(td3()),
    ];
    for a in &mut agents {
        if a.load_tensors(tensors).is_ok() {
            let mut out = [0.0f32; 2];
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            a.act(&[0.1, -0.2, 0.3, 0.4], true, &mut rng, &mut out);
            a.act(&[0.1, -0.2, 0.3, 0.4], false, &mut rng, &mut out);
        }
    }
}

#[test]
fn fuzz_checkpoint_arbitrary_bytes() {
    fuzz(
        "checkpoint_arbitrary_bytes",
        2000,
        || {
            prop_oneof![
                proptest::collection::vec(any::<u8>(), 0..300),
                // A plausible header length and JSON-ish header.
                (
                    0u64..400,
                    "[{}\\[\\]\":,a-zF0-9_ ]{0,120}",
                    proptest::collection::vec(any::<u8>(), 0..64)
                )
                    .prop_map(|(n, h, d)| {
                        let mut b = n.to_le_bytes().to_vec();
                        b.extend_from_slice(h.as_bytes());
                        b.extend_from_slice(&d);
                        b
                    }),
            ]
        },
        |bytes| {
            if let Some(t) = load_bytes(&bytes)? {
                feed_agents(&t);
            }
            Ok(())
        },
    );
}

/// A change to a file's bytes.
#[derive(Clone, Debug)]
enum Mutation {
    Flip { at: usize, bit: u8 },
    Cut { len: usize },
    Insert { at: usize, byte: u8 },
    Delete { at: usize },
    Overwrite { at: usize, with: Vec<u8> },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::Flip { at, bit }),
        2 => any::<usize>().prop_map(|len| Mutation::Cut { len }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Insert { at, byte }),
        1 => any::<usize>().prop_map(|at| Mutation::Delete { at }),
        1 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, with)| Mutation::Overwrite { at, with }),
    ]
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    let n = bytes.len();
    match m {
        Mutation::Flip { at, bit } => bytes[at % n] ^= 1 << bit,
        Mutation::Cut { len } => bytes.truncate(len % n),
        Mutation::Insert { at, byte } => bytes.insert(at % (n + 1), *byte),
        Mutation::Delete { at } => {
            bytes.remove(at % n);
        }
        Mutation::Overwrite { at, with } => {
            for (i, b) in with.iter().enumerate() {
                let j = (at % n + i) % n;
                bytes[j] = *b;
            }
        }
    }
}

#[test]
fn fuzz_checkpoint_mutated_real_checkpoint() {
    let (good, tensors) = reference();
    fuzz(
        "checkpoint_mutated",
        1000,
        || proptest::collection::vec(mutation(), 1..4),
        |muts| {
            let mut b = good.clone();
            for m in &muts {
                if !b.is_empty() {
                    apply(&mut b, m);
                }
            }
            // The lenient loader (PyTorch's files have no checksum) must not panic; the
            // verified one, rlpath's, loads exactly what was saved or refuses.
            if let Some(t) = load_bytes(&b)? {
                feed_agents(&t);
            }
            if let Ok((t, _)) = parse_tensors(&b, Path::new(FILE), true) {
                // The checksum caught every real change; the header's JSON may only have
                // changed harmlessly.
                prop_assert_eq!(t.len(), tensors.len());
                for want in &tensors {
                    let got = t.get(&want.name).expect("every tensor");
                    prop_assert_eq!(&got.shape, &want.shape);
                    let bits = |x: &[f32]| x.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                    prop_assert_eq!(bits(&got.data), bits(&want.data));
                }
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_checkpoint_well_formed_but_wrong_tensors() {
    let (_, real) = reference();
    let names: Vec<String> = real
        .iter()
        .map(|t| t.name.clone())
        .chain(
            [
                "actor_target.0.weight",
                "v.0.weight",
                "q3.0.bias",
                "updates",
                "x",
            ]
            .map(String::from),
        )
        .collect();
    fuzz(
        "checkpoint_wrong_tensors",
        500,
        move || {
            // The real tensors, some dropped, reshaped, resized, renamed or poisoned.
            proptest::collection::vec(
                (
                    0usize..real.len(),
                    prop_oneof![
                        3 => Just(0u8),
                        1 => Just(1u8),
                        1 => Just(2u8),
                        1 => Just(3u8),
                        1 => Just(4u8),
                        1 => Just(5u8),
                    ],
                    prop::sample::select(names.clone()),
                    proptest::collection::vec(0usize..6, 0..3),
                ),
                0..real.len() + 3,
            )
            .prop_map(move |picks| {
                let mut out: Vec<Tensor> = Vec::new();
                for (i, how, other, shape) in picks {
                    let mut t = real[i].clone();
                    match how {
                        0 => {}
                        1 => {
                            let len = shape.iter().product();
                            t.data = vec![0.5; len];
                            t.shape = shape;
                        }
                        2 => {
                            t.data.pop();
                            t.shape = vec![t.data.len()];
                        }
                        3 => t.name = other,
                        4 => t.data[0] = f32::NAN,
                        _ => t.data[0] = 1e30,
                    }
                    if !out.iter().any(|m| m.name == t.name) {
                        out.push(t);
                    }
                }
                out
            })
        },
        |tensors| {
            let p = Path::new(FILE);
            let Ok(bytes) = serialize_tensors(p, &tensors, &BTreeMap::new()) else {
                return Ok(());
            };
            let (t, _) = parse_tensors(&bytes, p, true).expect("a well-formed file loads");
            feed_agents(&t);
            Ok(())
        },
    );
}

/// Found by `fuzz_state_structurally_valid_but_wrong_contents_then_resume` (train): an Adam
/// step count of 1e30 became u64::MAX and overflowed at the next step.
#[test]
fn regression_absurd_step_and_update_counts_are_refused() {
    for (name, bad) in [
        ("optim.actor.t", 1e30f32),
        ("optim.q1.t", -1.0),
        ("optim.log_alpha.t", 2.5),
        ("updates", f32::NAN),
    ] {
        let mut agent = sac(SacForm::Modern);
        let mut t: TensorMap = agent.tensors().into_iter().collect();
        let mut poisoned = t.get(name).expect("tensor").clone();
        poisoned.data[0] = bad;
        t.insert(poisoned);
        let e = agent.load_tensors(&t).expect_err("refused");
        let text = e.to_string();
        assert!(
            text.contains(name) && text.contains("a count must be a whole number"),
            "{text}"
        );
    }
}
