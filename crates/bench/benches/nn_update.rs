//! One network update (forward, backward, Adam) at the paper's shapes, and the raw `gemm`
//! products of the same shapes for comparison with the matrix-multiply limit.
//!
//! `cargo bench -p rlpath-bench --bench nn_update`
//!
//! Groups:
//! * `update/*`: forward + backward (parameter and input gradients) + Adam step of a critic
//!   `[6, 128, 128, 1]` and an actor `[4, 128, 128, 4]` at batch 256; throughput in FLOP
//!   (the multiply-adds of the three products per layer, 2 FLOP each).
//! * `forward/*`, `backward_input_only/*`: the parts (the actor step's critic pass).
//! * `gemm/*`: the `gemm` crate alone (one thread) on every product an update makes, in the
//!   same layouts; the sum of a network's `gemm/*` times is what its update would cost if
//!   everything ran at raw gemm speed.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::SeedableRng;
use rlpath_agents::nn::{Activation, Adam, AdamConfig, Mlp, MlpSpec, MlpWork};

const BATCH: usize = 256;

fn nets() -> [(&'static str, MlpSpec); 2] {
    [
        (
            "critic_6x128x128x1",
            MlpSpec::new([6, 128, 128, 1], Activation::Relu, Activation::Identity),
        ),
        (
            "actor_4x128x128x4",
            MlpSpec::new([4, 128, 128, 4], Activation::Relu, Activation::Tanh),
        ),
    ]
}

/// Multiply-add FLOP of forward (1 product per layer) and backward (2 per layer; the
/// input layer's input gradient included).
fn flops(spec: &MlpSpec, passes: u64) -> u64 {
    spec.sizes
        .windows(2)
        .map(|p| 2 * (BATCH * p[0] * p[1]) as u64 * passes)
        .sum()
}

fn bench_update(c: &mut Criterion) {
    let mut g = c.benchmark_group("update");
    for (name, spec) in nets() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut net: Mlp = Mlp::new(spec.clone(), &mut rng);
        let mut work = MlpWork::new(&spec, BATCH);
        let mut adam = Adam::new(AdamConfig::default(), net.num_params());
        let mut grads = vec![0.0f32; net.num_params()];
        let x: Vec<f32> = (0..BATCH * net.in_dim())
            .map(|i| ((i * 7919) % 1000) as f32 / 500.0 - 1.0)
            .collect();
        let gout = vec![0.01f32; BATCH * net.out_dim()];
        let mut gin = vec![0.0f32; BATCH * net.in_dim()];
        g.throughput(Throughput::Elements(flops(&spec, 3)));
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                black_box(net.forward(&x, BATCH, &mut work));
                grads.fill(0.0);
                net.backward(&mut work, &gout, Some(&mut grads), Some(&mut gin));
                adam.step(net.params_mut(), &grads);
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("forward");
    for (name, spec) in nets() {
        let net: Mlp = Mlp::new(spec.clone(), &mut rand_chacha::ChaCha8Rng::seed_from_u64(0));
        let mut work = MlpWork::new(&spec, BATCH);
        let x = vec![0.3f32; BATCH * net.in_dim()];
        g.throughput(Throughput::Elements(flops(&spec, 1)));
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                black_box(net.forward(&x, BATCH, &mut work));
            })
        });
        g.bench_function(BenchmarkId::new("batch1", name), |b| {
            b.iter(|| {
                black_box(net.forward(&x[..net.in_dim()], 1, &mut work));
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("backward_input_only");
    for (name, spec) in nets() {
        let net: Mlp = Mlp::new(spec.clone(), &mut rand_chacha::ChaCha8Rng::seed_from_u64(0));
        let mut work = MlpWork::new(&spec, BATCH);
        let x = vec![0.3f32; BATCH * net.in_dim()];
        let gout = vec![0.01f32; BATCH * net.out_dim()];
        let mut gin = vec![0.0f32; BATCH * net.in_dim()];
        net.forward(&x, BATCH, &mut work);
        g.throughput(Throughput::Elements(flops(&spec, 1)));
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| net.backward(&mut work, &gout, None, Some(&mut gin)))
        });
    }
    g.finish();
}

/// `C (+)= A B` through gemm with explicit strides (row stride, column stride).
#[allow(clippy::too_many_arguments)]
fn gemm_call(
    m: usize,
    n: usize,
    k: usize,
    c: &mut [f32],
    c_s: (isize, isize),
    a: &[f32],
    a_s: (isize, isize),
    b: &[f32],
    b_s: (isize, isize),
    accumulate: bool,
) {
    assert!(c.len() >= m * n && a.len() >= m * k && b.len() >= k * n);
    // SAFETY: the strides below address only row-major or transposed m x k, k x n and m x n
    // blocks of the (large enough, asserted) slices; c does not alias a or b.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            c.as_mut_ptr(),
            c_s.1,
            c_s.0,
            accumulate,
            a.as_ptr(),
            a_s.1,
            a_s.0,
            b.as_ptr(),
            b_s.1,
            b_s.0,
            1.0,
            1.0,
            false,
            false,
            false,
            gemm::Parallelism::None,
        )
    }
}

fn bench_gemm(c: &mut Criterion) {
    let mut g = c.benchmark_group("gemm");
    let a = vec![0.5f32; BATCH * 128];
    let b = vec![0.25f32; BATCH * 128];
    let mut out = vec![0.0f32; BATCH * 128];
    for (i, o) in [(6, 128), (128, 128), (128, 1), (4, 128), (128, 4)] {
        let (ii, oo) = (i as isize, o as isize);
        let fl = 2 * (BATCH * i * o) as u64;
        g.throughput(Throughput::Elements(fl));
        // forward: Z[b, o] = X[b, i] W[o, i]^T
        g.bench_function(
            BenchmarkId::new("fwd", format!("{BATCH}x{i}_x_{i}x{o}")),
            |bch| {
                bch.iter(|| {
                    gemm_call(
                        BATCH,
                        o,
                        i,
                        &mut out,
                        (oo, 1),
                        &a,
                        (ii, 1),
                        &b,
                        (1, ii),
                        false,
                    )
                })
            },
        );
        // input gradient: dX[b, i] = dZ[b, o] W[o, i]
        g.bench_function(
            BenchmarkId::new("dx", format!("{BATCH}x{o}_x_{o}x{i}")),
            |bch| {
                bch.iter(|| {
                    gemm_call(
                        BATCH,
                        i,
                        o,
                        &mut out,
                        (ii, 1),
                        &a,
                        (oo, 1),
                        &b,
                        (ii, 1),
                        false,
                    )
                })
            },
        );
        // weight gradient: dW[o, i] += dZ^T[o, b] X[b, i]
        g.bench_function(
            BenchmarkId::new("dw", format!("{o}x{BATCH}_x_{BATCH}x{i}")),
            |bch| {
                bch.iter(|| {
                    gemm_call(
                        o,
                        i,
                        BATCH,
                        &mut out,
                        (ii, 1),
                        &a,
                        (1, oo),
                        &b,
                        (ii, 1),
                        true,
                    )
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench_update, bench_gemm);
criterion_main!(benches);
