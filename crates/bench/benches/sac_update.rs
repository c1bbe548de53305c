//! One full gradient update of SAC (modern and paper forms), TD3 and DDPG at hidden sizes
//! 64, 128 and 256 (two hidden layers) and batch 64 and 256, on PathWorld's shapes (4
//! inputs, 2 actions), against the `gemm` crate's single-core rate on the same products.
//!
//! `cargo bench -p rlpath-bench --bench sac_update`
//! (shorter: `... --bench sac_update -- --warm-up-time 0.5 --measurement-time 1`; one
//! size: `... --bench sac_update -- h128_b256`).
//!
//! Benchmarks (criterion ids), run per size in this order:
//! * `{algo}/h{H}_b{B}/update`: one `Agent::update` on a fixed random batch; throughput
//!   in FLOP (criterion's "elem/s" is FLOP/s).
//! * `{algo}/h{H}_b{B}/gemm_same`: every matrix product that update makes (the list
//!   below), run through the `gemm` crate alone (one thread, same layouts, operands hot in
//!   cache): the time the update would take if it did nothing but multiply at `gemm`'s
//!   speed. It runs right after the update, so that both see the same load.
//! * `gemm_hxh/h{H}_b{B}`: one `[B, H] x [H, H]` product, the widest shape of an update.
//!
//! At the end a table (stdout) lists, per algorithm and size, updates per second, FLOP
//! per update, GFLOP/s, the `gemm` rate on the same products and the ratio of the two (the
//! median over criterion's measurement samples, in the thread's CPU time: on a quiet
//! machine that is the wall time; on a busy one it leaves out the time spent waiting for a
//! core, which criterion's own wall-time figures include).
//!
//! # The FLOP count
//!
//! A linear layer `in -> out` on a batch of `B` rows costs `B * in * out` multiply-adds
//! (2 FLOP each) per product, and an update makes three kinds of product per layer:
//! forward `Z = X W^T` (`fwd`), input gradient `dX = dZ W` (`dx`) and weight gradient
//! `dW += dZ^T X` (`dw`). Per network pass (see `Mlp::forward` / `Mlp::backward` in
//! `src/nn/mlp.rs`):
//! * forward (`F`): `fwd` for every layer;
//! * backward for the weights (`Bw`, `Trained::step` / `Net::param_grad`): `dw` for every
//!   layer and `dx` for every layer but the first (the input's gradient is not wanted);
//! * backward for the input only (`Bx`, `Net::input_grad`: the actor's path through a
//!   critic): `dx` for every layer, no `dw`.
//!
//! Element-wise work (bias, activations, losses, the squashed Gaussian, Adam, Polyak) is
//! not counted. Networks (`h` the hidden width, obs 4, act 2): SAC actor `[4, h, h, 4]`
//! (means and log-stds), TD3/DDPG actor `[4, h, h, 2]`, critic `[6, h, h, 1]`, SAC value
//! `[4, h, h, 1]`. Per update (`src/sac.rs`, `src/td3.rs`, `src/critics.rs`):
//! * `sac_modern`: actor `F` at s' and `F` at s; 2 target critics `F` (s', a');
//!   2 critics `F + Bw` (regression); 2 critics `F + Bx` at (s, a~) against the updated
//!   critics; actor `Bw`.
//! * `sac_paper`: actor `F` at s; 2 critics `F + Bx` at (s, a~); value `F + Bw`; target
//!   value `F` at s'; 2 critics `F + Bw`; actor `Bw`.
//! * `td3` (policy delay 2: counted over two updates, reported per update): twice {target
//!   actor `F`; 2 target critics `F`; 2 critics `F + Bw`}, once {actor `F`; critic 1
//!   `F + Bx`; actor `Bw`}.
//! * `ddpg`: target actor `F`; target critic `F`; critic `F + Bw`; actor `F`; critic
//!   `F + Bx`; actor `Bw`.
//!
//! At h = 128, B = 256: `sac_modern` 140.77 MFLOP per update, `sac_paper` 148.77, `td3`
//! 100.66, `ddpg` 87.56 (the table prints every size). `bench/sac_update_torch.py` counts
//! the same way (and PyTorch's profiler finds the same products in its update). Before
//! timing, the bench checks the list against the code: the number of calls the update
//! makes into the `gemm` crate (the `h x h` products; the narrow ones go to the
//! hand-written kernels) must equal the list's count of products with all three sides
//! wider than 8.

