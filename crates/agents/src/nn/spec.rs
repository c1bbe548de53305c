//! The shape of a network: [`MlpSpec`] (layer widths and [`Activation`]s) and where each
//! layer's parameters sit in the flat parameter vector.

use serde::{Deserialize, Serialize};

use super::error::{NnError, NnErrorKind};

/// An element-wise nonlinearity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Activation {
    /// `a = z`.
    Identity,
    /// `a = max(z, 0)`; the derivative at 0 is taken as 0 (as PyTorch). NaN stays NaN.
    Relu,
    /// `a = tanh(z)`.
    Tanh,
}

/// The shape of an [`Mlp`](super::Mlp): layer widths and activations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MlpSpec {
    /// Widths `[in, h1, ..., out]`: at least two, none zero.
    pub sizes: Vec<usize>,
    /// Activation after every layer but the last.
    pub hidden: Activation,
    /// Activation after the last layer.
    pub output: Activation,
}

impl MlpSpec {
    /// A spec from its parts.
    pub fn new(sizes: impl Into<Vec<usize>>, hidden: Activation, output: Activation) -> Self {
        Self {
            sizes: sizes.into(),
            hidden,
            output,
        }
    }

    /// Checks that there are at least two sizes and none is zero.
    pub fn validate(&self) -> Result<(), NnError> {
        let reason = if self.sizes.len() < 2 {
            format!(
                "sizes {:?}: need at least an input and an output width",
                self.sizes
            )
        } else if self.sizes.contains(&0) {
            format!("sizes {:?}: a width is zero", self.sizes)
        } else if layout(&self.sizes).is_none() {
            format!("sizes {:?}: the parameter count overflows", self.sizes)
        } else {
            return Ok(());
        };
        Err(NnErrorKind::InvalidSpec { reason }.into())
    }

    /// Number of linear layers (`sizes.len() - 1`).
    pub fn num_layers(&self) -> usize {
        self.sizes.len().saturating_sub(1)
    }

    /// Number of parameters (weights and biases); 0 for an invalid spec.
    pub fn num_params(&self) -> usize {
        layout(&self.sizes).map_or(0, |(_, n)| n)
    }
}

/// Where one layer's parameters sit in the flat vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Layer {
    pub inp: usize,
    pub out: usize,
    /// Offset of the `[out, inp]` weight.
    pub w: usize,
    /// Offset of the `[out]` bias.
    pub b: usize,
}

impl Layer {
    pub fn w_range(&self) -> std::ops::Range<usize> {
        self.w..self.w + self.out * self.inp
    }
    pub fn b_range(&self) -> std::ops::Range<usize> {
        self.b..self.b + self.out
    }
}

/// Layer offsets and the total parameter count; `None` on overflow.
pub(super) fn layout(sizes: &[usize]) -> Option<(Vec<Layer>, usize)> {
    let mut layers = Vec::with_capacity(sizes.len().saturating_sub(1));
    let mut off = 0usize;
    for pair in sizes.windows(2) {
        let (inp, out) = (pair[0], pair[1]);
        let w = off;
        let b = w.checked_add(inp.checked_mul(out)?)?;
        off = b.checked_add(out)?;
        layers.push(Layer { inp, out, w, b });
    }
    Some((layers, off))
}
