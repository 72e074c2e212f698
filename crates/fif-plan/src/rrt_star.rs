//! RRT* (Karaman & Frazzoli, IJRR 2011) over the state space `R^3 x SO(2)` (position and yaw),
//! the sampling-based planner of the paper's Sec. VI-B ("RRT*").
//!
//! - **State**: a body position and a yaw (heading about world z); the z range is a band (the
//!   paper: 2 m) so the planner works in a slab of the environment.
//! - **Cost** (the paper: "the path lengths in the state space, in terms of position and yaw"):
//!   `c(a, b) = |p_b - p_a| + w_yaw |wrap(yaw_b - yaw_a)|`, `w_yaw = 0.5` by default (the original
//!   implementation's weight), with the yaw difference wrapped to `(-pi, pi]`.
//! - **Validity** goes through [`StateValidity`] so the planner is generic: the experiment uses
//!   clearance (signed distance > robot radius) AND the information threshold of Sec. V-B
//!   (`metric(T_WB T_BC) >= epsilon`). Edges are checked at [`RrtStarConfig::edge_resolution`]
//!   along the position and [`RrtStarConfig::yaw_resolution`] along the (shortest-arc)
//!   interpolated yaw.
//! - **Nearest neighbours**: a kiddo `MutableKdTree` over the embedding
//!   `(x, y, z, w cos yaw, w sin yaw)` with `w = max(w_yaw, 1e-3)` and the Euclidean metric.
//!   Its distance `sqrt(|dp|^2 + (2 w sin(|dyaw|/2))^2)` never exceeds the edge cost
//!   `|dp| + w |dyaw|` (and matches it to first order when one part dominates), so the ball of
//!   radius `r` in the embedding contains every vertex within cost `r`, and "nearest" respects
//!   the yaw part of the cost (a positions-only tree would rank a vertex facing the other
//!   way as near).
//!   The rewiring neighbourhood ([`RrtStarConfig::k_rrt`]) is, by default, the k-nearest
//!   RRT*'s: the `ceil(k_rrt ln n)` vertices with the smallest edge cost to the new vertex, at
//!   any distance (found exactly through the embedding, whose distance bounds the cost from
//!   below), as OMPL's RRT* does. With `k_rrt = 0` it is the radius RRT*'s ball of radius
//!   `r(n) = min(gamma (ln n / n)^(1/d), steering_range)` with `d = 4` (the state dimension) and,
//!   unless configured, the Karaman-Frazzoli constant
//!   `gamma = 2 (1 + 1/d)^(1/d) (mu(X) / zeta_d)^(1/d)` with `mu(X)` the volume of the position
//!   box times `2 pi` and `zeta_4 = pi^2 / 2` the volume of the unit 4-ball (as OMPL does).
//!   An earlier near set, the `ceil(k_rrt ln n)` nearest *in the embedding* and inside that
//!   ball, stalled: in a free 46 x 26 x 2 m box (the paper-like warehouse's band; start and goal
//!   44 m apart with a half turn, `examples/rrt_convergence.rs`) it stayed 9 % above the
//!   optimum from 20 000 to 100 000 iterations, because the ball forbids the long edges that
//!   straighten an early path and the embedding admits neighbours of a very different yaw;
//!   the exact k-nearest is 1.2-1.7 % above after 5 000 iterations.
//! - **Goal**: a state; a vertex within [`RrtStarConfig::goal_tolerance`] (position) whose edge
//!   to the exact goal state is valid is a goal candidate; the best solution is the candidate
//!   minimising `cost(v) + c(v, goal)`, re-evaluated every iteration (rewiring lowers costs), so
//!   the best cost never increases. The returned path ends exactly at the goal.
//! - **Stop rule**: an iteration count and/or a wall-time budget (the paper: 500 s regardless of
//!   whether a path was found). With an iteration budget only, a run is deterministic in
//!   [`RrtStarConfig::seed`].

