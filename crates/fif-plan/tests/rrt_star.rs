//! RRT* over `R^3 x SO(2)`: convergence towards the known optimum in free space, narrow passages,
//! validity of every returned edge, cost consistency after rewiring, determinism.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fif_plan::rrt_star::{
    RrtStarConfig, RrtStarResult, State, StateValidity, edge_cost, path_cost, plan, wrap_angle,
};
use nalgebra::Vector3;
use proptest::prelude::*;

fn box_config(iterations: u64, seed: u64) -> RrtStarConfig {
    RrtStarConfig {
        bounds_min: [0.0, 0.0, 0.0],
        bounds_max: [10.0, 10.0, 1.0],
        steering_range: 2.0,
        goal_tolerance: 1.0,
        goal_bias: 0.05,
        seed,
        max_iterations: Some(iterations),
        time_budget_s: None,
        record_every: 50,
        ..RrtStarConfig::default()
    }
}

fn free(_: &Vector3<f64>, _: f64) -> bool {
    true
}

/// Checks `a -> b` at 1 cm / 0.01 rad against `truth`.
fn edge_fine(a: &State, b: &State, truth: &dyn StateValidity) -> bool {
    let n = (((b.position - a.position).norm() / 0.01)
        .max(wrap_angle(b.yaw - a.yaw).abs() / 0.01)
        .ceil() as usize)
        .max(1);
    (0..=n).all(|i| {
        let s = a.interpolate(b, i as f64 / n as f64);
        truth.is_valid(&s.position, s.yaw)
    })
}

fn assert_consistent(r: &RrtStarResult, w: f64) {
    let t = &r.tree;
    assert_eq!(t.parents[0], None);
    assert_eq!(t.costs[0], 0.0);
    for v in 1..t.len() {
        let p = t.parents[v].expect("non-root vertices have a parent");
        let want = t.costs[p] + edge_cost(&t.states[p], &t.states[v], w);
        assert!(
            (t.costs[v] - want).abs() < 1e-9 * (1.0 + want),
            "vertex {v}: cost {} but parent cost + edge = {want}",
            t.costs[v]
        );
        // The parent chain reaches the root (no cycles).
        let mut cur = Some(v);
        let mut steps = 0;
        while let Some(i) = cur {
            cur = t.parents[i];
            steps += 1;
            assert!(steps <= t.len(), "cycle through vertex {v}");
        }
    }
    assert_eq!(t.edge_count(), t.len() - 1);
    if let Some(path) = &r.path {
        assert!((path_cost(path, w) - r.cost).abs() < 1e-9 * (1.0 + r.cost));
    }
}

#[test]
fn free_space_cost_converges_to_the_straight_line_and_never_increases() {
    let (start, goal) = (
        State::new(1.0, 1.0, 0.5, 0.0),
        State::new(9.0, 9.0, 0.5, 0.0),
    );
    let optimum = (goal.position - start.position).norm();
    // Position only (no yaw cost), pure radius RRT*, 2 m steps: at least six edges.
    let cfg = RrtStarConfig {
        yaw_weight: 0.0,
        k_rrt: 0.0,
        ..box_config(5_000, 7)
    };
    let r = plan(&cfg, &free, start, goal).unwrap();
    let path = r.path.as_ref().expect("a path in free space");
    assert_eq!(path.first(), Some(&start));
    assert_eq!(path.last(), Some(&goal));
    assert!(r.cost >= optimum - 1e-9, "below the optimum: {}", r.cost);
    assert!(
        r.cost <= 1.01 * optimum,
        "cost {} not within 1 % of {optimum}",
        r.cost
    );
    let costs: Vec<f64> = r.history.iter().map(|h| h.best_cost).collect();
    assert!(
        costs.windows(2).all(|w| w[1] <= w[0]),
        "best cost increased"
    );
    let first = r.first_solution.expect("first solution recorded");
    let at_first = r
        .history
        .iter()
        .find(|h| h.iteration == first.0)
        .expect("a record at the first solution")
        .best_cost;
    assert!(
        at_first.is_finite() && r.cost < 0.99 * at_first,
        "rewiring did not improve the first solution {at_first} -> {}",
        r.cost
    );
    assert!(
        r.history
            .windows(2)
            .all(|w| w[1].vertices >= w[0].vertices && w[1].elapsed_s >= w[0].elapsed_s)
    );
    assert_consistent(&r, cfg.yaw_weight);
    // With the yaw cost (0.5 per rad) and the paper's 4 m steering range, the default planner
    // reaches the straight line (constant yaw) within 2 %.
    let cfg = RrtStarConfig {
        steering_range: 4.0,
        ..box_config(5_000, 7)
    };
    let r = plan(&cfg, &free, start, goal).unwrap();
    assert!(
        r.cost <= 1.02 * optimum && r.cost >= optimum - 1e-9,
        "cost {} not within 2 % of {optimum}",
        r.cost
    );
    assert_consistent(&r, cfg.yaw_weight);
}

