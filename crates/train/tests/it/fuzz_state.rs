//! Fuzz targets of the resume and checkpoint loaders of a run directory:
//! `TrainState::from_bytes` on arbitrary bytes and on a real state with bytes changed
//! (every change is caught); well-framed states (valid checksum) whose decoded contents
//! were changed anywhere, handed to `Trainer::resume`; and `SavedRun::load` / `agent()` /
//! the greedy rollout on checkpoints with well-formed but wrong tensors or metadata.
//! Never a panic: each is an error that says what is wrong, or a run that goes on.
//!
//! `scripts/fuzz.sh` runs these for longer (see `tests/fuzz/harness.rs`).

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use ciborium::value::{Integer, Value};
use proptest::prelude::*;
use rlpath_core::Tensor;
use rlpath_map::{Map, MapSpec};
use rlpath_planners::validate_reachable;
use rlpath_train::files::safetensors::{load_tensors_verified, serialize_tensors};
use rlpath_train::files::STATE_FORMAT;
use rlpath_train::{
    saved_run_rollout, Algo, Callback, EpisodeRecord, RunConfig, RunDir, SavedRun, TrainError,
    TrainState, Trainer, UpdateInfo, STATE_FILE,
};

use crate::harness::fuzz;

fn open_map() -> Arc<Map> {
    Arc::new(
        Map::new(MapSpec {
            name: "open".into(),
            width: 8.0,
            height: 8.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [6.0, 6.0],
            goal_tolerance: 0.5,
            obstacles: vec![],
            movers: Vec::new(),
        })
        .expect("valid test map"),
    )
}

fn config() -> RunConfig {
    let sets = [
        "episodes=6",
        "train.minimal_episodes=2",
        "train.n_train=2",
        "train.batch_size=8",
        "train.eval_every=3",
        "env.max_steps=10",
        "sac.hidden=[8]",
    ]
    .map(String::from);
    RunConfig::resolve(Some(Algo::HerSac), None, &sets).expect("valid config")
}

struct StopAt(usize);