mod common;

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_agents::nn::alloc_audit;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};
use rlpath_core::Batch;

const OBS: usize = 4;
const ACT: usize = 2;
const HIDDEN: [usize; 3] = [64, 128, 256];
const BATCHES: [usize; 2] = [64, 256];
const ALGOS: [Algo; 4] = [Algo::SacModern, Algo::SacPaper, Algo::Td3, Algo::Ddpg];
/// Criterion samples per benchmark; the summary takes the median of the last this many.
const SAMPLES: usize = 30;
/// Side at or below which the layers use the hand-written kernels (`NARROW` in mlp.rs).
const NARROW: usize = 8;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Algo {
    SacModern,
    SacPaper,
    Td3,
    Ddpg,
}

impl Algo {
    fn name(self) -> &'static str {
        match self {
            Algo::SacModern => "sac_modern",
            Algo::SacPaper => "sac_paper",
            Algo::Td3 => "td3",
            Algo::Ddpg => "ddpg",
        }
    }

    fn build(self, hidden: usize, batch: usize, rng: &mut ChaCha8Rng) -> Box<dyn Agent> {
        let h = vec![hidden, hidden];
        let sac = SacConfig {
            hidden: h.clone(),
            tau: 0.005, // as bench/sac_update_torch.py (the paper's; rlpath's default is 0.01)
            ..SacConfig::default()
        };
        match self {
            Algo::SacModern => Box::new(Sac::new(SacForm::Modern, sac, OBS, ACT, batch, rng)),
            Algo::SacPaper => Box::new(Sac::new(SacForm::Paper, sac, OBS, ACT, batch, rng)),
            Algo::Td3 => Box::new(Td3::new(
                "td3",
                Td3Config {
                    hidden: h,
                    ..Td3Config::default()
                },
                OBS,
                ACT,
                batch,
                rng,
            )),
            Algo::Ddpg => Box::new(Td3::new(
                "ddpg",
                Td3Config {
                    hidden: h,
                    ..Td3Config::ddpg()
                },
                OBS,
                ACT,
                batch,
                rng,
            )),
        }
    }
}

// ---------------------------------------------------------------------------------------
// The products of one update.
// ---------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
enum Kind {
    /// `Z[B, out] = X[B, in] W[out, in]^T`.
    Fwd,
    /// `dX[B, in] = dZ[B, out] W[out, in]`.
    Dx,
    /// `dW[out, in] += dZ[B, out]^T X[B, in]`.
    Dw,
}

#[derive(Clone, Copy, Debug)]
struct Product {
    kind: Kind,
    batch: usize,
    inp: usize,
    out: usize,
}

impl Product {
    fn macs(&self) -> u64 {
        (self.batch * self.inp * self.out) as u64
    }
    /// Runs on the `gemm` crate in the update (else on a hand-written kernel).
    fn general(&self) -> bool {
        self.batch > NARROW && self.inp > NARROW && self.out > NARROW
    }
}

/// Appends the products of network passes over a batch.
struct Passes<'a> {
    batch: usize,
    list: &'a mut Vec<Product>,
}