use std::f64::consts::PI;
use std::time::Instant;

use kiddo::{MutableKdTree, SquaredEuclidean};
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::{PlanError, Result};

/// Decides whether a state (body position, yaw) is admissible. Implemented for every
/// `Fn(&Vector3<f64>, f64) -> bool + Sync` closure.
pub trait StateValidity: Sync {
    /// `true` when the body at `position` with heading `yaw` (rad) is admissible.
    fn is_valid(&self, position: &Vector3<f64>, yaw: f64) -> bool;
}

impl<F: Fn(&Vector3<f64>, f64) -> bool + Sync> StateValidity for F {
    fn is_valid(&self, position: &Vector3<f64>, yaw: f64) -> bool {
        self(position, yaw)
    }
}

/// A state of `R^3 x SO(2)`: body position (m) and yaw (rad, about world z).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Body position (world, m).
    pub position: Vector3<f64>,
    /// Heading (rad); any real, compared modulo `2 pi`.
    pub yaw: f64,
}

impl State {
    /// A state from coordinates.
    pub fn new(x: f64, y: f64, z: f64, yaw: f64) -> Self {
        Self {
            position: Vector3::new(x, y, z),
            yaw,
        }
    }

    /// The state a fraction `t` in `[0, 1]` from `self` to `to`: linear in position, along the
    /// shortest arc in yaw.
    pub fn interpolate(&self, to: &State, t: f64) -> State {
        State {
            position: self.position + (to.position - self.position) * t,
            yaw: self.yaw + wrap_angle(to.yaw - self.yaw) * t,
        }
    }
}

/// `a` wrapped to `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    let mut r = a.rem_euclid(2.0 * PI);
    if r > PI {
        r -= 2.0 * PI;
    }
    r
}

/// The edge cost of the paper's RRT*: `|p_b - p_a| + yaw_weight |wrap(yaw_b - yaw_a)|`.
pub fn edge_cost(a: &State, b: &State, yaw_weight: f64) -> f64 {
    (b.position - a.position).norm() + yaw_weight * wrap_angle(b.yaw - a.yaw).abs()
}

/// The cost of a path (sum of [`edge_cost`] over consecutive states).
pub fn path_cost(path: &[State], yaw_weight: f64) -> f64 {
    path.windows(2)
        .map(|w| edge_cost(&w[0], &w[1], yaw_weight))
        .sum()
}

/// RRT* parameters (Sec. VI-B of the paper; defaults are the original implementation's where it
/// has one, see the field docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RrtStarConfig {
    /// Lower corner of the position box (x, y, z), m. z and its upper counterpart form the
    /// height band (the paper: 2 m).
    pub bounds_min: [f64; 3],
    /// Upper corner of the position box, m.
    pub bounds_max: [f64; 3],
    /// Steering range: the largest positional step of one extension (m; the paper: 4 m).
    pub steering_range: f64,
    /// The rewiring constant `gamma`; `None`: the Karaman-Frazzoli bound computed from the
    /// bounds (see the module docs).
    pub gamma: Option<f64>,
    /// Weight of `|delta yaw|` (per rad) in the cost (the original implementation: 0.5).
    pub yaw_weight: f64,
    /// A vertex within this positional distance (m) of the goal may connect to it.
    pub goal_tolerance: f64,
    /// Probability of sampling the goal state instead of a uniform one.
    pub goal_bias: f64,
    /// Largest positional step (m) between checked states along an edge.
    pub edge_resolution: f64,
    /// Largest yaw step (rad) between checked states along an edge.
    pub yaw_resolution: f64,
    /// `k_RRT` of the k-nearest RRT* (Karaman & Frazzoli 2011, Sec. 3.3; OMPL's default): the
    /// near set is the `ceil(k_rrt ln n)` vertices with the smallest edge cost to the new one,
    /// at any distance (asymptotic optimality needs `k_rrt > e (1 + 1/d)`, 3.40 for `d = 4`).
    /// `0`: the radius RRT* instead, every vertex in the ball of
    /// [`RrtStarConfig::rewiring_radius`] (in a thin height band that ball grows like
    /// `sqrt(n)` instead of `ln n`).
    pub k_rrt: f64,
    /// Seed of the sampler.
    pub seed: u64,
    /// Stop after this many iterations (samples drawn).
    pub max_iterations: Option<u64>,
    /// Stop after this many seconds of wall time.
    pub time_budget_s: Option<f64>,
    /// Record the tree size every this many iterations (and at the end and at the first
    /// solution).
    pub record_every: u64,
}

