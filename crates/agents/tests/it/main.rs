//! rlpath-agents' integration tests, one binary (one link) for all of them.

mod act_noise;
mod nn_alloc;
mod policy_average;
mod threads;

/// A batch of `rows` random transitions (inputs and actions in [-1, 1]), every seventh one
/// reaching the goal (reward 10, terminated), the others costing a step.
pub(crate) fn random_batch(
    rng: &mut rand_chacha::ChaCha8Rng,
    rows: usize,
    obs_dim: usize,
    act_dim: usize,
) -> rlpath_core::Batch {
    use rand::Rng;
    let mut b = rlpath_core::Batch::new(rows, obs_dim, act_dim);
    for v in b.obs.iter_mut().chain(b.next_obs.iter_mut()) {
        *v = rng.random_range(-1.0..1.0);
    }
    for v in &mut b.action {
        *v = rng.random_range(-1.0..1.0);
    }
    for (i, r) in b.reward.iter_mut().enumerate() {
        *r = if i % 7 == 0 { 10.0 } else { -1.0 };
    }
    for (i, t) in b.terminated.iter_mut().enumerate() {
        *t = if i % 7 == 0 { 1.0 } else { 0.0 };
    }
    b.horizon.fill(1.0);
    b
}
