//! How an agent's networks and optimiser states become named [`Tensor`]s and come back
//! from a [`TensorMap`] (the files that hold them are written by `rlpath-train`).
//!
//! A network `name` is named as PyTorch's `nn.Sequential` of alternating `Linear` and
//! activation modules names it: `name.0.weight` `[out, in]`, `name.0.bias` `[out]`,
//! `name.2.weight`, ... (no leading dot for an empty name), so an actor opens in PyTorch as
//! it is; its Adam state as `optim.name.m`, `optim.name.v` (flat, in parameter order) and
//! `optim.name.t` (the step count).

use std::collections::BTreeMap;

use rlpath_core::{Tensor, TensorMap};

use crate::net::{Net, Trained};
use crate::nn::{Mlp, NnError, Scalar};

/// The name of layer `layer`'s `what` (`weight` or `bias`) under `prefix`.
fn layer_name(prefix: &str, layer: usize, what: &str) -> String {
    if prefix.is_empty() {
        format!("{}.{what}", 2 * layer)
    } else {
        format!("{prefix}.{}.{what}", 2 * layer)
    }
}

/// The parameters of `mlp` as `f32` tensors named under `prefix` (see the module docs), in
/// parameter order: concatenated, their data is exactly [`Mlp::params`].
pub fn mlp_tensors<T: Scalar>(mlp: &Mlp<T>, prefix: &str) -> Vec<Tensor> {
    let sizes = &mlp.spec().sizes;
    let mut out = Vec::with_capacity(2 * mlp.num_layers());
    for l in 0..mlp.num_layers() {
        let (inp, outp) = (sizes[l], sizes[l + 1]);
        let f32s = |v: &[T]| v.iter().map(|x| x.to_f32()).collect::<Vec<f32>>();
        out.push(Tensor::new(
            layer_name(prefix, l, "weight"),
            vec![outp, inp],
            f32s(mlp.weight(l)),
        ));
        out.push(Tensor::new(
            layer_name(prefix, l, "bias"),
            vec![outp],
            f32s(mlp.bias(l)),
        ));
    }
    out
}

/// Copies the tensors of a network named `prefix` (as [`mlp_tensors`] names them) out of
/// `tensors` into `mlp`. Every tensor is checked before any is copied, so on error the
/// network is unchanged.
///
/// # Errors
/// A missing tensor, or one of another shape (or whose data does not fill its shape),
/// naming the tensor.
pub fn load_mlp<T: Scalar>(
    mlp: &mut Mlp<T>,
    tensors: &TensorMap,
    prefix: &str,
) -> Result<(), NnError> {
    let sizes = mlp.spec().sizes.clone();
    let mut found = Vec::with_capacity(2 * mlp.num_layers());
    for l in 0..mlp.num_layers() {
        for (what, shape) in [
            ("weight", vec![sizes[l + 1], sizes[l]]),
            ("bias", vec![sizes[l + 1]]),
        ] {
            let name = layer_name(prefix, l, what);
            let Some(t) = tensors.get(&name) else {
                return Err(NnError::missing(name));
            };
            if t.shape != shape || t.data.len() != shape.iter().product::<usize>() {
                let found_shape = if t.shape == shape {
                    vec![t.data.len()]
                } else {
                    t.shape.clone()
                };
                return Err(NnError::shape(name, shape, found_shape));
            }
            found.push(&t.data);
        }
    }
    for l in 0..mlp.num_layers() {
        for (p, &x) in mlp.weight_mut(l).iter_mut().zip(found[2 * l].iter()) {
            *p = T::from_f32(x);
        }
        for (p, &x) in mlp.bias_mut(l).iter_mut().zip(found[2 * l + 1].iter()) {
            *p = T::from_f32(x);
        }
    }
    Ok(())
}

/// Appends the parameters of `net` under `name`.
pub fn save_net(name: &str, net: &Net, out: &mut Vec<Tensor>) {
    out.extend(mlp_tensors(&net.mlp, name));
}

