//! Prints the boxes of a procedural warehouse as CSV, for tools outside Rust that need the same
//! geometry (tools/ompl_compare.py rebuilds the clearance from them).
//!
//! ```text
//! cargo run --release -p fif-scene --example boxes -- paper-like 0 [SAMPLES]
//! ```
//!
//! Arguments: the condition (`paper-like` or `dense`), the scene seed and, optionally, a number
//! of random points. Output: a `min_x,min_y,min_z,max_x,max_y,max_z` block with one row per box
//! of `Scene::warehouse_with(seed, condition)` (the enclosing floor, ceiling and walls are boxes
//! too, so `Scene::signed_distance` is the minimum of the box distances); with `SAMPLES`, a
//! blank line and an `x,y,z,signed_distance` block of that many points drawn uniformly in
//! `[-1, 51] x [-1, 31] x [-1, 10]` m (seed 1) with `Scene::signed_distance` at each, to check a
//! reimplementation against. Numbers print in Rust's shortest round-trip form.

use fif_scene::{Condition, Scene, Vec3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: boxes CONDITION SEED [SAMPLES] (CONDITION: paper-like or dense)";
    let condition = args
        .first()
        .and_then(|c| Condition::parse(c))
        .unwrap_or_else(|| panic!("{usage}"));
    let seed: u64 = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{usage}"));
    let samples: usize = args.get(2).map_or(0, |s| s.parse().expect(usage));
    let scene = Scene::warehouse_with(seed, condition);
    println!("min_x,min_y,min_z,max_x,max_y,max_z");
    for b in scene.boxes() {
        println!(
            "{},{},{},{},{},{}",
            b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]
        );
    }
    if samples == 0 {
        return;
    }
    let mut rng = StdRng::seed_from_u64(1);
    println!();
    println!("x,y,z,signed_distance");
    for _ in 0..samples {
        let p = Vec3::new(
            rng.random_range(-1.0..51.0),
            rng.random_range(-1.0..31.0),
            rng.random_range(-1.0..10.0),
        );
        println!("{},{},{},{}", p.x, p.y, p.z, scene.signed_distance(&p));
    }
}