impl Default for RrtStarConfig {
    fn default() -> Self {
        Self {
            bounds_min: [0.0, 0.0, 1.0],
            bounds_max: [50.0, 30.0, 3.0],
            steering_range: 4.0,
            gamma: None,
            yaw_weight: 0.5,
            goal_tolerance: 1.0,
            goal_bias: 0.05,
            edge_resolution: 0.2,
            yaw_resolution: 0.2,
            k_rrt: K_RRT_MIN,
            seed: 0,
            max_iterations: None,
            time_budget_s: Some(10.0),
            record_every: 100,
        }
    }
}

/// Dimension of the state space `R^3 x SO(2)` in the rewiring radius.
const STATE_DIM: f64 = 4.0;

/// `e (1 + 1/d)` for `d = 4`: the smallest asymptotically optimal `k_RRT`, rounded up.
pub const K_RRT_MIN: f64 = 3.4;

fn bad(what: &str, value: impl std::fmt::Debug, why: &str) -> PlanError {
    PlanError::InvalidParameter {
        what: what.into(),
        value: format!("{value:?}"),
        why: why.into(),
    }
}

impl RrtStarConfig {
    /// Checks every parameter's domain.
    pub fn validate(&self) -> Result<()> {
        for k in 0..3 {
            let (lo, hi) = (self.bounds_min[k], self.bounds_max[k]);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(bad(
                    "rrt bounds",
                    (self.bounds_min, self.bounds_max),
                    "need finite min <= max per axis",
                ));
            }
        }
        if !(self.bounds_max[0] > self.bounds_min[0] && self.bounds_max[1] > self.bounds_min[1]) {
            return Err(bad(
                "rrt bounds",
                (self.bounds_min, self.bounds_max),
                "x and y ranges must be non-empty",
            ));
        }
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(what, v, "must be finite and > 0"))
            }
        };
        positive("steering_range", self.steering_range)?;
        positive("edge_resolution", self.edge_resolution)?;
        positive("yaw_resolution", self.yaw_resolution)?;
        if let Some(g) = self.gamma {
            positive("gamma", g)?;
        }
        if !(self.k_rrt.is_finite() && self.k_rrt >= 0.0) {
            return Err(bad("k_rrt", self.k_rrt, "must be finite and >= 0"));
        }
        if !(self.yaw_weight.is_finite() && self.yaw_weight >= 0.0) {
            return Err(bad(
                "yaw_weight",
                self.yaw_weight,
                "must be finite and >= 0",
            ));
        }
        if !(self.goal_tolerance.is_finite() && self.goal_tolerance >= 0.0) {
            return Err(bad(
                "goal_tolerance",
                self.goal_tolerance,
                "must be finite and >= 0",
            ));
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(bad("goal_bias", self.goal_bias, "must be in [0, 1]"));
        }
        if self.record_every == 0 {
            return Err(bad("record_every", 0, "must be >= 1"));
        }
        if let Some(t) = self.time_budget_s {
            positive("time_budget_s", t)?;
        }
        if self.max_iterations.is_none() && self.time_budget_s.is_none() {
            return Err(bad(
                "stop rule",
                "none",
                "set max_iterations and/or time_budget_s",
            ));
        }
        Ok(())
    }

    /// The rewiring constant: the configured one, or `2 (1 + 1/d)^(1/d) (mu / zeta_d)^(1/d)`
    /// with `d = 4`, `mu` = box volume times `2 pi` (a zero-height band counts as 1 m) and
    /// `zeta_4 = pi^2 / 2`.
    pub fn rewiring_gamma(&self) -> f64 {
        if let Some(g) = self.gamma {
            return g;
        }
        let e = |k: usize| (self.bounds_max[k] - self.bounds_min[k]).max(1.0);
        let mu = e(0) * e(1) * e(2) * 2.0 * PI;
        let zeta = PI * PI / 2.0;
        let d = STATE_DIM;
        2.0 * (1.0 + 1.0 / d).powf(1.0 / d) * (mu / zeta).powf(1.0 / d)
    }

    /// The rewiring radius for a tree of `n` vertices:
    /// `min(gamma (ln n / n)^(1/d), steering_range)` (Karaman & Frazzoli 2011, Thm. 38).
    pub fn rewiring_radius(&self, n: usize) -> f64 {
        let n = n.max(2) as f64;
        (self.rewiring_gamma() * (n.ln() / n).powf(1.0 / STATE_DIM)).min(self.steering_range)
    }

    /// The cap `ceil(k_rrt ln n)` (at least 1) on the near set of a tree of `n` vertices, or
    /// `None` without a cap.
    pub fn neighbour_cap(&self, n: usize) -> Option<std::num::NonZeroUsize> {
        if self.k_rrt <= 0.0 {
            return None;
        }
        let k = (self.k_rrt * (n.max(2) as f64).ln()).ceil() as usize;
        std::num::NonZeroUsize::new(k.max(1))
    }

    /// Whether `p` lies in the position box.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|k| p[k] >= self.bounds_min[k] && p[k] <= self.bounds_max[k])
    }
}

