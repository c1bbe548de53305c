//! Tests of [`Mlp`]: forward against a naive reference, every backward pass against central
//! finite differences in `f64`, accumulation, `f32`/`f64` agreement, determinism, tensors.

// Finite differences index parameters while mutating the network: range loops are clearer.
#![allow(clippy::needless_range_loop)]

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use Activation::{Identity, Relu, Tanh};

/// Naive forward in f64: returns every layer's pre-activation `z` and the output.
fn reference_forward(net: &Mlp<f64>, x: &[f64], batch: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let spec = net.spec();
    let mut a = x.to_vec();
    let mut zs = Vec::new();
    for l in 0..net.num_layers() {
        let (inp, out) = (spec.sizes[l], spec.sizes[l + 1]);
        let (w, b) = (net.weight(l), net.bias(l));
        let mut z = vec![0.0; batch * out];
        for r in 0..batch {
            for j in 0..out {
                let mut s = b[j];
                for k in 0..inp {
                    s += a[r * inp + k] * w[j * inp + k];
                }
                z[r * out + j] = s;
            }
        }
        let act = if l + 1 == net.num_layers() {
            spec.output
        } else {
            spec.hidden
        };
        a = z
            .iter()
            .map(|&v| match act {
                Identity => v,
                Relu => v.max(0.0),
                Tanh => v.tanh(),
            })
            .collect();
        let relu = act == Relu;
        zs.push(if relu { z } else { Vec::new() });
    }
    (zs, a)
}

/// `L = sum(r * net(x))`.
fn loss(net: &Mlp<f64>, x: &[f64], batch: usize, r: &[f64]) -> f64 {
    let (_, y) = reference_forward(net, x, batch);
    y.iter().zip(r).map(|(a, b)| a * b).sum()
}

fn random_vec(n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-1.0..1.0)).collect()
}

/// Relative error with a floor, so that gradients near zero are compared absolutely.
fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-3)
}

/// Finds a seed whose network and input keep every ReLU pre-activation away from the kink
/// (|z| >= 1e-3), so that a finite-difference step of 1e-5 never crosses it.
fn kink_free_case(spec: &MlpSpec, batch: usize) -> (Mlp<f64>, Vec<f64>, Vec<f64>) {
    for seed in 0..200u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut net = Mlp::<f64>::new(spec.clone(), &mut rng);
        // Larger biases than the default init push the activations off zero.
        for l in 0..net.num_layers() {
            for p in net.bias_mut(l) {
                *p += rng.random_range(-0.3..0.3);
            }
        }
        let x = random_vec(batch * spec.sizes[0], &mut rng);
        let r = random_vec(batch * spec.sizes[spec.sizes.len() - 1], &mut rng);
        let (zs, _) = reference_forward(&net, &x, batch);
        if zs.iter().flatten().all(|z| z.abs() >= 1e-3) {
            return (net, x, r);
        }
    }
    panic!("no kink-free seed for {spec:?} batch {batch}");
}

fn specs() -> Vec<MlpSpec> {
    vec![
        MlpSpec::new([1, 1], Identity, Identity),
        MlpSpec::new([1, 1], Relu, Tanh),
        MlpSpec::new([3, 5, 1], Relu, Identity),
        MlpSpec::new([2, 1, 3], Tanh, Relu),
        MlpSpec::new([6, 20, 20, 1], Relu, Identity),
        MlpSpec::new([4, 16, 9, 4], Tanh, Tanh),
        MlpSpec::new([12, 10, 11, 2], Relu, Tanh),
        MlpSpec::new([9, 17, 13, 10], Relu, Relu),
        MlpSpec::new([10, 33, 1], Identity, Identity),
    ]
}

