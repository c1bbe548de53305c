//! [`Streams`]: the five random streams of a run, each a ChaCha8 stream of the run's seed,
//! and [`StreamStates`], what a training state saves of them to continue each exactly.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use rlpath_agents::AgentRng;

/// The random streams of a run.
pub struct Streams {
    /// Network initialisation.
    pub init: ChaCha8Rng,
    /// Acting: exploration noise, policy samples, evaluations.
    pub act: AgentRng,
    /// Updates: the policy samples and target noise of gradient steps.
    pub update: AgentRng,
    /// Replay sampling.
    pub replay: ChaCha8Rng,
    /// Where training episodes start and which goal they head for.
    pub explore: ChaCha8Rng,
}

impl Streams {
    pub fn new(seed: u64) -> Self {
        let stream = |k: u64| {
            let mut r = ChaCha8Rng::seed_from_u64(seed);
            r.set_stream(k);
            r
        };
        Self {
            init: stream(0),
            act: stream(1),
            update: stream(2),
            replay: stream(3),
            explore: stream(4),
        }
    }
}

/// One ChaCha8 stream: enough to continue it exactly.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RngState {
    #[serde(deserialize_with = "rlpath_core::exact::array")]
    pub seed: [u8; 32],
    pub stream: u64,
    pub word_pos: u128,
}

impl RngState {
    pub fn of(r: &ChaCha8Rng) -> Self {
        Self {
            seed: r.get_seed(),
            stream: r.get_stream(),
            word_pos: r.get_word_pos(),
        }
    }

    pub fn rng(&self) -> ChaCha8Rng {
        let mut r = ChaCha8Rng::from_seed(self.seed);
        r.set_stream(self.stream);
        r.set_word_pos(self.word_pos);
        r
    }
}

/// The five random streams of a run ([`Streams`]).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StreamStates {
    pub init: RngState,
    pub act: RngState,
    pub update: RngState,
    pub replay: RngState,
    pub explore: RngState,
}

impl StreamStates {
    pub fn of(s: &Streams) -> Self {
        Self {
            init: RngState::of(&s.init),
            act: RngState::of(&s.act),
            update: RngState::of(&s.update),
            replay: RngState::of(&s.replay),
            explore: RngState::of(&s.explore),
        }
    }

    pub fn streams(&self) -> Streams {
        Streams {
            init: self.init.rng(),
            act: self.act.rng(),
            update: self.update.rng(),
            replay: self.replay.rng(),
            explore: self.explore.rng(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn rng_state_continues_the_stream_exactly() {
        let mut s = Streams::new(42);
        for _ in 0..37 {
            let _: u64 = s.replay.random();
            let _: f32 = s.act.random();
        }
        let saved = StreamStates::of(&s);
        let mut back = saved.streams();
        for _ in 0..100 {
            assert_eq!(s.replay.random::<u64>(), back.replay.random::<u64>());
            assert_eq!(s.act.random::<u32>(), back.act.random::<u32>());
            assert_eq!(s.explore.random::<u8>(), back.explore.random::<u8>());
        }
    }

    #[test]
    fn a_seed_of_another_length_is_refused_not_cut() {
        let state = RngState::of(&Streams::new(1).init);
        let mut v = serde_json::to_value(&state).unwrap();
        v["seed"].as_array_mut().unwrap().push(7.into());
        let e = serde_json::from_value::<RngState>(v).unwrap_err();
        assert!(
            e.to_string()
                .contains("found 33 elements, expected exactly 32"),
            "{e}"
        );
    }
}