impl Passes<'_> {
    fn push(&mut self, kind: Kind, inp: usize, out: usize) {
        self.list.push(Product {
            kind,
            batch: self.batch,
            inp,
            out,
        });
    }
    /// `F`: forward.
    fn f(&mut self, sizes: &[usize]) {
        for p in sizes.windows(2) {
            self.push(Kind::Fwd, p[0], p[1]);
        }
    }
    /// `Bw`: backward with weight gradients, no input gradient.
    fn bw(&mut self, sizes: &[usize]) {
        for (l, p) in sizes.windows(2).enumerate().rev() {
            self.push(Kind::Dw, p[0], p[1]);
            if l > 0 {
                self.push(Kind::Dx, p[0], p[1]);
            }
        }
    }
    /// `Bx`: backward for the input gradient only.
    fn bx(&mut self, sizes: &[usize]) {
        for p in sizes.windows(2).rev() {
            self.push(Kind::Dx, p[0], p[1]);
        }
    }
}

/// Every product of `updates` consecutive updates (the second value), in order.
fn products(algo: Algo, h: usize, batch: usize) -> (Vec<Product>, u32) {
    let sac_actor = [OBS, h, h, 2 * ACT];
    let det_actor = [OBS, h, h, ACT];
    let critic = [OBS + ACT, h, h, 1];
    let value = [OBS, h, h, 1];
    let mut list = Vec::new();
    let mut p = Passes {
        batch,
        list: &mut list,
    };
    let updates = match algo {
        Algo::SacModern => {
            p.f(&sac_actor); // a' ~ pi(s')
            p.f(&critic); // Q1_target(s', a')
            p.f(&critic); // Q2_target(s', a')
            p.f(&sac_actor); // a~ ~ pi(s)
            for _ in 0..2 {
                p.f(&critic); // Q_i(s, a)
                p.bw(&critic); // regression step
            }
            for _ in 0..2 {
                p.f(&critic); // Q_i(s, a~), updated critics
                p.bx(&critic); // d min Q / d a~
            }
            p.bw(&sac_actor); // actor step
            1
        }
        Algo::SacPaper => {
            p.f(&sac_actor); // a~ ~ pi(s)
            for _ in 0..2 {
                p.f(&critic); // Q_i(s, a~)
                p.bx(&critic); // d min Q / d a~
            }
            p.f(&value); // V(s)
            p.bw(&value); // value step
            p.f(&value); // V_target(s')
            for _ in 0..2 {
                p.f(&critic); // Q_i(s, a)
                p.bw(&critic); // regression step
            }
            p.bw(&sac_actor); // actor step
            1
        }
        Algo::Td3 | Algo::Ddpg => {
            let (n_critics, delay) = if algo == Algo::Td3 { (2, 2) } else { (1, 1) };
            for u in 1..=delay {
                p.f(&det_actor); // mu_target(s')
                for _ in 0..n_critics {
                    p.f(&critic); // Q_target_i(s', a')
                }
                for _ in 0..n_critics {
                    p.f(&critic); // Q_i(s, a)
                    p.bw(&critic); // regression step
                }
                if u == delay {
                    p.f(&det_actor); // mu(s)
                    p.f(&critic); // Q_1(s, mu(s))
                    p.bx(&critic); // d Q_1 / d a
                    p.bw(&det_actor); // actor step
                }
            }
            delay
        }
    };
    (list, updates)
}

/// FLOP of one update (averaged over the `updates` of the list).
fn flop_per_update(list: &[Product], updates: u32) -> u64 {
    2 * list.iter().map(Product::macs).sum::<u64>() / u64::from(updates)
}

// ---------------------------------------------------------------------------------------
// The gemm crate on the same products.
// ---------------------------------------------------------------------------------------

/// Operand buffers large enough for every product of the benchmark.
struct GemmBufs {
    a: Vec<f32>,
    b: Vec<f32>,
    c: Vec<f32>,
}

impl GemmBufs {
    fn new(len: usize) -> Self {
        let fill = |s: f32| (0..len).map(|i| s * ((i % 17) as f32 - 8.0)).collect();
        Self {
            a: fill(0.01),
            b: fill(0.02),
            c: vec![0.0; len],
        }
    }

