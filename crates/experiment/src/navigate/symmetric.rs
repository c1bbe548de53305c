//! The navigator's greedy decision averaged over the square's eight symmetries.
//!
//! A quarter turn or mirror image of a PathWorld is a PathWorld with the same rewards
//! (`rlpath_env::obs::Dihedral`), and the bundled navigators were trained on all eight
//! images of every transition (`replay.symmetry = "dihedral"`). So their policy should
//! be equivariant: the move chosen in the turned world the turned move. A trained network
//! is so only roughly, and its errors differ from one image to another. The decision here
//! asks the policy in all eight images at once (one batched forward pass), turns each
//! move back and takes their mean. The mean is exactly equivariant, and it averages out
//! errors of aim that the eight images do not share (test-time augmentation with the
//! task's own symmetry group; BENCHMARKS.md, "The navigator's decision averaged over the
//! square's symmetries").

use rlpath_agents::Agent;
use rlpath_env::obs::{Dihedral, ObservationBuilder};

/// PathWorld's moves are 2-D (`Env::action_dim`).
const MOVE_DIM: usize = 2;

/// Buffers for one episode's symmetric decisions: the eight images of an input and the
/// eight moves chosen for them.
pub(super) struct Symmetric {
    images: Vec<f32>,
    moves: Vec<f32>,
}

impl Symmetric {
    /// Buffers for inputs of `input_len` numbers, of an observation that can be turned
    /// (`ObservationBuilder::check_dihedral`; [`super::Navigator::is_symmetric`] asks).
    pub(super) fn new(input_len: usize) -> Self {
        Self {
            images: vec![0.0; 8 * input_len],
            moves: vec![0.0; 8 * MOVE_DIM],
        }
    }

    /// The mean over the eight symmetries `g` of `g^-1` applied to the greedy move for
    /// `g(input)`, written to `out`.
    pub(super) fn act(
        &mut self,
        agent: &mut dyn Agent,
        builder: &ObservationBuilder,
        input: &[f32],
        out: &mut [f32],
    ) {
        let n = input.len();
        for (i, image) in self.images.chunks_exact_mut(n).enumerate() {
            image.copy_from_slice(input);
            builder.transform(Dihedral::from_index(i as u8), image);
        }
        agent.act_greedy_rows(&self.images, 8, &mut self.moves);
        let mut mean = [0.0f32; MOVE_DIM];
        for (i, m) in self.moves.chunks_exact(MOVE_DIM).enumerate() {
            let back = Dihedral::from_index(i as u8).inverse().vector([m[0], m[1]]);
            mean[0] += back[0];
            mean[1] += back[1];
        }
        out[0] = mean[0] / 8.0;
        out[1] = mean[1] / 8.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use std::sync::Arc;

    use rlpath_env::{Env, GoalEnv, PathWorld};
    use rlpath_map::Point;
    use rlpath_train::files::Which;
    use rlpath_train::SavedRun;

    #[test]
    fn the_mean_decision_turns_with_the_world() {
        // The bundled navigator, at a few places of map2 with obstacles in range.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let saved = SavedRun::load_which(&root.join("policies/navigator"), None, Which::Last)
            .expect("the bundled navigator loads");
        let mut agent = saved.agent().expect("its agent");
        let map = Arc::new(rlpath_map::load_map(root.join("maps/map2.toml")).expect("map2"));
        let mut env = PathWorld::with_observation(
            map,
            saved.config.env.clone(),
            saved.config.observation.clone(),
        )
        .expect("an environment");
        let (od, n) = (env.observation_dim(), env.obs_dim());
        assert!(env.observation_builder().check_dihedral().is_ok());
        let mut sym = Symmetric::new(n);
        let mut moved_from_plain = 0.0f32;
        for (start, goal) in [((1.0, 1.0), (18.0, 10.0)), ((9.0, 10.0), (3.0, 16.0))] {
            let (start, goal) = (Point::new(start.0, start.1), Point::new(goal.0, goal.1));
            env.reset_to(start, goal).expect("free start and goal");
            let mut x = vec![0.0f32; n];
            env.write_observation(&mut x[..od]);
            env.write_goal(start, goal, &mut x[od..]);
            let mut mean = [0.0f32; 2];
            sym.act(agent.as_mut(), env.observation_builder(), &x, &mut mean);
            let mut plain = [0.0f32; 2];
            agent.act_greedy_rows(&x, 1, &mut plain);
            moved_from_plain = moved_from_plain.max((mean[0] - plain[0]).abs());
            // In each turned or mirrored image the mean decision is the turned one.
            for i in 0..8 {
                let g = Dihedral::from_index(i);
                let mut turned = x.clone();
                env.observation_builder().transform(g, &mut turned);
                let mut got = [0.0f32; 2];
                sym.act(agent.as_mut(), env.observation_builder(), &turned, &mut got);
                let want = g.vector(mean);
                for k in 0..2 {
                    assert!(
                        (got[k] - want[k]).abs() < 1e-5,
                        "g {i}: {got:?} against {want:?}"
                    );
                }
            }
        }
        // It is not the policy's own decision.
        assert!(moved_from_plain > 1e-3, "{moved_from_plain}");
    }
}