/// Checks parameter and input gradients of `L = sum(r * net(x))` against central
/// differences, and the forward pass against the naive reference.
fn check_case(spec: &MlpSpec, batch: usize) {
    let (mut net, x, r) = kink_free_case(spec, batch);
    let mut work = MlpWork::new(spec, batch + 2);
    let y = net.forward(&x, batch, &mut work).to_vec();
    let (_, y_ref) = reference_forward(&net, &x, batch);
    for (a, b) in y.iter().zip(&y_ref) {
        assert!(
            (a - b).abs() < 1e-12,
            "{spec:?} b{batch}: forward {a} vs reference {b}"
        );
    }
    let mut pg = vec![0.0; net.num_params()];
    let mut ig = vec![f64::NAN; batch * net.in_dim()];
    net.backward(&mut work, &r, Some(&mut pg), Some(&mut ig));

    let h = 1e-5;
    for i in 0..net.num_params() {
        let p0 = net.params()[i];
        net.params_mut()[i] = p0 + h;
        let lp = loss(&net, &x, batch, &r);
        net.params_mut()[i] = p0 - h;
        let lm = loss(&net, &x, batch, &r);
        net.params_mut()[i] = p0;
        let fd = (lp - lm) / (2.0 * h);
        assert!(
            rel_err(pg[i], fd) < 1e-6,
            "{spec:?} batch {batch}: dL/dparam[{i}] = {} but finite difference {fd}",
            pg[i]
        );
    }
    let mut xp = x.clone();
    for i in 0..x.len() {
        xp[i] = x[i] + h;
        let lp = loss(&net, &xp, batch, &r);
        xp[i] = x[i] - h;
        let lm = loss(&net, &xp, batch, &r);
        xp[i] = x[i];
        let fd = (lp - lm) / (2.0 * h);
        assert!(
            rel_err(ig[i], fd) < 1e-6,
            "{spec:?} batch {batch}: dL/dx[{i}] = {} but finite difference {fd}",
            ig[i]
        );
    }
}

#[test]
fn gradcheck_all_specs_batch_1() {
    for spec in specs() {
        check_case(&spec, 1);
    }
}

#[test]
fn gradcheck_all_specs_batch_3() {
    for spec in specs() {
        check_case(&spec, 3);
    }
}

/// Batch 12 > the narrow threshold: the wide layers go through `gemm`.
#[test]
fn gradcheck_all_specs_batch_12() {
    for spec in specs() {
        check_case(&spec, 12);
    }
}

/// Full-size critic and actor shapes at a small batch, every kernel path at real widths.
#[test]
fn gradcheck_paper_shapes() {
    for spec in [
        MlpSpec::new([6, 128, 128, 1], Relu, Identity),
        MlpSpec::new([4, 128, 128, 4], Relu, Tanh),
    ] {
        let batch = 10;
        let (mut net, x, r) = kink_free_case(&spec, batch);
        let mut work = MlpWork::new(&spec, batch);
        net.forward(&x, batch, &mut work);
        let mut pg = vec![0.0; net.num_params()];
        let mut ig = vec![0.0; batch * net.in_dim()];
        net.backward(&mut work, &r, Some(&mut pg), Some(&mut ig));
        // A spread of parameters: the first and last of every tensor and a stride between.
        let h = 1e-5;
        for i in (0..net.num_params())
            .step_by(97)
            .chain([net.num_params() - 1])
        {
            let p0 = net.params()[i];
            net.params_mut()[i] = p0 + h;
            let lp = loss(&net, &x, batch, &r);
            net.params_mut()[i] = p0 - h;
            let lm = loss(&net, &x, batch, &r);
            net.params_mut()[i] = p0;
            let fd = (lp - lm) / (2.0 * h);
            assert!(
                rel_err(pg[i], fd) < 1e-6,
                "{spec:?}: param {i}: {} vs {fd}",
                pg[i]
            );
        }
        let mut xp = x.clone();
        for i in 0..x.len() {
            xp[i] = x[i] + h;
            let lp = loss(&net, &xp, batch, &r);
            xp[i] = x[i] - h;
            let lm = loss(&net, &xp, batch, &r);
            xp[i] = x[i];
            let fd = (lp - lm) / (2.0 * h);
            assert!(
                rel_err(ig[i], fd) < 1e-6,
                "{spec:?}: x[{i}]: {} vs {fd}",
                ig[i]
            );
        }
    }
}

/// A gradient check that must fail: a wrong gradient is caught (guards the checker).
#[test]
fn gradcheck_detects_a_wrong_gradient() {
    let spec = MlpSpec::new([3, 5, 1], Relu, Identity);
    let (net, x, r) = kink_free_case(&spec, 2);
    let mut work = MlpWork::new(&spec, 2);
    net.forward(&x, 2, &mut work);
    let mut pg = vec![0.0; net.num_params()];
    net.backward(&mut work, &r, Some(&mut pg), None);
    let i = 4;
    let h = 1e-5;
    let mut n2 = net.clone();
    n2.params_mut()[i] += h;
    let lp = loss(&n2, &x, 2, &r);
    n2.params_mut()[i] -= 2.0 * h;
    let lm = loss(&n2, &x, 2, &r);
    let fd = (lp - lm) / (2.0 * h);
    assert!(rel_err(pg[i], fd) < 1e-6);
    assert!(
        rel_err(pg[i] * (1.0 + 1e-5), fd) > 1e-6,
        "a 1e-5 relative error is noticed"
    );
}

