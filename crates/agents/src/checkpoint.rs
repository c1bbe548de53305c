//! Naming of networks and optimiser states in checkpoints.
//!
//! A network `name` is saved as PyTorch `nn.Sequential` tensors (`name.0.weight`
//! `[out, in]`, `name.0.bias`, `name.2.weight`, ...), so the actor opens in PyTorch as it
//! is; its Adam state as `optim.name.m`, `optim.name.v` (flat, in parameter order) and
//! `optim.name.t` (the step count).

use crate::agent::{LoadedTensors, Tensors};
use crate::net::{Net, Trained};
use crate::nn::NnError;

/// Appends the parameters of `net` under `name`.
pub fn save_net(name: &str, net: &Net, out: &mut Tensors) {
    for (n, shape, values) in net.mlp.named_tensors(name) {
        out.push((n, shape, values.to_vec()));
    }
}

/// Appends the parameters and optimiser state of `t` under `name`.
pub fn save_trained(name: &str, t: &Trained, out: &mut Tensors) {
    save_net(name, &t.net, out);
    let (m, v, step) = t.adam.state();
    out.push((format!("optim.{name}.m"), vec![m.len()], m.to_vec()));
    out.push((format!("optim.{name}.v"), vec![v.len()], v.to_vec()));
    out.push((format!("optim.{name}.t"), vec![1], vec![step as f32]));
}

/// Looks up one tensor and checks its length.
pub fn tensor<'a>(t: &'a LoadedTensors, name: &str, len: usize) -> Result<&'a [f32], NnError> {
    match t.get(name) {
        None => Err(NnError::missing(name)),
        Some((_, v)) if v.len() != len => Err(NnError::shape(name, vec![len], vec![v.len()])),
        Some((_, v)) => Ok(v),
    }
}

/// Restores what [`save_trained`] wrote.
pub fn load_trained(name: &str, t: &mut Trained, tensors: &LoadedTensors) -> Result<(), NnError> {
    t.net.mlp.load_from(tensors, name)?;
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
pub fn count(t: &LoadedTensors, name: &str) -> Result<u64, NnError> {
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
    tensors: impl IntoIterator<Item = (&'a str, &'a [usize])>,
) -> std::collections::BTreeMap<String, Vec<usize>> {
    let mut layers: std::collections::BTreeMap<String, Vec<(usize, usize, usize)>> =
        std::collections::BTreeMap::new();
    for (name, shape) in tensors {
        let mut parts = name.split('.');
        let (Some(net), Some(index), Some("weight"), None) =
            (parts.next(), parts.next(), parts.next(), parts.next())
        else {
            continue;
        };
        let (Ok(index), [out, inp]) = (index.parse::<usize>(), shape) else {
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

    #[test]
    fn network_shapes_read_layer_sizes_from_weight_names() {
        let t: Vec<(String, Vec<usize>)> = vec![
            ("actor.0.weight".into(), vec![16, 4]),
            ("actor.0.bias".into(), vec![16]),
            ("actor.2.weight".into(), vec![4, 16]),
            ("optim.actor.m".into(), vec![10]),
            ("q1.0.weight".into(), vec![8, 6]),
            ("log_alpha".into(), vec![1]),
        ];
        let s = network_shapes(t.iter().map(|(n, s)| (n.as_str(), s.as_slice())));
        assert_eq!(s.len(), 2);
        assert_eq!(s["actor"], vec![4, 16, 4]);
        assert_eq!(s["q1"], vec![6, 8]);
    }
}