    /// One product in the layout the layers use (row-major `[B, features]` batches,
    /// `[out, in]` weights).
    fn run(&mut self, p: &Product) {
        let (i, o) = (p.inp as isize, p.out as isize);
        // (m, n, k, dst (row stride, col stride), accumulate, lhs strides, rhs strides)
        let (m, n, k, dst, acc, lhs, rhs) = match p.kind {
            // Z[b, o] = X[b, :] . W[o, :]: X rows of `in`, W^T = (rs 1, cs in).
            Kind::Fwd => (p.batch, p.out, p.inp, (o, 1), false, (i, 1), (1, i)),
            // dX[b, i] = dZ[b, :] . W[:, i]: dZ rows of `out`, W rows of `in`.
            Kind::Dx => (p.batch, p.inp, p.out, (i, 1), false, (o, 1), (i, 1)),
            // dW[o, i] += dZ^T[o, :] . X[:, i]: dZ^T = (rs 1, cs out), X rows of `in`.
            Kind::Dw => (p.out, p.inp, p.batch, (i, 1), true, (1, o), (i, 1)),
        };
        assert!(self.c.len() >= m * n && self.a.len() >= m * k && self.b.len() >= k * n);
        // SAFETY: the strides address row-major or transposed m x k, k x n and m x n blocks
        // of the (large enough, asserted) buffers; dst does not alias lhs or rhs.
        unsafe {
            gemm::gemm(
                m,
                n,
                k,
                self.c.as_mut_ptr(),
                dst.1,
                dst.0,
                acc,
                self.a.as_ptr(),
                lhs.1,
                lhs.0,
                self.b.as_ptr(),
                rhs.1,
                rhs.0,
                1.0,
                1.0,
                false,
                false,
                false,
                gemm::Parallelism::None,
            )
        }
    }
}

// ---------------------------------------------------------------------------------------
// Fixed batches and timings.
// ---------------------------------------------------------------------------------------

fn batch(size: usize, rng: &mut ChaCha8Rng) -> Batch {
    common::random_batch(size, OBS, ACT, rng)
}