/// The search tree: vertex `i` has `states[i]`, `parents[i]` (None for the root) and the
/// cost-to-come `costs[i]`, which always equals `costs[parent] + edge_cost(parent, i)`.
#[derive(Debug, Clone, Default)]
pub struct Tree {
    /// Vertex states.
    pub states: Vec<State>,
    /// Parent of each vertex (`None` for the root, vertex 0).
    pub parents: Vec<Option<usize>>,
    /// Cost-to-come of each vertex.
    pub costs: Vec<f64>,
    /// Seconds since the start at which each vertex was added.
    pub added_s: Vec<f64>,
    children: Vec<Vec<usize>>,
}

impl Tree {
    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// True without vertices.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Number of edges (a tree: vertices - 1).
    pub fn edge_count(&self) -> usize {
        self.parents.iter().filter(|p| p.is_some()).count()
    }

    /// The edges `(parent, child)`.
    pub fn edges(&self) -> Vec<(usize, usize)> {
        self.parents
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.map(|p| (p, i)))
            .collect()
    }

    /// The states from the root to vertex `v`.
    pub fn path_to(&self, v: usize) -> Vec<State> {
        let mut out = Vec::new();
        let mut cur = Some(v);
        while let Some(i) = cur {
            out.push(self.states[i]);
            cur = self.parents[i];
        }
        out.reverse();
        out
    }

    fn push(&mut self, s: State, parent: Option<usize>, cost: f64, t: f64) -> usize {
        let i = self.states.len();
        self.states.push(s);
        self.parents.push(parent);
        self.costs.push(cost);
        self.added_s.push(t);
        self.children.push(Vec::new());
        if let Some(p) = parent {
            self.children[p].push(i);
        }
        i
    }

    /// Moves `v` under `new_parent` with cost-to-come `new_cost` and lowers the costs of all
    /// its descendants by the same amount.
    fn reparent(&mut self, v: usize, new_parent: usize, new_cost: f64) {
        if let Some(old) = self.parents[v] {
            self.children[old].retain(|&c| c != v);
        }
        self.parents[v] = Some(new_parent);
        self.children[new_parent].push(v);
        let delta = self.costs[v] - new_cost;
        let mut stack = vec![v];
        while let Some(u) = stack.pop() {
            self.costs[u] -= delta;
            stack.extend_from_slice(&self.children[u]);
        }
    }
}

