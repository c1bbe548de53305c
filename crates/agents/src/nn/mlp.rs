//! Dense multilayer perceptrons with explicit forward and backward passes.
//!
//! An [`Mlp`] is a stack of linear layers `z = x W^T + b` (weights `[out, in]` row-major, as
//! PyTorch's `nn.Linear`), each followed by an [`Activation`](super::Activation): the hidden one between layers,
//! the output one after the last. All parameters live in one flat vector, in the order
//! `layer 0 weight, layer 0 bias, layer 1 weight, ...`, so an optimizer or a Polyak update
//! is a loop over one slice.
//!
//! Activations and gradient scratch live in an [`MlpWork`], allocated once for a maximum
//! batch: [`Mlp::forward`] and [`Mlp::backward`] never allocate. The matrix products go to
//! the hand-written kernels when a side is narrow (the input layer, a 1-wide head, a tiny
//! batch) and to the `gemm` crate otherwise (see `kernels.rs`); the layer passes are in
//! `layer_ops.rs`, the shape ([`MlpSpec`]) in `spec.rs`.

use rand::Rng;

use super::error::NnError;
use super::layer_ops::{
    activation_backward, bias_activation, linear_backward_input, linear_backward_weight,
    linear_forward, NARROW,
};
use super::scalar::Scalar;
use super::spec::{layout, Layer, MlpSpec};
use crate::helper::{Helper, WORTH_SHARING};

/// A dense multilayer perceptron over `f32` (training) or `f64` (gradient checks).
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp<T: Scalar = f32> {
    spec: MlpSpec,
    params: Vec<T>,
    layers: Vec<Layer>,
}

impl<T: Scalar> Mlp<T> {
    /// A network with PyTorch's default `nn.Linear` initialisation: every weight and bias of
    /// a layer with `fan_in` inputs drawn from `U(-1/sqrt(fan_in), 1/sqrt(fan_in))`, in
    /// parameter order (drawn in `f64`, so `f32` and `f64` networks from the same seed agree
    /// to rounding). Deterministic for a given `rng` state.
    ///
    /// # Panics
    /// If the spec is invalid (see [`MlpSpec::validate`]; [`Mlp::try_new`] returns the error).
    pub fn new(spec: MlpSpec, rng: &mut impl Rng) -> Self {
        match Self::try_new(spec, rng) {
            Ok(mlp) => mlp,
            Err(e) => panic!("Mlp::new: {e}"),
        }
    }

    /// As [`Mlp::new`], returning an invalid spec as an error.
    pub fn try_new(spec: MlpSpec, rng: &mut impl Rng) -> Result<Self, NnError> {
        spec.validate()?;
        let mut mlp = Self::zeros(spec)?;
        for layer in mlp.layers.clone() {
            let bound = 1.0 / (layer.inp as f64).sqrt();
            for p in &mut mlp.params[layer.w..layer.b + layer.out] {
                *p = T::from_f64(rng.random_range(-bound..bound));
            }
        }
        Ok(mlp)
    }

    /// A network with every parameter zero.
    pub fn zeros(spec: MlpSpec) -> Result<Self, NnError> {
        spec.validate()?;
        let Some((layers, n)) = layout(&spec.sizes) else {
            unreachable!("validate() checks the layout");
        };
        Ok(Self {
            spec,
            params: vec![T::ZERO; n],
            layers,
        })
    }

    /// A network with the given flat parameters (layout as [`Mlp::params`]).
    pub fn from_params(spec: MlpSpec, params: Vec<T>) -> Result<Self, NnError> {
        let mut mlp = Self::zeros(spec)?;
        if params.len() != mlp.params.len() {
            return Err(NnError::length(
                "Mlp parameters",
                mlp.params.len(),
                params.len(),
            ));
        }
        mlp.params = params;
        Ok(mlp)
    }