/// Appends the parameters and optimiser state of `t` under `name`.
pub fn save_trained(name: &str, t: &Trained, out: &mut Vec<Tensor>) {
    save_net(name, &t.net, out);
    let (m, v, step) = t.adam.state();
    out.push(Tensor::flat(format!("optim.{name}.m"), m.to_vec()));
    out.push(Tensor::flat(format!("optim.{name}.v"), v.to_vec()));
    out.push(Tensor::scalar(format!("optim.{name}.t"), step as f32));
}

/// Looks up one flat tensor (shape `[len]`, as [`save_trained`] and the agents write
/// scalars and optimiser moments) and checks its shape and length.
pub fn tensor<'a>(t: &'a TensorMap, name: &str, len: usize) -> Result<&'a [f32], NnError> {
    match t.get(name) {
        None => Err(NnError::missing(name)),
        Some(x) if x.shape != [len] => Err(NnError::shape(name, vec![len], x.shape.clone())),
        Some(x) if x.data.len() != len => Err(NnError::shape(name, vec![len], vec![x.data.len()])),
        Some(x) => Ok(&x.data),
    }
}

/// Restores what [`save_trained`] wrote.
pub fn load_trained(name: &str, t: &mut Trained, tensors: &TensorMap) -> Result<(), NnError> {
    load_mlp(&mut t.net.mlp, tensors, name)?;
    let n = t.net.mlp.num_params();
    let m = tensor(tensors, &format!("optim.{name}.m"), n)?;
    let v = tensor(tensors, &format!("optim.{name}.v"), n)?;
    let step = count(tensors, &format!("optim.{name}.t"))?;
    t.adam.set_state(m, v, step)?;
    Ok(())
}

/// The largest count a checkpoint may hold. Counts are saved as `f32`, so they are exact up
/// to 2^24 (16,777,216 updates) and rounded beyond.
pub const MAX_COUNT: u64 = 1 << 62;

/// A step or update count saved as a one-element tensor: a whole number in
/// `0..=MAX_COUNT` (so that counting on from it cannot overflow).
pub fn count(t: &TensorMap, name: &str) -> Result<u64, NnError> {
    let v = tensor(t, name, 1)?[0];
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= MAX_COUNT as f32 {
        Ok(v as u64)
    } else {
        Err(NnError::invalid_value(
            name,
            format!("a count must be a whole number in 0..={MAX_COUNT}, found {v}"),
        ))
    }
}