#[test]
fn backward_accumulates_and_overwrites_input_grads() {
    let spec = MlpSpec::new([6, 20, 20, 1], Relu, Identity);
    for batch in [1, 12] {
        let (net, x, r1) = kink_free_case(&spec, batch);
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let r2 = random_vec(r1.len(), &mut rng);
        let sum: Vec<f64> = r1.iter().zip(&r2).map(|(a, b)| a + b).collect();
        let mut work = MlpWork::new(&spec, batch);
        net.forward(&x, batch, &mut work);

        let mut twice = vec![0.0; net.num_params()];
        let mut ig1 = vec![f64::NAN; batch * 6];
        net.backward(&mut work, &r1, Some(&mut twice), Some(&mut ig1));
        let mut ig2 = vec![f64::NAN; batch * 6];
        net.backward(&mut work, &r2, Some(&mut twice), Some(&mut ig2));

        let mut once = vec![0.0; net.num_params()];
        let mut ig = vec![f64::NAN; batch * 6];
        net.backward(&mut work, &sum, Some(&mut once), Some(&mut ig));
        for (a, b) in twice.iter().zip(&once) {
            assert!((a - b).abs() < 1e-12, "accumulated {a} vs {b}");
        }
        // Input grads were overwritten, not accumulated: ig1 + ig2 = ig.
        for ((a, b), c) in ig1.iter().zip(&ig2).zip(&ig) {
            assert!((a + b - c).abs() < 1e-12);
        }
        // Without parameter gradients the input gradients are the same.
        let mut ig_only = vec![f64::NAN; batch * 6];
        net.backward(&mut work, &sum, None, Some(&mut ig_only));
        assert_eq!(ig_only, ig);
        // With neither, nothing happens (and nothing panics).
        net.backward(&mut work, &sum, None, None);
    }
}

#[test]
fn work_reuse_across_batch_sizes() {
    let spec = MlpSpec::new([4, 16, 9, 4], Tanh, Identity);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let net = Mlp::<f64>::new(spec.clone(), &mut rng);
    let x = random_vec(20 * 4, &mut rng);
    let mut shared = MlpWork::new(&spec, 20);
    for batch in [20, 3, 1, 11] {
        let got = net.forward(&x[..batch * 4], batch, &mut shared).to_vec();
        let want = net
            .forward(&x[..batch * 4], batch, &mut MlpWork::new(&spec, batch))
            .to_vec();
        assert_eq!(got, want, "batch {batch}");
        assert_eq!(shared.output(), &got[..]);
    }
}

#[test]
fn same_seed_same_params_f32_matches_f64() {
    let spec = MlpSpec::new([6, 128, 128, 1], Relu, Identity);
    let a = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(5));
    let b = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(5));
    let c = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(6));
    assert_eq!(a, b);
    assert_ne!(a.params(), c.params());
    let d = Mlp::<f64>::new(spec, &mut ChaCha8Rng::seed_from_u64(5));
    assert_eq!(d.cast::<f32>(), a, "f32 init is the rounded f64 init");
}

#[test]
fn init_follows_pytorch_linear_bounds() {
    let spec = MlpSpec::new([6, 128, 128, 4], Relu, Identity);
    let net = Mlp::<f64>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(1));
    assert_eq!(
        net.num_params(),
        6 * 128 + 128 + 128 * 128 + 128 + 128 * 4 + 4
    );
    assert_eq!(net.num_params(), spec.num_params());
    for l in 0..3 {
        let bound = 1.0 / (spec.sizes[l] as f64).sqrt();
        for t in [net.weight(l), net.bias(l)] {
            assert!(t.iter().all(|p| p.abs() <= bound));
            if t.len() >= 100 {
                let max = t.iter().fold(0.0f64, |m, p| m.max(p.abs()));
                assert!(max > 0.9 * bound, "layer {l}: values fill the range");
                let mean = t.iter().sum::<f64>() / t.len() as f64;
                assert!(mean.abs() < 0.3 * bound, "layer {l}: mean {mean}");
            }
        }
    }
}

