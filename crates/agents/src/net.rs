//! Networks as the algorithms use them: an [`Mlp`] with its preallocated workspace and
//! input buffer ([`Net`]), plus gradients and an Adam optimiser when it is trained
//! ([`Trained`]). Critics take `[obs, action]` rows; [`Net::forward_pair`] builds them.

use rand::Rng;

use crate::helper::{join, Helper, WORTH_SHARING};
use crate::nn::{polyak, Activation, Adam, AdamConfig, Mlp, MlpSpec, MlpWork};

/// An MLP with everything one forward/backward pass over a batch needs.
pub struct Net {
    pub mlp: Mlp<f32>,
    work: MlpWork<f32>,
    /// Output of the last forward pass (`[batch, out]`).
    pub out: Vec<f32>,
    /// Concatenated `[obs, action]` rows for critics.
    input: Vec<f32>,
    /// `dL/d input` of the last [`Net::input_grad`] (`[batch, in]`).
    pub grad_in: Vec<f32>,
    /// When set, [`Net::forward`] reads rows of `full_dim` values and feeds the network
    /// only these columns (an actor that sees part of the agent's input).
    columns: Option<(Vec<usize>, usize)>,
    /// A second workspace, for a forward pass on another thread beside the main one
    /// ([`Net::forward_two`]); made by [`Net::reserve_spare`].
    spare: Option<Box<Spare>>,
}

/// The buffers of one forward pass.
struct Spare {
    work: MlpWork<f32>,
    out: Vec<f32>,
    input: Vec<f32>,
}

/// `x`'s rows as the network sees them: all of each row, or the selected `columns` of it,
/// gathered into `input`.
fn select<'a>(
    columns: &Option<(Vec<usize>, usize)>,
    x: &'a [f32],
    batch: usize,
    input: &'a mut [f32],
) -> &'a [f32] {
    match columns {
        None => x,
        Some((cols, full)) => {
            let w = cols.len();
            for r in 0..batch {
                let row = &x[r * full..(r + 1) * full];
                for (d, &c) in input[r * w..(r + 1) * w].iter_mut().zip(cols) {
                    *d = row[c];
                }
            }
            &input[..batch * w]
        }
    }
}

impl Net {
    /// A network of `sizes` (ReLU between layers, `output` last) for batches up to
    /// `max_batch`, initialised from `rng`.
    pub fn new(
        sizes: Vec<usize>,
        output: Activation,
        max_batch: usize,
        rng: &mut impl Rng,
    ) -> Self {
        let spec = MlpSpec {
            sizes,
            hidden: Activation::Relu,
            output,
        };
        let mlp = Mlp::new(spec.clone(), rng);
        Self::from_mlp(mlp, max_batch)
    }

    /// Wraps an existing network (a copy for a target network, say).
    pub fn from_mlp(mlp: Mlp<f32>, max_batch: usize) -> Self {
        let (i, o) = (mlp.in_dim(), mlp.out_dim());
        Self {
            work: MlpWork::new(mlp.spec(), max_batch),
            out: vec![0.0; max_batch * o],
            input: vec![0.0; max_batch * i],
            grad_in: vec![0.0; max_batch * i],
            mlp,
            columns: None,
            spare: None,
        }
    }

    /// Makes [`Net::forward`] take rows of `full_dim` values of which the network sees
    /// `columns` (as many as its input), in that order.
    ///
    /// # Panics
    /// If the number of columns is not the network's input size or one is out of range.
    pub fn with_columns(mut self, columns: Vec<usize>, full_dim: usize) -> Self {
        assert_eq!(columns.len(), self.mlp.in_dim(), "one column per input");
        assert!(columns.iter().all(|&c| c < full_dim), "column out of range");
        self.columns = Some((columns, full_dim));
        self
    }

    /// A copy of the parameters with its own workspace (target networks).
    pub fn duplicate(&self, max_batch: usize) -> Self {
        let mut net = Self::from_mlp(self.mlp.clone(), max_batch);
        net.columns = self.columns.clone();
        net
    }

