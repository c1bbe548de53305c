//! The fuzz harness shared by the fuzz targets (`crates/*/tests/it/fuzz_*.rs`, included with
//! `#[path]`): proptest generating inputs, run a bounded number of cases.
//!
//! In the test suite each target runs its `default_cases` from a fixed seed (the same
//! inputs on every machine, a fraction of a second to a few seconds). With
//! `RLPATH_FUZZ_SECONDS=N` (as `scripts/fuzz.sh` sets it) it runs for N seconds instead,
//! in rounds of 1000 cases from fresh seeds, and prints `fuzz NAME: C cases in S s, 0
//! failures`. A failure panics with proptest's shrunk input; add it as a regression test
//! named after what it was.

use std::time::Instant;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// Runs `test` on inputs from the strategy `make` builds (see the module docs), on a
/// thread with a large stack: generating nested documents recurses deeply in unoptimised
/// builds.
pub fn fuzz<S: Strategy>(
    name: &str,
    default_cases: u32,
    make: impl FnOnce() -> S + Send,
    test: impl Fn(S::Value) -> Result<(), TestCaseError> + Send,
) {
    std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .stack_size(256 << 20)
            .spawn_scoped(scope, || run(name, default_cases, make(), test))
            .expect("a fuzz thread");
        if let Err(panic) = worker.join() {
            std::panic::resume_unwind(panic);
        }
    });
}

fn run<S: Strategy>(
    name: &str,
    default_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let budget: Option<f64> = std::env::var("RLPATH_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok());
    let t0 = Instant::now();
    let (mut total, mut round) = (0u64, 0u64);
    loop {
        let cases = if budget.is_some() {
            1000
        } else {
            default_cases
        };
        let mut seed = [0u8; 32];
        seed[..8].copy_from_slice(&round.to_le_bytes());
        if budget.is_some() {
            // Fresh inputs on every run of the script.
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as u64);
            seed[8..16].copy_from_slice(&nanos.to_le_bytes());
        }
        let config = Config {
            cases,
            failure_persistence: None,
            max_shrink_iters: 2000,
            ..Config::default()
        };
        let mut runner =
            TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed));
        if let Err(e) = runner.run(&strategy, &test) {
            panic!("fuzz {name}: failed after {total} earlier cases (round {round}): {e}");
        }
        total += u64::from(cases);
        round += 1;
        if budget.is_none_or(|b| t0.elapsed().as_secs_f64() >= b) {
            break;
        }
    }
    eprintln!(
        "fuzz {name}: {total} cases in {:.1} s, 0 failures",
        t0.elapsed().as_secs_f64()
    );
}