/// A wall at x in [4.8, 5.2] across the box, with a gap at y in [4.4, 5.6]; the planner's copy is
/// inflated by `margin`.
fn wall(margin: f64) -> impl Fn(&Vector3<f64>, f64) -> bool + Sync {
    move |p: &Vector3<f64>, _| {
        let in_wall = (p.x - 5.0).abs() <= 0.2 + margin;
        let in_gap = (p.y - 5.0).abs() <= 0.6 - margin;
        !in_wall || in_gap
    }
}

#[test]
fn narrow_passage_is_found_through_the_gap() {
    let (start, goal) = (
        State::new(1.0, 1.0, 0.5, 0.0),
        State::new(9.0, 1.0, 0.5, 0.0),
    );
    let cfg = RrtStarConfig {
        edge_resolution: 0.05,
        ..box_config(6_000, 3)
    };
    let r = plan(&cfg, &wall(0.03), start, goal).unwrap();
    let path = r.path.as_ref().expect("a path through the gap");
    let truth = wall(0.0);
    for e in path.windows(2) {
        assert!(
            edge_fine(&e[0], &e[1], &truth),
            "edge {:?} -> {:?} hits the wall",
            e[0],
            e[1]
        );
    }
    // It must cross x = 5 inside the gap: the detour is at least the distance via the gap.
    let via_gap = (Vector3::new(5.0, 4.4, 0.5) - start.position).norm()
        + (goal.position - Vector3::new(5.0, 4.4, 0.5)).norm();
    assert!(path_cost(path, 0.0) >= via_gap - 1e-6);
    assert!(
        r.cost < 1.3 * via_gap,
        "cost {} far above the gap route {via_gap}",
        r.cost
    );
    assert_consistent(&r, cfg.yaw_weight);
}

/// A solid ball (radius 1.5 at (5, 5)) and an "information" constraint: inside x in [3, 7] the
/// heading must face +x (|yaw| <= pi/2). The planner's copy is inflated by `margin`.
fn ball_and_info(margin: f64) -> impl Fn(&Vector3<f64>, f64) -> bool + Sync {
    move |p: &Vector3<f64>, yaw: f64| {
        let clear = ((p.x - 5.0).powi(2) + (p.y - 5.0).powi(2)).sqrt() > 1.5 + margin;
        let info_zone = p.x >= 3.0 - margin && p.x <= 7.0 + margin;
        clear && (!info_zone || wrap_angle(yaw).abs() <= std::f64::consts::FRAC_PI_2)
    }
}

fn check_path_and_tree(r: &RrtStarResult, w: f64) {
    let truth = ball_and_info(0.0);
    if let Some(path) = &r.path {
        for e in path.windows(2) {
            assert!(
                edge_fine(&e[0], &e[1], &truth),
                "edge {:?} -> {:?} leaves the valid set",
                e[0],
                e[1]
            );
        }
    }
    for (p, c) in r.tree.edges() {
        assert!(
            edge_fine(&r.tree.states[p], &r.tree.states[c], &truth),
            "tree edge {p} -> {c}"
        );
    }
    assert_consistent(r, w);
}

#[test]
fn paths_avoid_obstacles_and_low_information_states() {
    // Start facing away from +x: the path must turn before entering the information zone.
    let (start, goal) = (
        State::new(1.0, 5.0, 0.5, std::f64::consts::PI),
        State::new(9.0, 5.0, 0.5, 0.0),
    );
    let cfg = box_config(8_000, 11);
    let r = plan(&cfg, &ball_and_info(0.25), start, goal).unwrap();
    assert!(r.path.is_some(), "no path around the ball");
    check_path_and_tree(&r, cfg.yaw_weight);
    // The direct line is blocked: the path goes around the ball.
    assert!(r.cost > 8.0 + 0.5);
}

