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
    let step = tensor(tensors, &format!("optim.{name}.t"), 1)?[0];
    if !(step.is_finite() && step >= 0.0) {
        return Err(NnError::shape(format!("optim.{name}.t"), vec![1], vec![1]));
    }
    t.adam.set_state(m, v, step as u64)?;
    Ok(())
}