    /// The same network in another precision (`f64` -> `f32` rounds to nearest).
    pub fn cast<U: Scalar>(&self) -> Mlp<U> {
        Mlp {
            spec: self.spec.clone(),
            params: self
                .params
                .iter()
                .map(|&p| U::from_f64(p.to_f64()))
                .collect(),
            layers: self.layers.clone(),
        }
    }

    /// The shape of the network.
    pub fn spec(&self) -> &MlpSpec {
        &self.spec
    }

    /// Input width.
    pub fn in_dim(&self) -> usize {
        self.spec.sizes[0]
    }

    /// Output width.
    pub fn out_dim(&self) -> usize {
        self.spec.sizes[self.spec.sizes.len() - 1]
    }

    /// Number of linear layers.
    pub fn num_layers(&self) -> usize {
        self.layers.len()
    }

    /// Multiply-adds of one row's forward pass (the weights' count).
    pub fn macs_per_row(&self) -> usize {
        self.layers.iter().map(|l| l.inp * l.out).sum()
    }

    /// Number of parameters.
    pub fn num_params(&self) -> usize {
        self.params.len()
    }

    /// All parameters, flat: layer 0 weight `[out, in]` row-major, layer 0 bias `[out]`,
    /// layer 1 weight, ...
    pub fn params(&self) -> &[T] {
        &self.params
    }

    /// All parameters, mutable (same layout as [`Mlp::params`]).
    pub fn params_mut(&mut self) -> &mut [T] {
        &mut self.params
    }

    /// Layer `l`'s weight, `[out, in]` row-major.
    ///
    /// # Panics
    /// If `l >= num_layers()`.
    pub fn weight(&self, l: usize) -> &[T] {
        &self.params[self.layers[l].w_range()]
    }

    /// Layer `l`'s bias, `[out]`.
    ///
    /// # Panics
    /// If `l >= num_layers()`.
    pub fn bias(&self, l: usize) -> &[T] {
        &self.params[self.layers[l].b_range()]
    }

    /// Layer `l`'s weight, mutable.
    ///
    /// # Panics
    /// If `l >= num_layers()`.
    pub fn weight_mut(&mut self, l: usize) -> &mut [T] {
        let r = self.layers[l].w_range();
        &mut self.params[r]
    }

    /// Layer `l`'s bias, mutable.
    ///
    /// # Panics
    /// If `l >= num_layers()`.
    pub fn bias_mut(&mut self, l: usize) -> &mut [T] {
        let r = self.layers[l].b_range();
        &mut self.params[r]
    }