impl Callback for StopAt {
    fn on_episode(&mut self, r: &EpisodeRecord, _: &UpdateInfo) -> ControlFlow<()> {
        if r.episode >= self.0 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

fn trainer() -> Trainer {
    let map = open_map();
    let optimal = validate_reachable(&map).expect("reachable").length;
    Trainer::new(config(), map, optimal).expect("trainer")
}

/// A run stopped after episode 5 of 6 in `dir`; returns its `state.bin` bytes.
fn stopped_run(dir: &Path) -> Vec<u8> {
    let mut rd = RunDir::open(dir.to_path_buf(), &config(), &open_map()).expect("dir");
    let mut cbs: [&mut dyn Callback; 2] = [&mut rd, &mut StopAt(5)];
    trainer().run(&mut cbs).expect("trains");
    std::fs::read(dir.join(STATE_FILE)).expect("state")
}

/// A state file around an `identity` header and a `payload`, as the format lays them out
/// (so the checksum is valid).
fn frame(identity: &[u8], payload: &[u8]) -> Vec<u8> {
    let mut b = b"RLPSTATE".to_vec();
    b.extend_from_slice(&STATE_FORMAT.to_le_bytes());
    b.extend_from_slice(&(identity.len() as u32).to_le_bytes());
    b.extend_from_slice(identity);
    b.extend_from_slice(payload);
    b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    let h = rlpath_core::fnv1a64(&b);
    b.extend_from_slice(&h.to_le_bytes());
    b.extend_from_slice(b"RLPEND\0\0");
    b
}

/// The identity header and the payload of a state file's bytes.
fn unframe(bytes: &[u8]) -> (&[u8], &[u8]) {
    let m = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes")) as usize;
    (&bytes[16..16 + m], &bytes[16 + m..bytes.len() - 24])
}

#[test]
fn fuzz_state_arbitrary_bytes() {
    fuzz(
        "state_arbitrary_bytes",
        2000,
        || {
            prop_oneof![
                proptest::collection::vec(any::<u8>(), 0..200),
                // Well framed around garbage: gets past the checksum to the decoders.
                (
                    proptest::collection::vec(any::<u8>(), 0..80),
                    proptest::collection::vec(any::<u8>(), 0..200)
                )
                    .prop_map(|(i, p)| frame(&i, &p)),
                // A real identity: gets past its decoder to the payload's.
                proptest::collection::vec(any::<u8>(), 0..200).prop_map(|p| frame(
                    br#"{"format_version":2,"algo":"her-sac","config_hash":"0","episode":5,"updates":0,"obs_dim":12,"act_dim":2}"#,
                    &p
                )),
            ]
        },
        |bytes| {
            if let Ok(st) = TrainState::from_bytes(&bytes) {
                // Decodable garbage: the trainer must refuse it, not panic.
                let _ = trainer().resume(st, &mut []);
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_state_mutated_real_state_is_always_caught() {
    let dir = tempfile::tempdir().expect("tempdir");
    let good = stopped_run(&dir.path().join("run"));
    let n = good.len();
    fuzz(
        "state_mutated",
        2000,
        || {
            proptest::collection::vec(
                prop_oneof![
                    (any::<usize>(), 0u8..8).prop_map(|(a, b)| (0u8, a, b)),
                    any::<usize>().prop_map(|a| (1u8, a, 0)),
                    (any::<usize>(), any::<u8>()).prop_map(|(a, b)| (2u8, a, b)),
                ],
                1..4,
            )
        },
        |muts| {
            let mut b = good.clone();
            for (kind, at, x) in muts {
                if b.is_empty() {
                    break;
                }
                match kind {
                    0 => {
                        let i = at % b.len();
                        b[i] ^= 1 << x;
                    }
                    1 => b.truncate(at % b.len()),
                    _ => b.insert(at % (b.len() + 1), x),
                }
            }
            let r = TrainState::from_bytes(&b);
            prop_assert!(
                b == good || r.is_err(),
                "a changed state of {n} bytes loaded"
            );
            Ok(())
        },
    );
}

/// Changes one node of a decoded document.
#[derive(Clone, Debug)]
struct Edit {
    path: Vec<usize>,
    how: u8,
    n: i64,
}

fn edit_value(v: &mut Value, e: &Edit, depth: usize) {
    let descend = depth < e.path.len();
    match v {
        Value::Array(items) if descend && !items.is_empty() => {
            let i = e.path[depth] % items.len();
            return edit_value(&mut items[i], e, depth + 1);
        }
        Value::Map(entries) if descend && !entries.is_empty() => {
            let i = e.path[depth] % entries.len();
            return edit_value(&mut entries[i].1, e, depth + 1);
        }
        _ => {}
    }
    *v = match (e.how, &*v) {
        (0, _) => Value::Integer(Integer::from(e.n)),
        (1, _) => Value::Integer(Integer::from(u64::MAX)),
        (2, _) => Value::Float(f64::NAN),
        (3, _) => Value::Float(e.n as f64 * 1e30),
        (4, _) => Value::Text("her-td3".into()),
        (5, _) => Value::Null,
        (6, Value::Array(items)) => {
            let mut items = items.clone();
            items.pop();
            Value::Array(items)
        }
        (7, Value::Array(items)) => {
            let mut items = items.clone();
            if let Some(first) = items.first().cloned() {
                items.push(first);
            }
            Value::Array(items)
        }
        (8, Value::Map(entries)) => {
            let mut entries = entries.clone();
            entries.pop();
            Value::Map(entries)
        }
        (_, Value::Integer(i)) => {
            let i: i128 = (*i).into();
            Value::Integer(
                Integer::try_from(i.saturating_add(i128::from(e.n))).unwrap_or(Integer::from(0)),
            )
        }
        (_, Value::Float(f)) => Value::Float(-f),
        (_, Value::Bool(b)) => Value::Bool(!b),
        (_, other) => Value::Array(vec![other.clone()]),
    };
}

/// Changed states that decoded and were handed to the trainer; of those, resumed runs.
static DECODED: AtomicUsize = AtomicUsize::new(0);
static RESUMED: AtomicUsize = AtomicUsize::new(0);

#[test]
fn fuzz_state_structurally_valid_but_wrong_contents_then_resume() {
    let dir = tempfile::tempdir().expect("tempdir");
    let good = stopped_run(&dir.path().join("run"));
    let (identity, payload) = unframe(&good);
    // The identity (JSON) and the contents (CBOR) as one document, edited anywhere.
    let doc = Value::Array(vec![
        serde_json::from_slice::<Value>(identity).expect("JSON"),
        ciborium::from_reader::<Value, _>(payload).expect("CBOR"),
    ]);
    fuzz(
        "state_wrong_contents_resume",
        300,
        || {
            proptest::collection::vec(
                (
                    proptest::collection::vec(any::<usize>(), 0..8),
                    0u8..12,
                    -3i64..4,
                )
                    .prop_map(|(path, how, n)| Edit { path, how, n }),
                1..3,
            )
        },
        |edits| {
            let mut v = doc.clone();
            for e in &edits {
                edit_value(&mut v, e, 0);
            }
            let (id, body) = match v {
                Value::Array(mut parts) if parts.len() == 2 => {
                    let body = parts.pop().expect("two");
                    (parts.pop().expect("two"), body)
                }
                other => (other, Value::Null),
            };
            let id = serde_json::to_vec(&id).unwrap_or_default();
            let mut p = Vec::new();
            ciborium::into_writer(&body, &mut p).expect("encode");
            match TrainState::from_bytes(&frame(&id, &p)) {
                Err(e) => prop_assert!(e.contains("malformed training state"), "{e}"),
                Ok(st) => {
                    DECODED.fetch_add(1, Ordering::Relaxed);
                    match trainer().resume(st, &mut []) {
                        Ok(o) => {
                            RESUMED.fetch_add(1, Ordering::Relaxed);
                            prop_assert!(o.summary.episodes <= 6)
                        }
                        Err(
                            TrainError::State { .. }
                            | TrainError::Diverged { .. }
                            | TrainError::Replay(_)
                            | TrainError::Env(_),
                        ) => {}
                        Err(e) => prop_assert!(false, "unexpected error: {e}"),
                    }
                }
            }
            Ok(())
        },
    );
    eprintln!(
        "fuzz state_wrong_contents_resume: {} decoded and handed to the trainer, {} of them \
         resumed (harmless changes)",
        DECODED.load(Ordering::Relaxed),
        RESUMED.load(Ordering::Relaxed)
    );
}

#[test]
fn fuzz_state_saved_run_with_wrong_checkpoint_contents() {
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    stopped_run(&dir);
    let ck = dir.join("checkpoint.safetensors");
    let (tensors, meta) = load_tensors_verified(&ck).expect("checkpoint");
    let info = meta["rlpath"].clone();
    let real: Vec<Tensor> = tensors.into_tensors();
    let fields = [
        "\"format_version\":3",
        "\"algo\":\"her-sac\"",
        "\"obs_dim\":12",
        "\"act_dim\":2",
        "\"q1\":[14,8,1]",
        "\"actor\":[12,8,4]",
    ];
    for f in fields {
        assert!(
            info.contains(f),
            "{f} is not in the checkpoint's identity {info}"
        );
    }
    fuzz(
        "state_saved_run_wrong_checkpoint",
        150,
        || {
            (
                proptest::collection::vec((0usize..real.len(), 0u8..4), 0..3),
                proptest::option::of((
                    0usize..fields.len(),
                    prop::sample::select(vec![
                        "\"format_version\":7",
                        "\"format_version\":1",
                        "\"algo\":\"td3\"",
                        "\"algo\":\"\"",
                        "\"obs_dim\":400",
                        "\"obs_dim\":0",
                        "\"act_dim\":9",
                        "\"q1\":[14,8]",
                        "\"actor\":[12,9,4]",
                        "\"actor\":[]",
                        "\"x\":1",
                    ]),
                )),
            )
        },
        |(changes, meta_edit)| {
            let mut t = real.clone();
            for (i, how) in changes {
                let i = i % t.len();
                match how {
                    0 => {
                        t.remove(i);
                    }
                    1 => {
                        t[i].data.push(0.0);
                        t[i].shape = vec![t[i].data.len()];
                    }
                    2 => t[i].data[0] = 1e30,
                    _ => t[i].name.push('x'),
                }
                if t.is_empty() {
                    break;
                }
            }
            let mut m = BTreeMap::new();
            let mut text = info.clone();
            if let Some((f, to)) = meta_edit {
                text = text.replace(fields[f], to);
            }
            m.insert("rlpath".to_string(), text);
            let bytes = serialize_tensors(&ck, &t, &m).expect("serialises");
            std::fs::write(&ck, bytes).expect("write");
            match SavedRun::load(&dir, None) {
                Err(e) => prop_assert!(e.to_string().contains("checkpoint"), "{e}"),
                Ok(saved) => {
                    if saved.agent().is_ok() {
                        let _ = saved_run_rollout(&saved, 10.0);
                    }
                }
            }
            Ok(())
        },
    );
}
