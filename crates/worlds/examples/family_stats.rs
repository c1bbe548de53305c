//! Rough figures per family: obstacle count, optimal / straight-line length, time per map.
//!
//! `cargo run --release -p rlpath-worlds --example family_stats -- [COUNT] [WIDTH] [HEIGHT]`

use std::time::Instant;

use rlpath_worlds::{Family, FamilySpec, Split};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let count = arg(0, 100.0) as u64;
    let (width, height) = (arg(1, 20.0), arg(2, 20.0));
    println!("{count} maps per family, {width} x {height}");
    println!(
        "family   obstacles (mean, max)  optimal/straight (mean, min, max)  ms/map (mean, max)"
    );
    for family in Family::ALL {
        let spec = FamilySpec {
            width,
            height,
            ..FamilySpec::new(family)
        };
        let (mut obstacles, mut most, mut ratios) = (0usize, 0usize, Vec::new());
        let (mut total, mut slowest) = (0.0f64, 0.0f64);
        for i in 0..count {
            let t0 = Instant::now();
            let g = match spec.generate(Split::Train, 0, i) {
                Ok(g) => g,
                Err(e) => {
                    println!("{family}: {e}");
                    return;
                }
            };
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            total += ms;
            slowest = slowest.max(ms);
            obstacles += g.map.obstacles().len();
            most = most.max(g.map.obstacles().len());
            ratios.push(g.optimal_length / g.map.straight_line_length());
        }
        let n = count as f64;
        let mean = ratios.iter().sum::<f64>() / n;
        let min = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let max = ratios.iter().copied().fold(0.0, f64::max);
        println!(
            "{:<8} {:>6.1} {:>4}             {:>6.3} {:>6.3} {:>6.3}               {:>6.2} {:>6.2}",
            family.name(),
            obstacles as f64 / n,
            most,
            mean,
            min,
            max,
            total / n,
            slowest
        );
    }
}