#[test]
fn same_seed_same_tree_other_seed_other_tree() {
    let (start, goal) = (
        State::new(1.0, 1.0, 0.5, 0.0),
        State::new(9.0, 1.0, 0.5, 0.0),
    );
    let cfg = box_config(2_000, 5);
    let a = plan(&cfg, &wall(0.03), start, goal).unwrap();
    let b = plan(&cfg, &wall(0.03), start, goal).unwrap();
    assert_eq!(a.tree.states, b.tree.states);
    assert_eq!(a.tree.parents, b.tree.parents);
    assert_eq!(a.path, b.path);
    assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    let c = plan(&RrtStarConfig { seed: 6, ..cfg }, &wall(0.03), start, goal).unwrap();
    assert_ne!(a.tree.states, c.tree.states);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let (start, goal) = (
        State::new(1.0, 1.0, 0.5, 0.0),
        State::new(9.0, 1.0, 0.5, 0.0),
    );
    let no_stop = RrtStarConfig {
        max_iterations: None,
        time_budget_s: None,
        ..box_config(1, 0)
    };
    assert!(plan(&no_stop, &free, start, goal).is_err());
    let negative = RrtStarConfig {
        steering_range: -1.0,
        ..box_config(10, 0)
    };
    assert!(plan(&negative, &free, start, goal).is_err());
    let outside = State::new(11.0, 1.0, 0.5, 0.0);
    assert!(plan(&box_config(10, 0), &free, outside, goal).is_err());
    let nan = State::new(f64::NAN, 1.0, 0.5, 0.0);
    assert!(plan(&box_config(10, 0), &free, start, nan).is_err());
    // An invalid start is an error; an invalid goal only means no path.
    let blocked = |p: &Vector3<f64>, _: f64| p.x > 5.0;
    assert!(plan(&box_config(10, 0), &blocked, start, goal).is_err());
    let r = plan(
        &box_config(500, 0),
        &|p: &Vector3<f64>, _: f64| p.x < 8.0,
        start,
        goal,
    )
    .unwrap();
    assert!(r.path.is_none() && r.cost.is_infinite() && r.tree.len() > 10);
}

#[test]
fn rewiring_radius_follows_the_formula_and_is_capped() {
    let cfg = box_config(1, 0);
    let g = cfg.rewiring_gamma();
    assert!(g > 0.0);
    let r1000 = cfg.rewiring_radius(1000);
    let want = (g * ((1000f64).ln() / 1000.0).powf(0.25)).min(cfg.steering_range);
    assert!((r1000 - want).abs() < 1e-12);
    assert!(cfg.rewiring_radius(2) <= cfg.steering_range);
    assert!(cfg.rewiring_radius(1_000_000) < cfg.rewiring_radius(1000));
    let fixed = RrtStarConfig {
        gamma: Some(1.0),
        ..cfg
    };
    assert!((fixed.rewiring_radius(100) - ((100f64).ln() / 100.0).powf(0.25)).abs() < 1e-12);
}

#[test]
fn a_time_budget_stops_the_planner() {
    let cfg = RrtStarConfig {
        max_iterations: None,
        time_budget_s: Some(0.2),
        ..box_config(1, 0)
    };
    let r = plan(
        &cfg,
        &free,
        State::new(1.0, 1.0, 0.5, 0.0),
        State::new(9.0, 9.0, 0.5, 0.0),
    )
    .unwrap();
    assert!(r.elapsed_s >= 0.2 && r.elapsed_s < 2.0, "{}", r.elapsed_s);
    assert!(r.iterations > 100);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn random_problems_keep_paths_valid_and_costs_consistent(
        seed in 0u64..1000,
        sy in 0.5f64..9.5,
        gy in 0.5f64..9.5,
        syaw in -3.1f64..3.1,
        w in 0.0f64..1.0,
    ) {
        let start = State::new(1.0, sy, 0.5, syaw);
        let goal = State::new(9.0, gy, 0.5, 0.0);
        let cfg = RrtStarConfig { yaw_weight: w, ..box_config(1_500, seed) };
        let r = plan(&cfg, &ball_and_info(0.25), start, goal).unwrap();
        check_path_and_tree(&r, w);
        let costs: Vec<f64> = r.history.iter().map(|h| h.best_cost).collect();
        prop_assert!(costs.windows(2).all(|c| c[1] <= c[0]));
    }
}

/// The default (k-nearest) planner in a free box shaped like the paper-like warehouse's
/// planning band, start and goal 44 m apart with a half turn of yaw: within 3 % of the optimum
/// `44 + 0.5 pi` after 10 000 iterations. (The earlier near set, the k nearest in the embedding
/// inside the rewiring ball, stayed 9-10 % above it up to 100 000 iterations.)
#[test]
fn the_k_nearest_planner_straightens_a_long_path_in_a_thin_band() {
    let start = State::new(3.0, 24.25, 3.5, 0.0);
    let goal = State::new(47.0, 24.25, 3.5, std::f64::consts::PI);
    let optimum = 44.0 + 0.5 * std::f64::consts::PI;
    for seed in 0..2 {
        let cfg = RrtStarConfig {
            bounds_min: [2.0, 2.0, 2.5],
            bounds_max: [48.0, 28.0, 4.5],
            steering_range: 4.0,
            ..box_config(10_000, seed)
        };
        let r = plan(&cfg, &free, start, goal).unwrap();
        assert!(
            r.cost >= optimum - 1e-9 && r.cost <= 1.03 * optimum,
            "seed {seed}: cost {} is {:.1} % above the optimum {optimum}",
            r.cost,
            100.0 * (r.cost / optimum - 1.0)
        );
        assert_consistent(&r, cfg.yaw_weight);
    }
}