/// The layer sizes of every network among `tensors` (`[in, hidden..., out]`, from the
/// `name.{i}.weight` tensors of shape `[out, in]`), by network name: what a checkpoint
/// records so that loading it into differently shaped networks is an error that says
/// which network and how. Optimiser states (`optim.*`) and scalars are left out.
pub fn network_shapes<'a>(
    tensors: impl IntoIterator<Item = &'a Tensor>,
) -> BTreeMap<String, Vec<usize>> {
    let mut layers: BTreeMap<String, Vec<(usize, usize, usize)>> = BTreeMap::new();
    for t in tensors {
        let mut parts = t.name.split('.');
        let (Some(net), Some(index), Some("weight"), None) =
            (parts.next(), parts.next(), parts.next(), parts.next())
        else {
            continue;
        };
        let (Ok(index), [out, inp]) = (index.parse::<usize>(), t.shape.as_slice()) else {
            continue;
        };
        if net == "optim" {
            continue;
        }
        layers
            .entry(net.to_string())
            .or_default()
            .push((index, *inp, *out));
    }
    layers
        .into_iter()
        .map(|(net, mut ls)| {
            ls.sort_unstable();
            let mut sizes = vec![ls[0].1];
            sizes.extend(ls.iter().map(|l| l.2));
            (net, sizes)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{Activation::Identity, Activation::Relu, MlpSpec, NnErrorKind};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn network_shapes_read_layer_sizes_from_weight_names() {
        let t = |name: &str, shape: Vec<usize>| {
            let n = shape.iter().product();
            Tensor::new(name, shape, vec![0.0; n])
        };
        let tensors = [
            t("actor.0.weight", vec![16, 4]),
            t("actor.0.bias", vec![16]),
            t("actor.2.weight", vec![4, 16]),
            t("optim.actor.m", vec![10]),
            t("q1.0.weight", vec![8, 6]),
            t("log_alpha", vec![1]),
        ];
        let s = network_shapes(&tensors);
        assert_eq!(s.len(), 2);
        assert_eq!(s["actor"], vec![4, 16, 4]);
        assert_eq!(s["q1"], vec![6, 8]);
    }

    #[test]
    fn a_flat_tensor_of_another_shape_is_refused() {
        let m: TensorMap = [
            Tensor::scalar("a", 1.0),
            Tensor::new("b", vec![1, 1], vec![1.0]),
            Tensor::flat("c", vec![1.0, 2.0]),
        ]
        .into_iter()
        .collect();
        assert_eq!(tensor(&m, "a", 1).unwrap(), &[1.0]);
        assert!(tensor(&m, "b", 1).unwrap_err().to_string().contains("'b'"));
        assert!(tensor(&m, "c", 3).is_err());
        assert!(count(&m, "b").is_err());
    }

    #[test]
    fn mlp_tensors_follow_pytorch_sequential() {
        let spec = MlpSpec::new([4, 8, 2], Relu, Identity);
        let net = Mlp::<f32>::new(spec, &mut ChaCha8Rng::seed_from_u64(0));
        let names: Vec<(String, Vec<usize>, usize)> = mlp_tensors(&net, "actor")
            .into_iter()
            .map(|t| (t.name, t.shape, t.data.len()))
            .collect();
        assert_eq!(
            names,
            vec![
                ("actor.0.weight".to_owned(), vec![8, 4], 32),
                ("actor.0.bias".to_owned(), vec![8], 8),
                ("actor.2.weight".to_owned(), vec![2, 8], 16),
                ("actor.2.bias".to_owned(), vec![2], 2),
            ]
        );
        assert_eq!(mlp_tensors(&net, "")[0].name, "0.weight");
        // Concatenated in order they are exactly params().
        let flat: Vec<f32> = mlp_tensors(&net, "a")
            .into_iter()
            .flat_map(|t| t.data)
            .collect();
        assert_eq!(flat, net.params());
    }

    #[test]
    fn load_mlp_roundtrip_and_errors() {
        let spec = MlpSpec::new([4, 8, 2], Relu, Identity);
        let src = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(0));
        let tensors: TensorMap = mlp_tensors(&src, "critic").into_iter().collect();

        let mut dst = Mlp::<f32>::new(spec.clone(), &mut ChaCha8Rng::seed_from_u64(1));
        load_mlp(&mut dst, &tensors, "critic").expect("same shapes");
        assert_eq!(dst, src);
        // An f64 network takes the same tensors (the gradient checks' copies).
        let mut wide = Mlp::<f64>::zeros(spec.clone()).expect("spec");
        load_mlp(&mut wide, &tensors, "critic").expect("same shapes");
        assert_eq!(wide.cast::<f32>(), src);

        let before = dst.clone();
        let e = load_mlp(&mut dst, &tensors, "actor").expect_err("wrong prefix");
        assert!(e.to_string().contains("'actor.0.weight' is missing"), "{e}");
        let mut bad = tensors.clone();
        let mut b = bad.get("critic.2.weight").expect("present").clone();
        b.shape = vec![8, 2];
        bad.insert(b);
        let e = load_mlp(&mut dst, &bad, "critic").expect_err("shape");
        assert!(
            matches!(e.kind(), NnErrorKind::Shape { name, .. } if name == "critic.2.weight"),
            "{e}"
        );
        let mut short = tensors.clone();
        let mut b = short.get("critic.0.bias").expect("present").clone();
        b.data.pop();
        short.insert(b);
        let e = load_mlp(&mut dst, &short, "critic").expect_err("data short of its shape");
        assert!(e.to_string().contains("critic.0.bias"), "{e}");
        assert_eq!(dst, before, "a failed load changes nothing");

        let mut other = Mlp::<f32>::new(
            MlpSpec::new([4, 9, 2], Relu, Identity),
            &mut ChaCha8Rng::seed_from_u64(1),
        );
        assert!(load_mlp(&mut other, &tensors, "critic").is_err());
    }
}