    /// Forward pass of a batch. `x` is `[batch, in]` row-major; returns `[batch, out]`.
    /// The activations needed by [`Mlp::backward`] stay in `work`.
    ///
    /// # Panics
    /// If `work` was made for another spec, `batch > work.max_batch()`, or
    /// `x.len() != batch * in_dim()`: programming errors.
    pub fn forward<'w>(&self, x: &[T], batch: usize, work: &'w mut MlpWork<T>) -> &'w [T] {
        work.check(&self.spec, batch);
        assert_eq!(
            x.len(),
            batch * self.in_dim(),
            "Mlp::forward: input has {} values, expected batch {batch} x in {}",
            x.len(),
            self.in_dim()
        );
        let MlpWork {
            acts,
            act_off,
            wt,
            batch: done,
            ..
        } = work;
        *done = None;
        acts[..x.len()].copy_from_slice(x);
        let n_layers = self.layers.len();
        for (l, layer) in self.layers.iter().enumerate() {
            let (left, right) = acts.split_at_mut(act_off[l + 1]);
            let x = &left[act_off[l]..act_off[l] + batch * layer.inp];
            let z = &mut right[..batch * layer.out];
            let act = if l + 1 == n_layers {
                self.spec.output
            } else {
                self.spec.hidden
            };
            let (w, b) = (&self.params[layer.w_range()], &self.params[layer.b_range()]);
            if !linear_forward(batch, *layer, x, w, b, act, wt, z) {
                bias_activation(z, b, act);
            }
        }
        *done = Some(batch);
        let start = act_off[n_layers];
        &acts[start..start + batch * self.out_dim()]
    }

    /// Backward pass for the batch of the last [`Mlp::forward`] with `work`.
    ///
    /// `grad_out` is dL/d(output), `[batch, out]`. Parameter gradients (length
    /// [`Mlp::num_params`], layout as [`Mlp::params`]) are ADDED to `param_grads`: the caller
    /// zeroes it. Input gradients `[batch, in]` OVERWRITE `input_grads`. With
    /// `param_grads = None` no weight gradient is computed at all (an actor step needs only
    /// the critic's input gradient); with both `None` this returns at once.
    ///
    /// # Panics
    /// If no forward pass was run with `work` (or it was made for another spec), or a slice
    /// has the wrong length: programming errors.
    pub fn backward(
        &self,
        work: &mut MlpWork<T>,
        grad_out: &[T],
        param_grads: Option<&mut [T]>,
        input_grads: Option<&mut [T]>,
    ) {
        self.backward_with(work, grad_out, param_grads, input_grads, None);
    }

    /// [`Mlp::backward`], with each layer's weight gradient computed on `helper` while this
    /// thread computes the gradient flowing to the layer below (the two products of a
    /// layer's backward are independent, and cost the same). Each product does exactly the
    /// arithmetic it does on one thread, into its own part of the gradients, so the
    /// results are the same bit for bit.
    pub(crate) fn backward_with(
        &self,
        work: &mut MlpWork<T>,
        grad_out: &[T],
        mut param_grads: Option<&mut [T]>,
        mut input_grads: Option<&mut [T]>,
        helper: Option<&Helper>,
    ) {
        assert!(
            work.sizes == self.spec.sizes,
            "Mlp::backward: MlpWork made for sizes {:?}, network has {:?}",
            work.sizes,
            self.spec.sizes
        );
        let Some(batch) = work.batch else {
            panic!("Mlp::backward: no forward pass was run with this MlpWork");
        };
        assert_eq!(
            grad_out.len(),
            batch * self.out_dim(),
            "Mlp::backward: grad_out has {} values, expected batch {batch} x out {}",
            grad_out.len(),
            self.out_dim()
        );
        if let Some(g) = &param_grads {
            assert_eq!(
                g.len(),
                self.num_params(),
                "Mlp::backward: param_grads length"
            );
        }
        if let Some(g) = &input_grads {
            assert_eq!(
                g.len(),
                batch * self.in_dim(),
                "Mlp::backward: input_grads length"
            );
        }
        if param_grads.is_none() && input_grads.is_none() {
            return;
        }
        let MlpWork {
            acts,
            act_off,
            grad_a,
            grad_b,
            wt,
            ..
        } = work;
        let (mut cur, mut next) = (grad_a, grad_b);
        let n_layers = self.layers.len();
        let last = self.layers[n_layers - 1];
        let n = batch * last.out;
        cur[..n].copy_from_slice(grad_out);
        let a_out = &acts[act_off[n_layers]..act_off[n_layers] + n];
        let db = param_grads.as_deref_mut().map(|g| &mut g[last.b_range()]);
        activation_backward(&mut cur[..n], a_out, self.spec.output, db);
        let hidden = self.spec.hidden;
        for l in (0..n_layers).rev() {
            let layer = self.layers[l];
            let dz = &cur[..batch * layer.out];
            let x = &acts[act_off[l]..act_off[l] + batch * layer.inp];
            let w = &self.params[layer.w_range()];
            // This layer's weight gradient, and the bias gradient of the layer below (which
            // lies before it in the parameters).
            let (below, dw) = match param_grads.as_deref_mut() {
                Some(g) => {
                    let (left, right) = g.split_at_mut(layer.w);
                    let db = (l > 0).then(|| &mut left[self.layers[l - 1].b_range()]);
                    (db, Some(&mut right[..layer.out * layer.inp]))
                }
                None => (None, None),
            };
            let down: Option<&mut [T]> = if l > 0 {
                Some(&mut next[..batch * layer.inp])
            } else {
                input_grads.as_deref_mut()
            };
            let input_side = |da: &mut [T], wt: &mut Vec<T>| {
                linear_backward_input(batch, layer, dz, w, wt, da);
                if l > 0 {
                    activation_backward(da, x, hidden, below);
                }
            };
            let weight_side = |dw: &mut [T]| linear_backward_weight(batch, layer, dz, x, dw);
            let helper = helper.filter(|_| batch * layer.inp * layer.out >= WORTH_SHARING);
            match (down, dw, helper) {
                (Some(da), Some(dw), Some(h)) => {
                    h.join(|| input_side(da, wt), || weight_side(dw));
                }
                (down, dw, _) => {
                    if let Some(dw) = dw {
                        weight_side(dw);
                    }
                    if let Some(da) = down {
                        input_side(da, wt);
                    }
                }
            }
            if l > 0 {
                std::mem::swap(&mut cur, &mut next);
            }
        }
    }
}

