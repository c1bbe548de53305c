//! `sac.policy_average`: greedy actions come from a Polyak average of the actor, moved after
//! every update; exploring actions and the updates themselves stay the actor's.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm};
use rlpath_core::{Batch, TensorMap};

fn sac(form: SacForm, average: f64) -> Sac {
    let config = SacConfig {
        hidden: vec![16, 16],
        policy_average: average,
        ..SacConfig::default()
    };
    Sac::new(form, config, 4, 2, 32, &mut ChaCha8Rng::seed_from_u64(7))
}

fn batch(rng: &mut ChaCha8Rng) -> Batch {
    crate::random_batch(rng, 32, 4, 2)
}

fn named(agent: &dyn Agent, prefix: &str) -> Vec<(String, Vec<f32>)> {
    agent
        .tensors()
        .into_iter()
        .filter(|t| t.name.starts_with(prefix))
        .map(|t| (t.name.clone(), t.data.clone()))
        .collect()
}

fn greedy(agent: &mut dyn Agent, obs: &[f32]) -> [f32; 2] {
    let mut out = [0.0f32; 2];
    agent.act(obs, false, &mut ChaCha8Rng::seed_from_u64(0), &mut out);
    out
}

#[test]
fn the_average_follows_the_actor_by_the_polyak_recursion() {
    let tau = 0.1f32;
    for form in [SacForm::Modern, SacForm::Paper] {
        let mut agent = sac(form, f64::from(tau));
        // At the start the average is the actor.
        let mut want: Vec<Vec<f32>> = named(&agent, "actor.").into_iter().map(|t| t.1).collect();
        let start: Vec<Vec<f32>> = named(&agent, "actor_average.")
            .into_iter()
            .map(|t| t.1)
            .collect();
        assert_eq!(start, want);
        let (mut rng, mut data) = (ChaCha8Rng::seed_from_u64(1), ChaCha8Rng::seed_from_u64(2));
        for _ in 0..12 {
            agent.update(&batch(&mut data), &mut rng).expect("finite");
            for (w, (_, actor)) in want.iter_mut().zip(named(&agent, "actor.")) {
                for (a, o) in w.iter_mut().zip(actor) {
                    *a = (1.0 - tau) * *a + tau * o;
                }
            }
        }
        let got = named(&agent, "actor_average.");
        assert_eq!(got.len(), want.len());
        let actor = named(&agent, "actor.");
        let mut moved = false;
        for ((name, g), (w, (_, a))) in got.iter().zip(want.iter().zip(&actor)) {
            for (x, y) in g.iter().zip(w) {
                assert!(
                    (x - y).abs() <= 1e-6 * (1.0 + y.abs()),
                    "{name}: {x} vs {y}"
                );
            }
            moved |= g != a;
        }
        assert!(moved, "the average lags the actor");
        // The greedy action is the average's; the actor's own mode differs.
        let obs = [0.4f32, -0.3, 0.2, 0.9];
        let mut plain = sac(form, 1.0);
        let tensors: TensorMap = agent.tensors().into_iter().collect();
        plain
            .load_tensors(&tensors)
            .expect("the same networks, less the average");
        assert_ne!(greedy(&mut agent, &obs), greedy(&mut plain, &obs));
    }
}

#[test]
fn tau_one_is_the_actor_and_tau_near_one_nearly() {
    let (mut near, mut plain) = (sac(SacForm::Modern, 0.999_99), sac(SacForm::Modern, 1.0));
    assert!(named(&plain, "actor_average.").is_empty(), "no copy at 1");
    assert!(!named(&near, "actor_average.").is_empty());
    let (mut r1, mut r2) = (ChaCha8Rng::seed_from_u64(3), ChaCha8Rng::seed_from_u64(3));
    let mut data = ChaCha8Rng::seed_from_u64(4);
    let obs = [0.1f32, 0.2, -0.7, 0.5];
    for _ in 0..5 {
        let b = batch(&mut data);
        near.update(&b, &mut r1).expect("finite");
        plain.update(&b, &mut r2).expect("finite");
        let (g1, g2) = (greedy(&mut near, &obs), greedy(&mut plain, &obs));
        assert!(
            g1.iter().zip(&g2).all(|(x, y)| (x - y).abs() < 1e-3),
            "{g1:?} {g2:?}"
        );
        // Exploring actions are the actor's in both, bit for bit.
        let (mut e1, mut e2) = ([0.0f32; 2], [0.0f32; 2]);
        near.act(&obs, true, &mut ChaCha8Rng::seed_from_u64(8), &mut e1);
        plain.act(&obs, true, &mut ChaCha8Rng::seed_from_u64(8), &mut e2);
        assert_eq!(e1, e2);
    }
}

#[test]
fn the_average_is_saved_and_restored_and_its_absence_is_an_error() {
    let mut agent = sac(SacForm::Modern, 0.05);
    let (mut rng, mut data) = (ChaCha8Rng::seed_from_u64(5), ChaCha8Rng::seed_from_u64(6));
    for _ in 0..4 {
        agent.update(&batch(&mut data), &mut rng).expect("finite");
    }
    let tensors: TensorMap = agent.tensors().into_iter().collect();
    let mut back = sac(SacForm::Modern, 0.05);
    back.load_tensors(&tensors).expect("round trip");
    let obs = [0.3f32, -0.6, 0.1, 0.0];
    assert_eq!(greedy(&mut agent, &obs), greedy(&mut back, &obs));
    let without: TensorMap = agent
        .tensors()
        .into_iter()
        .filter(|t| !t.name.starts_with("actor_average."))
        .collect();
    let e = back
        .load_tensors(&without)
        .expect_err("the average is missing");
    assert!(e.to_string().contains("actor_average"), "{e}");
}
