//! Diagnostic: from a grid of starts (cell centres, 1 unit apart), does a trained run's
//! greedy policy reach the map's goal? Prints an ASCII map, top row first ('o' reached,
//! '.' not, '#' centre inside a grown obstacle) and the count.
//!
//! `cargo run --release -p rlpath-train --example probe -- RUN_DIR [X Y]`
//!
//! With `X Y`, also prints the greedy action at that position and ten exploring samples
//! (is the policy undecided there, its samples spread while its mean stalls?).
use std::sync::Arc;

use rlpath_env::{Env, GoalEnv, PathWorld};
use rlpath_map::Point;
use rlpath_train::{SavedRun, Streams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: probe RUN_DIR");
        std::process::exit(2);
    };
    let run = SavedRun::load(std::path::Path::new(&dir), None)?;
    let mut agent = run.agent()?;
    let map = Arc::new(run.map.clone());
    let mut env = PathWorld::with_observation(
        map.clone(),
        run.config.env.clone(),
        run.config.observation.clone(),
    )?;
    let mut rng = Streams::new(0).act;
    let mut obs = vec![0.0f32; env.obs_dim()];
    let mut a = vec![0.0f32; 2];
    let args: Vec<f64> = std::env::args()
        .skip(2)
        .map(|v| v.parse())
        .collect::<Result<_, _>>()?;
    if let [x, y] = args[..] {
        env.reset_to(Point::new(x, y), map.goal())?;
        env.write_obs(&mut obs);
        agent.act(&obs, false, &mut rng, &mut a);
        println!("greedy action at ({x}, {y}): ({:.3}, {:.3})", a[0], a[1]);
        for _ in 0..10 {
            agent.act(&obs, true, &mut rng, &mut a);
            println!("  sample ({:.3}, {:.3})", a[0], a[1]);
        }
    }
    let (mut ok, mut n) = (0, 0);
    let (nx, ny) = (map.width().ceil() as usize, map.height().ceil() as usize);
    for yi in (0..ny).rev() {
        let mut line = String::new();
        for xi in 0..nx {
            let p = Point::new(xi as f64 + 0.5, yi as f64 + 0.5);
            if !map.point_free(p) {
                line.push('#');
                continue;
            }
            env.reset_to(p, map.goal())?;
            let reached = loop {
                env.write_obs(&mut obs);
                agent.act(&obs, false, &mut rng, &mut a);
                let s = env.step(&[f64::from(a[0]), f64::from(a[1])])?;
                if s.done() {
                    break s.terminated;
                }
            };
            n += 1;
            ok += reached as usize;
            line.push(if reached { 'o' } else { '.' });
        }
        println!("{line}");
    }
    println!(
        "reached from {ok}/{n} starts; goal {:?}",
        env.desired_goal()
    );
    Ok(())
}