/// Preallocated activations and gradient scratch for one network shape and a maximum batch.
/// One per network and concurrent use (an online and a target network each need their own
/// if both activations must survive).
#[derive(Clone, Debug)]
pub struct MlpWork<T: Scalar = f32> {
    sizes: Vec<usize>,
    max_batch: usize,
    /// Batch of the last completed forward pass.
    batch: Option<usize>,
    /// Input copy and every layer's activation, `[max_batch, sizes[l]]` at `act_off[l]`.
    acts: Vec<T>,
    act_off: Vec<usize>,
    /// Two gradient buffers `[max_batch, max(sizes[1..])]`, used in turn.
    grad_a: Vec<T>,
    grad_b: Vec<T>,
    /// A transposed weight of a narrow-input layer.
    wt: Vec<T>,
}

impl<T: Scalar> MlpWork<T> {
    /// Buffers for networks of `spec`'s shape and batches up to `max_batch`.
    pub fn new(spec: &MlpSpec, max_batch: usize) -> Self {
        let sizes = spec.sizes.clone();
        let mut act_off = Vec::with_capacity(sizes.len() + 1);
        let mut off = 0;
        for &s in &sizes {
            act_off.push(off);
            off += max_batch * s;
        }
        act_off.push(off);
        let widest = sizes.iter().skip(1).copied().max().unwrap_or(0);
        let wt = sizes
            .windows(2)
            .filter(|p| p[0] <= NARROW)
            .map(|p| p[0] * p[1])
            .max()
            .unwrap_or(0);
        Self {
            sizes,
            max_batch,
            batch: None,
            acts: vec![T::ZERO; off],
            act_off,
            grad_a: vec![T::ZERO; max_batch * widest],
            grad_b: vec![T::ZERO; max_batch * widest],
            wt: vec![T::ZERO; wt],
        }
    }

    /// The largest batch these buffers hold.
    pub fn max_batch(&self) -> usize {
        self.max_batch
    }

    /// Batch of the last completed forward pass, if any.
    pub fn batch(&self) -> Option<usize> {
        self.batch
    }

    /// Output of the last forward pass, `[batch, out]` (empty before the first).
    pub fn output(&self) -> &[T] {
        let l = self.sizes.len().saturating_sub(1);
        let start = self.act_off[l];
        let n = self.batch.unwrap_or(0) * self.sizes.get(l).copied().unwrap_or(0);
        &self.acts[start..start + n]
    }

    /// Total elements held (for memory accounting and the allocation tests).
    pub fn capacity(&self) -> usize {
        self.acts.capacity() + self.grad_a.capacity() + self.grad_b.capacity() + self.wt.capacity()
    }

    fn check(&self, spec: &MlpSpec, batch: usize) {
        assert!(
            self.sizes == spec.sizes,
            "MlpWork made for sizes {:?}, network has {:?}",
            self.sizes,
            spec.sizes
        );
        assert!(
            batch <= self.max_batch,
            "batch {batch} exceeds the MlpWork's max_batch {}",
            self.max_batch
        );
    }
}
