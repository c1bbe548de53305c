//! The hot path of the networks never allocates: forward, backward (with and without
//! parameter gradients), Adam and Polyak, counted by a global allocator.
//!
//! Allocations are counted per thread (tests run side by side). The `gemm` crate allocates
//! a little scratch inside each general-path call; those allocations are counted
//! separately (the library marks its calls into `gemm`) and reported, not failed.

use rand::SeedableRng;
use rlpath_agents::nn::{
    alloc_audit, polyak, Activation, Adam, AdamConfig, Mlp, MlpSpec, MlpWork, Scalar,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
    static OURS: Cell<u64> = const { Cell::new(0) };
    static IN_GEMM: Cell<u64> = const { Cell::new(0) };
}

fn record() {
    if ON.try_with(Cell::get).unwrap_or(false) {
        let counter = if alloc_audit::inside_gemm_crate() {
            &IN_GEMM
        } else {
            &OURS
        };
        let _ = counter.try_with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: forwards to the system allocator unchanged; the counting touches only
// const-initialised thread-locals without destructors, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record();
        // SAFETY: same contract as ours.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        record();
        // SAFETY: same contract as ours.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record();
        // SAFETY: same contract as ours.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as ours.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` with counting on; returns (our allocations, allocations inside gemm).
fn count(f: impl FnOnce()) -> (u64, u64) {
    OURS.with(|c| c.set(0));
    IN_GEMM.with(|c| c.set(0));
    ON.with(|c| c.set(true));
    f();
    ON.with(|c| c.set(false));
    (OURS.with(Cell::get), IN_GEMM.with(Cell::get))
}

/// Buffers of one network and its optimizer, allocated up front.
struct Net<T: Scalar> {
    online: Mlp<T>,
    target: Mlp<T>,
    work: MlpWork<T>,
    adam: Adam<T>,
    grads: Vec<T>,
    grad_out: Vec<T>,
    input_grads: Vec<T>,
    x: Vec<T>,
}

impl<T: Scalar> Net<T> {
    fn new(spec: MlpSpec, batch: usize, seed: u64) -> Self {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let online = Mlp::<T>::new(spec.clone(), &mut rng);
        let n = online.num_params();
        Self {
            target: online.clone(),
            work: MlpWork::new(&spec, batch),
            adam: Adam::new(AdamConfig::default(), n),
            grads: vec![T::ZERO; n],
            grad_out: vec![T::from_f64(0.01); batch * spec.sizes[spec.sizes.len() - 1]],
            input_grads: vec![T::ZERO; batch * spec.sizes[0]],
            x: (0..batch * spec.sizes[0])
                .map(|i| T::from_f64((i % 17) as f64 / 17.0 - 0.5))
                .collect(),
            online,
        }
    }

    /// One update as SAC/TD3 do it, plus an actor-step style backward and acting at batch 1.
    fn update(&mut self, batch: usize) {
        let Net {
            online,
            target,
            work,
            adam,
            grads,
            grad_out,
            input_grads,
            x,
        } = self;
        let (in_dim, out_dim) = (online.in_dim(), online.out_dim());
        let (x, grad_out) = (&x[..batch * in_dim], &grad_out[..batch * out_dim]);
        let input_grads = &mut input_grads[..batch * in_dim];
        let y = online.forward(x, batch, work);
        std::hint::black_box(y);
        grads.fill(T::ZERO);
        online.backward(work, grad_out, Some(grads), Some(input_grads));
        online.backward(work, grad_out, None, Some(input_grads));
        adam.step(online.params_mut(), grads);
        polyak(target.params_mut(), online.params(), T::from_f64(0.005));
        std::hint::black_box(target.forward(&x[..in_dim], 1, work));
    }
}

fn no_allocation<T: Scalar>() {
    let batch = 256;
    let mut critic = Net::<T>::new(
        MlpSpec::new([6, 128, 128, 1], Activation::Relu, Activation::Identity),
        batch,
        1,
    );
    let mut actor = Net::<T>::new(
        MlpSpec::new([4, 128, 128, 4], Activation::Relu, Activation::Tanh),
        batch,
        2,
    );
    let mut small = Net::<T>::new(
        MlpSpec::new([3, 5, 2], Activation::Tanh, Activation::Identity),
        7,
        3,
    );
    // Warm-up: gemm initialises a thread-local scratch buffer on first use.
    critic.update(batch);
    actor.update(batch);
    small.update(7);
    let capacity = critic.work.capacity() + actor.work.capacity();
    let calls_before = alloc_audit::gemm_crate_calls();
    let (ours, in_gemm) = count(|| {
        for _ in 0..3 {
            critic.update(batch);
            actor.update(batch);
            small.update(7);
            small.update(3);
        }
    });
    let calls = alloc_audit::gemm_crate_calls() - calls_before;
    eprintln!(
        "{}: {ours} allocations outside gemm; {in_gemm} inside {calls} gemm calls",
        std::any::type_name::<T>()
    );
    assert_eq!(ours, 0, "the networks' hot path allocated {ours} times");
    assert_eq!(capacity, critic.work.capacity() + actor.work.capacity());
    assert!(calls > 0, "the wide layers go through gemm");
}

#[test]
fn nn_hot_path_does_not_allocate_f32() {
    no_allocation::<f32>();
}

#[test]
fn nn_hot_path_does_not_allocate_f64() {
    no_allocation::<f64>();
}

/// The counter itself works (so the tests above can fail).
#[test]
fn nn_allocation_counter_counts() {
    let (ours, _) = count(|| {
        std::hint::black_box(vec![1u8; 10]);
    });
    assert_eq!(ours, 1);
}
