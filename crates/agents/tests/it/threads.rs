//! An update on two threads gives the same networks, bit for bit, as on one: the critics'
//! passes, the actor's samples, each layer's two backward products and the halves of
//! Adam run side by side, each doing exactly what it does alone. (Hidden 64 at batch 64:
//! large enough that these pieces are shared, `helper::WORTH_SHARING`.)

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};
use rlpath_core::Batch;

fn learner(kind: usize) -> Box<dyn Agent> {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let sac = SacConfig {
        hidden: vec![64, 64],
        ..SacConfig::default()
    };
    let td3 = Td3Config {
        hidden: vec![64, 64],
        ..Td3Config::default()
    };
    match kind {
        0 => Box::new(Sac::new(SacForm::Modern, sac, 6, 2, 64, &mut rng)),
        1 => Box::new(Sac::new(SacForm::Paper, sac, 6, 2, 64, &mut rng)),
        2 => Box::new(Td3::new("td3", td3, 6, 2, 64, &mut rng)),
        _ => Box::new(Td3::new("ddpg", Td3Config::ddpg(), 6, 2, 64, &mut rng)),
    }
}

fn batch(rng: &mut ChaCha8Rng) -> Batch {
    crate::random_batch(rng, 64, 6, 2)
}

#[test]
fn two_threads_update_exactly_as_one() {
    for kind in 0..4 {
        let (mut one, mut two) = (learner(kind), learner(kind));
        two.set_threads(2);
        let (mut r1, mut r2) = (ChaCha8Rng::seed_from_u64(3), ChaCha8Rng::seed_from_u64(3));
        let mut data = ChaCha8Rng::seed_from_u64(4);
        for _ in 0..30 {
            let b = batch(&mut data);
            let s1 = one.update(&b, &mut r1).expect("finite");
            let s2 = two.update(&b, &mut r2).expect("finite");
            assert_eq!(s1.critic_loss.to_bits(), s2.critic_loss.to_bits());
            assert_eq!(s1.q_mean.to_bits(), s2.q_mean.to_bits());
        }
        let (t1, t2) = (one.tensors(), two.tensors());
        assert_eq!(t1.len(), t2.len());
        for (a, b) in t1.iter().zip(&t2) {
            let bits =
                |t: &rlpath_core::Tensor| t.data.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!((&a.name, &a.shape), (&b.name, &b.shape));
            assert!(bits(a) == bits(b), "{}: tensor {}", one.name(), a.name);
        }
        // And the training did move the networks (the comparison is not of two
        // untouched initialisations).
        assert_ne!(t1, learner(kind).tensors(), "{}", one.name());
    }
}