/// CPU time this thread has run (Linux: `CLOCK_THREAD_CPUTIME_ID`); `None` elsewhere.
/// On a busy machine it leaves out the time the thread waited for a core, so the summary
/// is computed from it; on a quiet one it equals the wall time.
fn thread_cpu() -> Option<Duration> {
    #[cfg(target_os = "linux")]
    {
        #[repr(C)]
        struct Timespec {
            sec: i64,
            nsec: i64,
        }
        extern "C" {
            fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut ts = Timespec { sec: 0, nsec: 0 };
        // SAFETY: glibc's clock_gettime with a valid clock id and a pointer to a timespec
        // (two 64-bit fields on 64-bit Linux), written before it returns.
        let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        if rc == 0 && cfg!(target_pointer_width = "64") {
            return Some(Duration::new(ts.sec as u64, ts.nsec as u32));
        }
    }
    None
}

/// Times a closure in wall and thread CPU time.
fn timed(f: impl FnOnce()) -> (Duration, Option<Duration>) {
    let c = thread_cpu();
    let t = Instant::now();
    f();
    let wall = t.elapsed();
    let cpu = thread_cpu().zip(c).map(|(b, a)| b.saturating_sub(a));
    (wall, cpu)
}

/// One timed call: iterations, wall seconds, CPU seconds.
type Sample = (u64, f64, Option<f64>);

/// Every timed call, per benchmark id, in order.
static SAMPLES_SEEN: Mutex<BTreeMap<String, Vec<Sample>>> = Mutex::new(BTreeMap::new());

fn record(id: &str, iters: u64, wall: Duration, cpu: Option<Duration>, per: u32) {
    let mut m = SAMPLES_SEEN.lock().unwrap_or_else(|e| e.into_inner());
    m.entry(id.to_string()).or_default().push((
        iters,
        wall.as_secs_f64() / f64::from(per),
        cpu.map(|c| c.as_secs_f64() / f64::from(per)),
    ));
}

/// Median seconds per iteration over the last [`SAMPLES`] calls (criterion's measurement
/// samples; the warm-up calls come first): (wall, CPU if measured).
fn seconds_per_iter(id: &str) -> Option<(f64, Option<f64>)> {
    let m = SAMPLES_SEEN.lock().unwrap_or_else(|e| e.into_inner());
    let v = m.get(id)?;
    let last = &v[v.len().saturating_sub(SAMPLES)..];
    let median = |mut x: Vec<f64>| {
        x.sort_by(f64::total_cmp);
        x.get(x.len() / 2).copied()
    };
    let wall = median(last.iter().map(|&(n, w, _)| w / n as f64).collect())?;
    let cpu: Option<Vec<f64>> = last
        .iter()
        .map(|&(n, _, c)| c.map(|c| c / n as f64))
        .collect();
    Some((wall, cpu.and_then(median)))
}

fn size_id(h: usize, b: usize) -> String {
    format!("h{h}_b{b}")
}

/// Checks the product list against the code: calls into the `gemm` crate over the list's
/// updates must equal its count of general-path products.
fn check_count(algo: Algo, h: usize, b: usize, data: &Batch) {
    let (list, updates) = products(algo, h, b);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut agent = algo.build(h, b, &mut rng);
    let before = alloc_audit::gemm_crate_calls();
    for _ in 0..updates {
        agent.update(data, &mut rng).expect("finite update");
    }
    let calls = alloc_audit::gemm_crate_calls() - before;
    let want = list.iter().filter(|p| p.general()).count() as u64;
    assert_eq!(
        calls,
        want,
        "{} {}: the update made {calls} gemm calls, the bench's product list has {want}: \
         update the list in benches/sac_update.rs",
        algo.name(),
        size_id(h, b)
    );
}

/// Per size, per algorithm: the update, then the same products through `gemm` (adjacent,
/// so that both see the same load on a busy machine); then the size's `h x h` product.
fn bench_all(c: &mut Criterion) {
    let hmax = *HIDDEN.iter().max().unwrap_or(&1);
    let bmax = *BATCHES.iter().max().unwrap_or(&1);
    let mut bufs = GemmBufs::new(hmax * hmax.max(bmax));
    for &b in &BATCHES {
        let data = batch(b, &mut ChaCha8Rng::seed_from_u64(42));
        for &h in &HIDDEN {
            let sid = size_id(h, b);
            for algo in ALGOS {
                check_count(algo, h, b, &data);
                let (list, updates) = products(algo, h, b);
                let mut g = c.benchmark_group(format!("{}/{sid}", algo.name()));
                g.sample_size(SAMPLES);
                g.throughput(Throughput::Elements(flop_per_update(&list, updates)));

                let id = format!("{}/{sid}/update", algo.name());
                let mut rng = ChaCha8Rng::seed_from_u64(1);
                let mut agent = algo.build(h, b, &mut rng);
                g.bench_function("update", |bench| {
                    bench.iter_custom(|iters| {
                        let mut diverged = false;
                        let (wall, cpu) = timed(|| {
                            for _ in 0..iters {
                                diverged |= agent.update(&data, &mut rng).is_err();
                            }
                        });
                        if diverged {
                            // After very many updates on the one fixed batch: start again
                            // (the sample is kept; its failed updates cost no less).
                            agent = algo.build(h, b, &mut rng);
                        }
                        record(&id, iters, wall, cpu, 1);
                        wall
                    })
                });

                let id = format!("{}/{sid}/gemm_same", algo.name());
                g.bench_function("gemm_same", |bench| {
                    bench.iter_custom(|iters| {
                        let (wall, cpu) = timed(|| {
                            for _ in 0..iters {
                                for p in &list {
                                    bufs.run(p);
                                }
                            }
                        });
                        // Per update: the list covers `updates` of them.
                        record(&id, iters, wall, cpu, updates);
                        wall / updates
                    })
                });
                g.finish();
            }

            let p = Product {
                kind: Kind::Fwd,
                batch: b,
                inp: h,
                out: h,
            };
            let mut g = c.benchmark_group("gemm_hxh");
            g.sample_size(SAMPLES);
            g.throughput(Throughput::Elements(2 * p.macs()));
            let id = format!("gemm_hxh/{sid}");
            g.bench_function(BenchmarkId::from_parameter(&sid), |bench| {
                bench.iter_custom(|iters| {
                    let (wall, cpu) = timed(|| {
                        for _ in 0..iters {
                            bufs.run(black_box(&p));
                        }
                    });
                    record(&id, iters, wall, cpu, 1);
                    wall
                })
            });
            g.finish();
        }
    }
}

fn summary(_: &mut Criterion) {
    let fewest = SAMPLES_SEEN
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .values()
        .map(Vec::len)
        .min();
    match fewest {
        None => return,
        Some(n) if n < SAMPLES => {
            // `cargo test --benches` runs each benchmark once: no figures to speak of.
            println!("(no summary: only {n} timed call(s) per benchmark, not a measurement)");
            return;
        }
        Some(_) => {}
    }
    // CPU time where every figure has it, else wall time.
    let mut all_cpu = true;
    let mut get = |id: &str| {
        let (w, c) = seconds_per_iter(id)?;
        all_cpu &= c.is_some();
        Some((w, c))
    };
    let mut rows = Vec::new();
    for &b in &BATCHES {
        for &h in &HIDDEN {
            let sid = size_id(h, b);
            let hxh = get(&format!("gemm_hxh/{sid}"));
            for algo in ALGOS {
                let Some(upd) = get(&format!("{}/{sid}/update", algo.name())) else {
                    continue;
                };
                let same = get(&format!("{}/{sid}/gemm_same", algo.name()));
                rows.push((algo, h, b, upd, same, hxh));
            }
        }
    }
    let pick = |(w, c): (f64, Option<f64>)| if all_cpu { c.unwrap_or(w) } else { w };
    let cell =
        |v: Option<f64>, prec: usize| v.map_or_else(|| "-".to_string(), |v| format!("{v:.prec$}"));
    println!();
    println!(
        "Update vs gemm, one thread: median of the last {SAMPLES} samples, in {} time. \
         GFLOP/s = 2 x the multiply-adds of every product / time.",
        if all_cpu { "thread CPU" } else { "wall" }
    );
    println!(
        "{:<11} {:>6} {:>5} {:>10} {:>10} {:>10} {:>10} {:>8} {:>10} {:>6} {:>9}",
        "algo",
        "hidden",
        "batch",
        "upd/s wall",
        "upd/s",
        "us/update",
        "MFLOP/upd",
        "GFLOP/s",
        "gemm same",
        "ratio",
        "gemm hxh"
    );
    for (algo, h, b, upd, same, hxh) in rows {
        let (list, updates) = products(algo, h, b);
        let flop = flop_per_update(&list, updates) as f64;
        let t = pick(upd);
        let same = same.map(pick);
        println!(
            "{:<11} {:>6} {:>5} {:>10.0} {:>10.0} {:>10.1} {:>10.2} {:>8.1} {:>10} {:>6} {:>9}",
            algo.name(),
            h,
            b,
            1.0 / upd.0,
            1.0 / t,
            t * 1e6,
            flop / 1e6,
            flop / t / 1e9,
            cell(same.map(|s| flop / s / 1e9), 1),
            cell(same.map(|s| s / t), 2),
            cell(hxh.map(|x| 2.0 * (b * h * h) as f64 / pick(x) / 1e9), 1),
        );
    }
    println!(
        "upd/s wall: updates per second of wall time; the other columns use {}. gemm same: \
         GFLOP/s of the same products through the gemm crate alone; ratio = GFLOP/s / gemm \
         same; gemm hxh: GFLOP/s of one [batch, hidden] x [hidden, hidden] product.",
        if all_cpu {
            "the thread's CPU time (equal to wall time on a quiet machine; on a busy one it \
             leaves out the waits for a core)"
        } else {
            "wall time"
        }
    );
}

criterion_group!(benches, bench_all, summary);
criterion_main!(benches);