/// A sample of the planner's progress.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Record {
    /// Iterations (samples drawn) so far.
    pub iteration: u64,
    /// Wall time since the start (s).
    pub elapsed_s: f64,
    /// Tree vertices.
    pub vertices: usize,
    /// Tree edges.
    pub edges: usize,
    /// Edges whose validity was checked so far (the work the validity checker did).
    pub edges_checked: u64,
    /// Best solution cost so far (`inf` before the first).
    pub best_cost: f64,
}

/// What [`plan`] returns.
#[derive(Debug, Clone)]
pub struct RrtStarResult {
    /// The best path from the start to the goal state (inclusive), if one was found.
    pub path: Option<Vec<State>>,
    /// Its cost (`inf` when none).
    pub cost: f64,
    /// Iterations run.
    pub iterations: u64,
    /// Wall time (s).
    pub elapsed_s: f64,
    /// Iteration and time (s) of the first solution.
    pub first_solution: Option<(u64, f64)>,
    /// State validity queries made.
    pub validity_queries: u64,
    /// The final tree (for plotting and checks).
    pub tree: Tree,
    /// The progress samples, in time order.
    pub history: Vec<Record>,
}

/// Whether every state on the edge `a -> b` strictly between its endpoints is valid, sampled at
/// the configured resolutions; counts queries into `queries`.
fn edge_interior_valid(
    cfg: &RrtStarConfig,
    validity: &dyn StateValidity,
    a: &State,
    b: &State,
    queries: &mut u64,
) -> bool {
    let n = edge_steps(cfg, a, b);
    for i in 1..n {
        let s = a.interpolate(b, i as f64 / n as f64);
        *queries += 1;
        if !validity.is_valid(&s.position, s.yaw) {
            return false;
        }
    }
    true
}

/// Number of sub-steps the edge `a -> b` is checked in.
pub fn edge_steps(cfg: &RrtStarConfig, a: &State, b: &State) -> usize {
    let len = (b.position - a.position).norm();
    let dyaw = wrap_angle(b.yaw - a.yaw).abs();
    let n = (len / cfg.edge_resolution)
        .ceil()
        .max((dyaw / cfg.yaw_resolution).ceil());
    (n as usize).max(1)
}

/// The k-d tree point of a state: `(x, y, z, w cos yaw, w sin yaw)` (see the module docs).
fn key(s: &State, w: f64) -> [f64; 5] {
    let (sn, cs) = s.yaw.sin_cos();
    [s.position.x, s.position.y, s.position.z, w * cs, w * sn]
}

