//! Diagnostic: RRT* best cost against iterations in an empty box shaped like the paper-like
//! warehouse's planning band (46 x 26 x 2 m), start and goal 44 m apart with a half turn of yaw
//! (optimum 44 + 0.5 pi). `cargo run --release -p fif-plan --example rrt_convergence -- K ITERS SEEDS`
use fif_plan::rrt_star::{RrtStarConfig, State, plan};
use nalgebra::Vector3;
use std::f64::consts::PI;

fn arg<T: std::str::FromStr>(i: usize, name: &str, default: T) -> Result<T, String> {
    match std::env::args().nth(i) {
        None => Ok(default),
        Some(s) => s
            .parse()
            .map_err(|_| format!("argument {i} ({name}): '{s}' is not a number")),
    }
}

fn main() -> Result<(), String> {
    let k: f64 = arg(1, "K", 3.4)?;
    let iters: u64 = arg(2, "ITERS", 100_000)?;
    let seeds: u64 = arg(3, "SEEDS", 3)?;
    let free = |_: &Vector3<f64>, _: f64| true;
    let start = State::new(3.0, 24.25, 3.5, 0.0);
    let goal = State::new(47.0, 24.25, 3.5, PI);
    let optimum = 44.0 + 0.5 * PI;
    for seed in 0..seeds {
        let cfg = RrtStarConfig {
            bounds_min: [2.0, 2.0, 2.5],
            bounds_max: [48.0, 28.0, 4.5],
            steering_range: 4.0,
            goal_tolerance: 1.0,
            goal_bias: 0.05,
            k_rrt: k,
            seed,
            max_iterations: Some(iters),
            time_budget_s: None,
            record_every: 1000,
            ..RrtStarConfig::default()
        };
        let r = plan(&cfg, &free, start, goal).map_err(|e| e.to_string())?;
        let at = |n: u64| {
            r.history
                .iter()
                .rev()
                .find(|h| h.iteration <= n)
                .map_or(f64::INFINITY, |h| h.best_cost / optimum)
        };
        println!(
            "k {k} seed {seed}: cost/opt at 5k {:.4} 20k {:.4} 50k {:.4} {}k {:.4}  ({} vertices, {:.1} s)",
            at(5_000),
            at(20_000),
            at(50_000),
            iters / 1000,
            r.cost / optimum,
            r.tree.len(),
            r.elapsed_s
        );
    }
    Ok(())
}