    /// Forward pass over `batch` rows of `x`; the result is in `self.out[..batch * out]`.
    /// [`Net::forward`] over `rows` rows of `row_len` numbers each (`x` row after row),
    /// in batches of at most the workspace's size: `f(row, output)` for every row, in
    /// order.
    pub fn forward_rows(
        &mut self,
        x: &[f32],
        rows: usize,
        row_len: usize,
        mut f: impl FnMut(usize, &[f32]),
    ) {
        let o = self.mlp.out_dim();
        let chunk = self.work.max_batch().max(1);
        let mut done = 0;
        while done < rows {
            let k = chunk.min(rows - done);
            let y = self.forward(&x[done * row_len..(done + k) * row_len], k);
            for (r, out) in y.chunks_exact(o).enumerate() {
                f(done + r, out);
            }
            done += k;
        }
    }

    pub fn forward(&mut self, x: &[f32], batch: usize) -> &[f32] {
        let o = self.mlp.out_dim();
        let x = select(&self.columns, x, batch, &mut self.input);
        let y = self.mlp.forward(x, batch, &mut self.work);
        self.out[..batch * o].copy_from_slice(&y[..batch * o]);
        &self.out[..batch * o]
    }

    /// Allocates the second workspace of [`Net::forward_two`] (once; it is kept).
    pub(crate) fn reserve_spare(&mut self) {
        if self.spare.is_none() {
            let max_batch = self.work.max_batch();
            self.spare = Some(Box::new(Spare {
                work: MlpWork::new(self.mlp.spec(), max_batch),
                out: vec![0.0; self.out.len()],
                input: vec![0.0; self.input.len()],
            }));
        }
    }

    /// Two forward passes with the same parameters: over `x` as [`Net::forward`] (its
    /// activations kept for a backward pass), and over `other`, whose output is returned
    /// second and whose activations are not kept. With a `helper` the two run side by
    /// side; either way each is the same arithmetic as alone.
    ///
    /// # Panics
    /// Unless [`Net::reserve_spare`] was called (a programming error).
    pub(crate) fn forward_two(
        &mut self,
        x: &[f32],
        other: &[f32],
        batch: usize,
        helper: Option<&Helper>,
    ) -> (&[f32], &[f32]) {
        let o = self.mlp.out_dim();
        let macs = self.mlp.macs_per_row();
        let Self {
            mlp,
            work,
            out,
            input,
            columns,
            spare,
            ..
        } = self;
        let Some(sp) = spare.as_deref_mut() else {
            panic!("Net::forward_two: no second workspace (call reserve_spare first)");
        };
        let mlp = &*mlp;
        let main = || {
            let y = mlp.forward(select(columns, x, batch, input), batch, work);
            out[..batch * o].copy_from_slice(&y[..batch * o]);
        };
        let Spare {
            work: w2,
            out: o2,
            input: i2,
        } = sp;
        let side = || {
            let y = mlp.forward(select(columns, other, batch, i2), batch, w2);
            o2[..batch * o].copy_from_slice(&y[..batch * o]);
        };
        join(helper.filter(|_| batch * macs >= WORTH_SHARING), main, side);
        (&out[..batch * o], &sp.out[..batch * o])
    }

    /// Forward pass over rows `[a_i, b_i]` (a critic's `[obs, action]`).
    pub fn forward_pair(
        &mut self,
        a: &[f32],
        a_dim: usize,
        b: &[f32],
        b_dim: usize,
        batch: usize,
    ) -> &[f32] {
        let w = a_dim + b_dim;
        debug_assert_eq!(w, self.mlp.in_dim());
        for r in 0..batch {
            self.input[r * w..r * w + a_dim].copy_from_slice(&a[r * a_dim..(r + 1) * a_dim]);
            self.input[r * w + a_dim..(r + 1) * w].copy_from_slice(&b[r * b_dim..(r + 1) * b_dim]);
        }
        let o = self.mlp.out_dim();
        let y = self
            .mlp
            .forward(&self.input[..batch * w], batch, &mut self.work);
        self.out[..batch * o].copy_from_slice(&y[..batch * o]);
        &self.out[..batch * o]
    }

    /// `dL/d input` for `dL/d output = grad_out` of the last forward pass, without the
    /// weight gradients; the result is in `self.grad_in[..batch * in]`.
    pub fn input_grad(&mut self, grad_out: &[f32], batch: usize) -> &[f32] {
        let i = self.mlp.in_dim();
        self.mlp.backward(
            &mut self.work,
            grad_out,
            None,
            Some(&mut self.grad_in[..batch * i]),
        );
        &self.grad_in[..batch * i]
    }

    /// Accumulates the weight gradients of the last forward pass into `grads`.
    pub fn param_grad(&mut self, grad_out: &[f32], grads: &mut [f32]) {
        self.param_grad_with(grad_out, grads, None);
    }