/// The rewiring neighbourhood of `new`. With a cap `k` (the k-nearest RRT* of Karaman &
/// Frazzoli, as OMPL's default): the `k` vertices with the smallest edge cost to `new`, at any
/// distance; without one: the vertices within embedding distance `r`.
///
/// The embedding distance never exceeds the edge cost (see the module docs), so the exact `k`
/// nearest in edge cost are found from the embedding: the `2k` nearest in the embedding suffice
/// when the `k`-th smallest edge cost among them is at most the largest embedding distance
/// among them; otherwise one ball query of that edge cost holds them all.
fn near_set(
    kd: &MutableKdTree<f64, 5>,
    tree: &Tree,
    new: &State,
    w_nn: f64,
    yaw_weight: f64,
    r: f64,
    cap: Option<std::num::NonZeroUsize>,
) -> Vec<usize> {
    let q = key(new, w_nn);
    let Some(k) = cap else {
        return kd
            .query(&q)
            .within::<SquaredEuclidean<f64>>(r * r)
            .execute()
            .iter()
            .map(|n| n.item as usize)
            .collect();
    };
    let k = k.get();
    let cost = |i: usize| edge_cost(&tree.states[i], new, yaw_weight);
    let by_cost = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    let m = std::num::NonZeroUsize::new(2 * k).unwrap_or(std::num::NonZeroUsize::MIN);
    let first = kd.query(&q).nearest_n::<SquaredEuclidean<f64>>(m).execute();
    let reach = first.iter().map(|n| n.distance).fold(0.0, f64::max).sqrt();
    let mut found: Vec<(f64, usize)> = first
        .iter()
        .map(|n| (cost(n.item as usize), n.item as usize))
        .collect();
    found.sort_by(by_cost);
    if found.len() == m.get() && found[k - 1].0 > reach {
        // A vertex beyond the 2k nearest in the embedding may still cost less than the k-th.
        let bound = found[k - 1].0;
        found = kd
            .query(&q)
            .within::<SquaredEuclidean<f64>>(bound * bound)
            .execute()
            .iter()
            .map(|n| (cost(n.item as usize), n.item as usize))
            .collect();
        found.sort_by(by_cost);
    }
    found.truncate(k);
    found.into_iter().map(|(_, i)| i).collect()
}

