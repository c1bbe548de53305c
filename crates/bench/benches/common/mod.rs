//! What several benches share: a fixed random batch of transitions.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rlpath_core::Batch;

/// `size` transitions of `obs` inputs and `act` actions, uniform in [-1, 1], every tenth
/// one at the goal (reward 10, terminated), the others -1.
pub fn random_batch(size: usize, obs: usize, act: usize, rng: &mut ChaCha8Rng) -> Batch {
    let mut b = Batch::new(size, obs, act);
    for v in b
        .obs
        .iter_mut()
        .chain(b.next_obs.iter_mut())
        .chain(b.action.iter_mut())
    {
        *v = rng.random_range(-1.0..1.0);
    }
    for (i, r) in b.reward.iter_mut().enumerate() {
        *r = if i % 10 == 0 { 10.0 } else { -1.0 };
    }
    for (i, t) in b.terminated.iter_mut().enumerate() {
        *t = if i % 10 == 0 { 1.0 } else { 0.0 };
    }
    b
}