    /// [`Net::param_grad`], each layer's two products side by side with a `helper`
    /// ([`Mlp::backward_with`]: the same bits).
    pub(crate) fn param_grad_with(
        &mut self,
        grad_out: &[f32],
        grads: &mut [f32],
        helper: Option<&Helper>,
    ) {
        self.mlp
            .backward_with(&mut self.work, grad_out, Some(grads), None, helper);
    }

    /// Both: weight gradients into `grads` and `dL/d input` into `self.grad_in`.
    pub fn param_and_input_grad(&mut self, grad_out: &[f32], batch: usize, grads: &mut [f32]) {
        let i = self.mlp.in_dim();
        self.mlp.backward(
            &mut self.work,
            grad_out,
            Some(grads),
            Some(&mut self.grad_in[..batch * i]),
        );
    }

    /// Polyak-averages this (target) network towards `online`.
    pub fn track(&mut self, online: &Net, tau: f32) {
        polyak(self.mlp.params_mut(), online.mlp.params(), tau);
    }
}

/// A network that is trained: its gradients and its optimiser.
pub struct Trained {
    pub net: Net,
    pub grads: Vec<f32>,
    pub adam: Adam<f32>,
}

impl Trained {
    pub fn new(net: Net, lr: f64) -> Self {
        let n = net.mlp.num_params();
        Self {
            net,
            grads: vec![0.0; n],
            adam: Adam::new(
                AdamConfig {
                    lr,
                    ..AdamConfig::default()
                },
                n,
            ),
        }
    }

    /// Zeroes the gradients, back-propagates `grad_out` from the last forward pass and
    /// takes one Adam step.
    pub fn step(&mut self, grad_out: &[f32]) {
        self.step_with(grad_out, None);
    }

    /// [`Trained::step`], the backward pass's products side by side with a `helper`.
    pub(crate) fn step_with(&mut self, grad_out: &[f32], helper: Option<&Helper>) {
        self.grads.fill(0.0);
        self.net.param_grad_with(grad_out, &mut self.grads, helper);
        self.adam
            .step_with(self.net.mlp.params_mut(), &self.grads, helper);
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn passes_on_two_threads_give_the_bits_of_one() {
        let helper = Helper::new().expect("a thread");
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let batch = 40;
        // Hidden layers wide enough for `gemm`, a narrow input and head.
        let mut net = Net::new(vec![6, 48, 40, 3], Activation::Tanh, batch, &mut rng);
        net.reserve_spare();
        let x: Vec<f32> = (0..batch * 6)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        let other: Vec<f32> = (0..batch * 6)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        let g: Vec<f32> = (0..batch * 3)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        let n = net.mlp.num_params();
        // One thread, one pass after the other.
        let y_other = net.forward(&other, batch).to_vec();
        let y = net.forward(&x, batch).to_vec();
        let mut grads = vec![0.0; n];
        net.param_grad(&g, &mut grads);
        // Two threads.
        let (a, b) = net.forward_two(&x, &other, batch, Some(&helper));
        assert_eq!((a, b), (&y[..], &y_other[..]));
        let mut grads2 = vec![0.0; n];
        net.param_grad_with(&g, &mut grads2, Some(&helper));
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&grads), bits(&grads2));
        assert!(grads.iter().any(|&v| v != 0.0));
        // Without a helper, forward_two is the same too.
        let (a, b) = net.forward_two(&x, &other, batch, None);
        assert_eq!((a, b), (&y[..], &y_other[..]));
    }

    #[test]
    fn a_net_with_columns_sees_only_those_columns() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let full = Net::new(vec![3, 8, 2], Activation::Identity, 4, &mut rng);
        let mut picked = full.duplicate(4).with_columns(vec![4, 0, 2], 6);
        let mut plain = full.duplicate(4);
        // Two rows of six values; the network sees columns 4, 0 and 2 of each.
        let x = [0.1, 9.0, 0.3, 9.0, 0.5, 9.0, -0.2, 7.0, 0.4, 7.0, 0.6, 7.0];
        let seen = [0.5, 0.1, 0.3, 0.6, -0.2, 0.4];
        let want = plain.forward(&seen, 2).to_vec();
        assert_eq!(picked.forward(&x, 2), &want[..]);
        // Target copies keep the selection.
        let mut copy = picked.duplicate(4);
        assert_eq!(copy.forward(&x, 2), &want[..]);
    }
}