/// Plans from `start` to `goal` with RRT* (see the module docs). Errors on bad parameters, a
/// start outside the bounds or an invalid start state; an invalid or unreachable goal yields a
/// result without a path.
pub fn plan(
    cfg: &RrtStarConfig,
    validity: &dyn StateValidity,
    start: State,
    goal: State,
) -> Result<RrtStarResult> {
    cfg.validate()?;
    for (what, s) in [("start", &start), ("goal", &goal)] {
        if !(s.position.iter().all(|v| v.is_finite()) && s.yaw.is_finite()) {
            return Err(bad(what, s, "must be finite"));
        }
        if !cfg.contains(&s.position) {
            return Err(bad(what, s.position, "outside the planning bounds"));
        }
    }
    let mut queries = 1u64;
    if !validity.is_valid(&start.position, start.yaw) {
        return Err(bad("start", start, "the start state is not valid"));
    }
    queries += 1;
    let goal_valid = validity.is_valid(&goal.position, goal.yaw);

    let t0 = Instant::now();
    let mut rng = StdRng::seed_from_u64(cfg.seed);
    let mut tree = Tree::default();
    tree.push(start, None, 0.0, 0.0);
    let w = cfg.yaw_weight;
    let w_nn = w.max(1e-3);
    let mut kd: MutableKdTree<f64, 5> = MutableKdTree::default();
    kd.add(&key(&start, w_nn), 0)
        .map_err(|e| bad("k-d tree", format!("{e:?}"), "insertion failed"))?;

    let mut goal_candidates: Vec<(usize, f64)> = Vec::new();
    let mut best: Option<(usize, f64)> = None;
    let mut history = Vec::new();
    let mut first_solution = None;
    let mut edges_checked = 0u64;
    let mut iteration = 0u64;
    // Edge checks of the current iteration: (neighbour, valid).
    let mut checked: Vec<(usize, bool)> = Vec::new();

    let record = |iteration: u64,
                  tree: &Tree,
                  edges_checked: u64,
                  best: &Option<(usize, f64)>,
                  history: &mut Vec<Record>| {
        history.push(Record {
            iteration,
            elapsed_s: t0.elapsed().as_secs_f64(),
            vertices: tree.len(),
            edges: tree.len() - 1,
            edges_checked,
            best_cost: best.map_or(f64::INFINITY, |b| b.1),
        });
    };
    record(0, &tree, 0, &best, &mut history);

    loop {
        if cfg.max_iterations.is_some_and(|m| iteration >= m) {
            break;
        }
        if cfg
            .time_budget_s
            .is_some_and(|t| t0.elapsed().as_secs_f64() >= t)
        {
            break;
        }
        iteration += 1;

        // 1. Sample.
        let sample = if rng.random::<f64>() < cfg.goal_bias {
            goal
        } else {
            let mut p = Vector3::zeros();
            for k in 0..3 {
                let (lo, hi) = (cfg.bounds_min[k], cfg.bounds_max[k]);
                p[k] = if hi > lo {
                    rng.random_range(lo..hi)
                } else {
                    lo
                };
            }
            State {
                position: p,
                yaw: rng.random_range(-PI..PI),
            }
        };
        // 2. Nearest (position) and 3. steer.
        let nearest = kd
            .query(&key(&sample, w_nn))
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute();
        let near_i = nearest.item as usize;
        let from = tree.states[near_i];
        let d = nearest.distance.sqrt();
        if d < 1e-9 {
            if iteration.is_multiple_of(cfg.record_every) {
                record(iteration, &tree, edges_checked, &best, &mut history);
            }
            continue;
        }
        // Steering limits the positional step; yaw follows proportionally.
        let dp = (sample.position - from.position).norm();
        let t = if dp > cfg.steering_range {
            cfg.steering_range / dp
        } else {
            1.0
        };
        let new = from.interpolate(&sample, t);
        queries += 1;
        if !cfg.contains(&new.position) || !validity.is_valid(&new.position, new.yaw) {
            if iteration.is_multiple_of(cfg.record_every) {
                record(iteration, &tree, edges_checked, &best, &mut history);
            }
            continue;
        }

        // 4. Near set and the best valid parent.
        let mut near_set = near_set(
            &kd,
            &tree,
            &new,
            w_nn,
            w,
            cfg.rewiring_radius(tree.len()),
            cfg.neighbour_cap(tree.len()),
        );
        if !near_set.contains(&near_i) {
            near_set.push(near_i);
        }
        let mut by_cost: Vec<(usize, f64)> = near_set
            .iter()
            .map(|&i| (i, tree.costs[i] + edge_cost(&tree.states[i], &new, w)))
            .collect();
        by_cost.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        checked.clear();
        let mut parent = None;
        for &(i, c) in &by_cost {
            edges_checked += 1;
            let ok = edge_interior_valid(cfg, validity, &tree.states[i], &new, &mut queries);
            checked.push((i, ok));
            if ok {
                parent = Some((i, c));
                break;
            }
        }
        let Some((p, c_new)) = parent else {
            if iteration.is_multiple_of(cfg.record_every) {
                record(iteration, &tree, edges_checked, &best, &mut history);
            }
            continue;
        };
        let t_now = t0.elapsed().as_secs_f64();
        let v = tree.push(new, Some(p), c_new, t_now);
        kd.add(&key(&new, w_nn), v as u32)
            .map_err(|e| bad("k-d tree", format!("{e:?}"), "insertion failed"))?;

        // 5. Rewire the near set through the new vertex.
        for &u in &near_set {
            if u == p {
                continue;
            }
            let c_via = c_new + edge_cost(&new, &tree.states[u], w);
            if c_via >= tree.costs[u] - 1e-12 {
                continue;
            }
            let ok = match checked.iter().find(|(i, _)| *i == u) {
                Some(&(_, ok)) => ok,
                None => {
                    edges_checked += 1;
                    edge_interior_valid(cfg, validity, &new, &tree.states[u], &mut queries)
                }
            };
            if ok {
                tree.reparent(u, v, c_via);
            }
        }

        // 6. Goal connection.
        if goal_valid && (new.position - goal.position).norm() <= cfg.goal_tolerance {
            edges_checked += 1;
            if edge_interior_valid(cfg, validity, &new, &goal, &mut queries) {
                goal_candidates.push((v, edge_cost(&new, &goal, w)));
            }
        }
        let had = best.is_some();
        best = goal_candidates
            .iter()
            .map(|&(i, c)| (i, tree.costs[i] + c))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if !had && best.is_some() {
            first_solution = Some((iteration, t0.elapsed().as_secs_f64()));
            record(iteration, &tree, edges_checked, &best, &mut history);
        } else if iteration.is_multiple_of(cfg.record_every) {
            record(iteration, &tree, edges_checked, &best, &mut history);
        }
    }
    record(iteration, &tree, edges_checked, &best, &mut history);
    let (path, cost) = match best {
        Some((v, c)) => {
            let mut path = tree.path_to(v);
            if path.last().is_some_and(|s| s != &goal) {
                path.push(goal);
            }
            (Some(path), c)
        }
        None => (None, f64::INFINITY),
    };
    Ok(RrtStarResult {
        path,
        cost,
        iterations: iteration,
        elapsed_s: t0.elapsed().as_secs_f64(),
        first_solution,
        validity_queries: queries,
        tree,
        history,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The near set is exactly the brute-force answer on a tree of random states: with a cap
    /// `k`, the `k` vertices of smallest edge cost (at any distance); without one, every vertex
    /// within embedding distance `r`.
    #[test]
    fn near_set_equals_brute_force_k_nearest_in_edge_cost_and_the_radius_ball() {
        let mut rng = StdRng::seed_from_u64(3);
        let w = 0.5;
        let random_state = |rng: &mut StdRng| {
            State::new(
                rng.random_range(0.0..40.0),
                rng.random_range(0.0..20.0),
                rng.random_range(0.0..2.0),
                rng.random_range(-PI..PI),
            )
        };
        let mut kd: MutableKdTree<f64, 5> = MutableKdTree::default();
        let mut tree = Tree::default();
        for i in 0..20_000 {
            let s = random_state(&mut rng);
            kd.add(&key(&s, w), i as u32).unwrap();
            tree.push(s, None, 0.0, 0.0);
        }
        let d2 = |a: &[f64; 5], b: &[f64; 5]| (0..5).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>();
        for trial in 0..200 {
            let q = random_state(&mut rng);
            // Radius mode: the embedding ball.
            let r = 1.5;
            let mut got = near_set(&kd, &tree, &q, w, w, r, None);
            got.sort_unstable();
            let want: Vec<usize> = (0..tree.len())
                .filter(|&i| d2(&key(&tree.states[i], w), &key(&q, w)) <= r * r)
                .collect();
            assert_eq!(got, want, "trial {trial}: radius query");
            // k-nearest mode: the k smallest edge costs, whatever the distance.
            let k = 1 + trial % 60;
            let got = near_set(&kd, &tree, &q, w, w, r, std::num::NonZeroUsize::new(k));
            assert_eq!(got.len(), k, "trial {trial}");
            let mut costs: Vec<f64> = (0..tree.len())
                .map(|i| edge_cost(&tree.states[i], &q, w))
                .collect();
            costs.sort_by(f64::total_cmp);
            let kth = costs[k - 1];
            for &i in &got {
                assert!(
                    edge_cost(&tree.states[i], &q, w) <= kth,
                    "trial {trial}: vertex {i} is not among the {k} cheapest"
                );
            }
        }
    }

    #[test]
    fn wrap_angle_lands_in_the_half_open_interval() {
        for a in [-7.0, -PI, -1.0, 0.0, 1.0, PI, 4.0, 13.0] {
            let w = wrap_angle(a);
            assert!(w > -PI - 1e-12 && w <= PI + 1e-12, "{a} -> {w}");
            assert!(
                ((a - w) / (2.0 * PI)).fract().abs() < 1e-9
                    || ((a - w) / (2.0 * PI)).fract().abs() > 1.0 - 1e-9
            );
        }
        assert!(
            (edge_cost(
                &State::new(0.0, 0.0, 0.0, 3.0),
                &State::new(3.0, 4.0, 0.0, -3.0),
                0.5
            ) - (5.0 + 0.5 * (2.0 * PI - 6.0)))
                .abs()
                < 1e-12
        );
    }
}