/// f32 and f64 networks with the same parameters agree, forward and backward, at the
/// paper's shapes and batch (the f32 path runs the SIMD kernels and gemm at full size).
#[test]
fn f32_and_f64_agree_at_paper_shapes() {
    for (spec, seed) in [
        (MlpSpec::new([6, 128, 128, 1], Relu, Identity), 11),
        (MlpSpec::new([4, 128, 128, 4], Relu, Tanh), 12),
        (MlpSpec::new([5, 100, 37, 3], Tanh, Identity), 13),
    ] {
        let batch = 256;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n64 = Mlp::<f64>::new(spec.clone(), &mut rng)
            .cast::<f32>()
            .cast::<f64>();
        let n32 = n64.cast::<f32>();
        let x64: Vec<f64> = random_vec(batch * n64.in_dim(), &mut rng)
            .iter()
            .map(|&v| v as f32 as f64)
            .collect();
        let r64: Vec<f64> = random_vec(batch * n64.out_dim(), &mut rng)
            .iter()
            .map(|&v| v as f32 as f64)
            .collect();
        let x32: Vec<f32> = x64.iter().map(|&v| v as f32).collect();
        let r32: Vec<f32> = r64.iter().map(|&v| v as f32).collect();
        let (mut w64, mut w32) = (MlpWork::new(&spec, batch), MlpWork::new(&spec, batch));
        let y64 = n64.forward(&x64, batch, &mut w64).to_vec();
        let y32 = n32.forward(&x32, batch, &mut w32).to_vec();
        for (a, b) in y32.iter().zip(&y64) {
            assert!(
                (*a as f64 - b).abs() < 1e-5 * (1.0 + b.abs()),
                "{spec:?}: forward {a} vs {b}"
            );
        }
        let (mut g64, mut g32) = (vec![0.0; n64.num_params()], vec![0.0f32; n32.num_params()]);
        let (mut i64_, mut i32_) = (vec![0.0; x64.len()], vec![0.0f32; x32.len()]);
        n64.backward(&mut w64, &r64, Some(&mut g64), Some(&mut i64_));
        n32.backward(&mut w32, &r32, Some(&mut g32), Some(&mut i32_));
        let scale = g64.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        for (i, (a, b)) in g32.iter().zip(&g64).enumerate() {
            assert!(
                (*a as f64 - b).abs() < 1e-5 * scale,
                "{spec:?}: param grad {i}: {a} vs {b}"
            );
        }
        let scale = i64_.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        for (a, b) in i32_.iter().zip(&i64_) {
            assert!(
                (*a as f64 - b).abs() < 1e-5 * scale,
                "{spec:?}: input grad {a} vs {b}"
            );
        }
    }
}

#[test]
fn invalid_specs_are_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for sizes in [vec![], vec![3], vec![3, 0, 1]] {
        let spec = MlpSpec::new(sizes.clone(), Relu, Identity);
        assert!(spec.validate().is_err(), "{sizes:?}");
        assert!(Mlp::<f32>::try_new(spec, &mut rng).is_err());
    }
    let e = Mlp::<f32>::from_params(MlpSpec::new([2, 2], Relu, Identity), vec![0.0; 5])
        .expect_err("len");
    assert!(e.to_string().contains("expected 6 values, found 5"), "{e}");
}

#[test]
#[should_panic(expected = "exceeds the MlpWork's max_batch")]
fn forward_beyond_max_batch_panics() {
    let spec = MlpSpec::new([2, 3, 1], Relu, Identity);
    let net = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(0));
    let mut work = MlpWork::new(&spec, 2);
    net.forward(&[0.0; 6], 3, &mut work);
}

#[test]
#[should_panic(expected = "no forward pass")]
fn backward_before_forward_panics() {
    let spec = MlpSpec::new([2, 3, 1], Relu, Identity);
    let net = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(0));
    let mut work = MlpWork::new(&spec, 2);
    net.backward(&mut work, &[0.0; 2], None, Some(&mut [0.0; 4]));
}

#[test]
fn spec_serde_roundtrip() {
    let spec = MlpSpec::new([4, 128, 128, 4], Relu, Tanh);
    let text = serde_json::to_string(&spec).expect("ser");
    assert_eq!(serde_json::from_str::<MlpSpec>(&text).expect("de"), spec);
}
