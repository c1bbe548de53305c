//! Typed tensors: [`Tensor`] (a name, a shape and row-major `f32` values) and
//! [`TensorMap`] (tensors by name). Agents hand their parameters and optimiser states out
//! as tensors and take them back from a map; run files store them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One named tensor: `data` holds the values of `shape` in row-major order (a scalar is
/// shape `[1]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tensor {
    pub name: String,
    pub shape: Vec<usize>,
    pub data: Vec<f32>,
}

impl Tensor {
    pub fn new(name: impl Into<String>, shape: Vec<usize>, data: Vec<f32>) -> Self {
        Self {
            name: name.into(),
            shape,
            data,
        }
    }

    /// A one-value tensor of shape `[1]`.
    pub fn scalar(name: impl Into<String>, value: f32) -> Self {
        Self::new(name, vec![1], vec![value])
    }

    /// A flat tensor of shape `[data.len()]`.
    pub fn flat(name: impl Into<String>, data: Vec<f32>) -> Self {
        let n = data.len();
        Self::new(name, vec![n], data)
    }

    /// How many values the shape holds (`None` when the product overflows).
    pub fn shape_len(&self) -> Option<usize> {
        self.shape
            .iter()
            .try_fold(1usize, |acc, &d| acc.checked_mul(d))
    }

    /// The data has exactly as many values as the shape.
    pub fn fits_shape(&self) -> bool {
        self.shape_len() == Some(self.data.len())
    }

    /// Every value is finite (no NaN, no infinity).
    pub fn is_finite(&self) -> bool {
        self.data.iter().all(|x| x.is_finite())
    }
}

/// The name of the first tensor holding a NaN or an infinity, if any: the check every run
/// file makes before it saves or uses tensors.
pub fn first_non_finite<'a>(tensors: impl IntoIterator<Item = &'a Tensor>) -> Option<&'a str> {
    tensors
        .into_iter()
        .find(|t| !t.is_finite())
        .map(|t| t.name.as_str())
}

/// Tensors by name, in name order: what is read back from a checkpoint, and what
/// `Agent::load_tensors` takes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TensorMap(BTreeMap<String, Tensor>);

impl TensorMap {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `tensor`, returning the one of the same name it replaces.
    pub fn insert(&mut self, tensor: Tensor) -> Option<Tensor> {
        self.0.insert(tensor.name.clone(), tensor)
    }

    pub fn get(&self, name: &str) -> Option<&Tensor> {
        self.0.get(name)
    }

    pub fn contains(&self, name: &str) -> bool {
        self.0.contains_key(name)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The tensors in name order.
    pub fn iter(&self) -> impl Iterator<Item = &Tensor> {
        self.0.values()
    }

    /// The tensors in name order, by value.
    pub fn into_tensors(self) -> Vec<Tensor> {
        self.0.into_values().collect()
    }
}

impl FromIterator<Tensor> for TensorMap {
    /// Later tensors replace earlier ones of the same name.
    fn from_iter<I: IntoIterator<Item = Tensor>>(iter: I) -> Self {
        let mut m = TensorMap::new();
        for t in iter {
            m.insert(t);
        }
        m
    }
}

impl<'a> IntoIterator for &'a TensorMap {
    type Item = &'a Tensor;
    type IntoIter = std::collections::btree_map::Values<'a, String, Tensor>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.values()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_and_finiteness() {
        let t = Tensor::new("w", vec![2, 3], vec![0.0; 6]);
        assert!(t.fits_shape() && t.is_finite());
        assert!(!Tensor::new("w", vec![2, 3], vec![0.0; 5]).fits_shape());
        assert_eq!(
            Tensor::new("w", vec![usize::MAX, 2], vec![]).shape_len(),
            None
        );
        let bad = Tensor::flat("b", vec![1.0, f32::NAN]);
        assert_eq!(bad.shape, vec![2]);
        let all = [t.clone(), bad, Tensor::scalar("c", f32::INFINITY)];
        assert_eq!(first_non_finite(&all), Some("b"));
        assert_eq!(first_non_finite(&all[..1]), None);
    }

    #[test]
    fn a_map_is_in_name_order_and_later_names_win() {
        let m: TensorMap = [
            Tensor::scalar("z", 1.0),
            Tensor::scalar("a", 2.0),
            Tensor::scalar("z", 3.0),
        ]
        .into_iter()
        .collect();
        assert_eq!(m.len(), 2);
        let names: Vec<&str> = m.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["a", "z"]);
        assert_eq!(m.get("z").map(|t| t.data[0]), Some(3.0));
        assert!(m.contains("a") && !m.contains("b"));
    }
}
