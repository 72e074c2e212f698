//! One case: one map at one size of one sweep. A field case builds the field (timed, within the
//! memory budget) and times its queries; a point-cloud case times the exact queries.

use std::time::Instant;

use fif_core::field::BuildOptions;
use fif_core::{AllLandmarks, FactorKind, Field, FifError, Lattice, Point3, Pose, QueryAt};
use serde::{Deserialize, Serialize};

use super::Config;
use super::queries::{Query, query_rows};
use crate::MapName;
use crate::harness::{HarnessError, Result};

/// The landmark sweep (the lattice fixed) or the lattice sweep (the landmarks fixed).
pub const SWEEPS: [&str; 2] = ["landmarks", "lattice"];

/// One unit of work: `map` at `size` (a landmark count, or lattice subdivisions per metre) of
/// `sweep`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// `landmarks` or `lattice`.
    pub sweep: String,
    /// The map (`PC` or a field in the paper's notation).
    pub map: String,
    /// The landmark count (landmark sweep) or the subdivisions per metre (lattice sweep).
    pub size: usize,
}

/// One measurement: a build, or one query kind over one pose set in one mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// `landmarks` or `lattice`.
    pub sweep: String,
    /// The map (`PC` is the point cloud).
    pub map: String,
    /// Landmarks in the map.
    pub landmarks: u64,
    /// Lattice points (0 for the point cloud).
    pub lattice_points: u64,
    /// `build` or `query`.
    pub stage: String,
    /// `build`, `fim`, `det` or `trace`.
    pub metric: String,
    /// `nearest`, `trilinear` (fields), `exact` (point cloud) or `-` (builds).
    pub at: String,
    /// `random`, `trajectory` or `-` (builds).
    pub poses: String,
    /// `single` (one call per pose), `batched` (`fif_core::batch`) or `-` (builds).
    pub mode: String,
    /// Median time (us; per pose for queries, the whole build for builds).
    pub median_us: f64,
    /// 10th percentile over repetitions (us).
    pub p10_us: f64,
    /// 90th percentile over repetitions (us).
    pub p90_us: f64,
    /// Repetitions behind the percentiles.
    pub n: u64,
    /// Poses per timed pass (queries).
    pub pose_count: u64,
    /// Memory of the map (bytes: factor storage, or 3 doubles per landmark for the point cloud).
    pub bytes: f64,
    /// Threads the measurement ran on (builds: the build's; batched queries: the batch's;
    /// one call per pose: 1).
    pub threads: u64,
    /// `ok`, or `over budget` (the build was refused by the memory budget; nothing measured).
    pub status: String,
}

/// What every case shares: the largest landmark set, the two pose sets, the budget.
pub struct Setup {
    landmarks: Vec<Point3>,
    /// Random poses in 0.8x the field range.
    pub random: Vec<Pose>,
    /// Poses along a trajectory (consecutive poses close together).
    pub trajectory: Vec<Pose>,
    reps: usize,
    build_pool: rayon::ThreadPool,
    /// The pool of the batched queries.
    pub batch_pool: rayon::ThreadPool,
    budget: usize,
    landmark_sweep_subdivisions: usize,
    lattice_landmarks: usize,
}

/// `n` poses on the diagonal of the pose box, the optical axis horizontal and turning once
/// about the vertical along the way.
pub fn trajectory(n: usize) -> Vec<Pose> {
    let (lo, hi) = fif_sim::paper_pose_box();
    let (a, b) = (fif_core::Vector3::from(lo), fif_core::Vector3::from(hi));
    (0..n)
        .map(|i| {
            let s = i as f64 / (n.max(2) - 1) as f64;
            let yaw = std::f64::consts::TAU * s;
            let axis = fif_core::Vector3::new(yaw.cos(), yaw.sin(), 0.0);
            Pose::new(fif_sim::rotation_for_axis(&axis), a + (b - a) * s)
        })
        .collect()
}

impl Setup {
    /// The setting of `config`.
    pub fn new(config: &Config) -> Result<Self> {
        config.check()?;
        let (lo, hi) = fif_sim::paper_pose_box();
        Ok(Self {
            landmarks: fif_sim::paper_box_landmarks(config.max_landmarks(), config.landmark_seed),
            random: fif_sim::random_poses(config.poses, lo, hi, config.pose_seed),
            trajectory: trajectory(config.trajectory_poses),
            reps: config.repetitions,
            build_pool: pool(config.build_threads)?,
            batch_pool: pool(config.batch_threads)?,
            budget: config.budget_bytes(),
            landmark_sweep_subdivisions: config.landmark_sweep_subdivisions,
            lattice_landmarks: config.lattice_landmarks,
        })
    }

    /// Repetitions of each timed pass.
    pub fn reps(&self) -> usize {
        self.reps
    }
}

/// A thread pool of `threads` threads (0: all cores).
fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| HarnessError::Experiment(format!("thread pool: {e}")))
}

/// The paper's field region at resolution `1/k` m: `(9k + 1)^2 (4k + 1)` points.
pub fn lattice(k: usize) -> Result<Lattice> {
    Ok(Lattice::new(
        fif_sim::PAPER_FIELD_MIN,
        fif_sim::PAPER_FIELD_MAX,
        1.0 / k as f64,
    )?)
}

/// What every row of a case shares.
#[derive(Debug, Clone)]
pub struct Head {
    /// The sweep.
    pub sweep: String,
    /// The map.
    pub map: String,
    /// Landmarks.
    pub landmarks: u64,
    /// Lattice points.
    pub lattice_points: u64,
}

impl Head {
    /// A row with this head and `f64::NAN` / `-` elsewhere.
    pub fn row(&self, stage: &str, metric: &str) -> Row {
        Row {
            sweep: self.sweep.clone(),
            map: self.map.clone(),
            landmarks: self.landmarks,
            lattice_points: self.lattice_points,
            stage: stage.into(),
            metric: metric.into(),
            at: "-".into(),
            poses: "-".into(),
            mode: "-".into(),
            median_us: f64::NAN,
            p10_us: f64::NAN,
            p90_us: f64::NAN,
            n: 0,
            pose_count: 0,
            bytes: f64::NAN,
            threads: 1,
            status: "ok".into(),
        }
    }
}

/// Runs one case.
pub fn run(case: &Case, s: &Setup) -> Result<Vec<Row>> {
    let (n, k) = match case.sweep.as_str() {
        "landmarks" => (case.size, s.landmark_sweep_subdivisions),
        _ => (s.lattice_landmarks, case.size),
    };
    let landmarks = &s.landmarks[..n.min(s.landmarks.len())];
    let mut head = Head {
        sweep: case.sweep.clone(),
        map: case.map.clone(),
        landmarks: landmarks.len() as u64,
        lattice_points: 0,
    };
    if case.map == "PC" {
        return point_cloud(&head, landmarks, s);
    }
    let lattice = lattice(k)?;
    head.lattice_points = lattice.len() as u64;
    field(&head, &case.map.parse()?, lattice, landmarks, s)
}

fn point_cloud(head: &Head, landmarks: &[Point3], s: &Setup) -> Result<Vec<Row>> {
    let pc = crate::point_cloud(landmarks)?;
    let mut memory = head.row("build", "build");
    memory.bytes = (landmarks.len() * 3 * 8) as f64;
    let mut rows = vec![memory];
    rows.extend(query_rows(&pc, "exact", &Query::information(), head, s));
    Ok(rows)
}

fn field(
    head: &Head,
    name: &MapName,
    lattice: Lattice,
    landmarks: &[Point3],
    s: &Setup,
) -> Result<Vec<Row>> {
    let model = name
        .model()?
        .ok_or_else(|| format!("{}: not a field", name.label))?;
    let kind = name.kind().ok_or("a field has a kind")?;
    let options = BuildOptions {
        memory_budget: Some(s.budget),
        ..BuildOptions::default()
    };
    let mut row = head.row("build", "build");
    row.threads = s.build_pool.current_num_threads() as u64;
    let start = Instant::now();
    let built = s
        .build_pool
        .install(|| Field::<f64>::build(model, kind, lattice, landmarks, &AllLandmarks, options));
    let secs = start.elapsed().as_secs_f64();
    let field = match built {
        Ok(f) => f,
        Err(FifError::MemoryBudget { .. }) => {
            row.status = "over budget".into();
            row.bytes = (lattice.len() * name_stride(name)? * 8) as f64;
            return Ok(vec![row]);
        }
        Err(e) => return Err(format!("{}: {e}", name.label).into()),
    };
    (row.median_us, row.p10_us, row.p90_us, row.n) = (secs * 1e6, secs * 1e6, secs * 1e6, 1);
    row.bytes = field.factor_bytes() as f64;
    let mut rows = vec![row];
    let queries = match kind {
        FactorKind::Information => Query::information(),
        FactorKind::Trace => Query::trace_only(),
    };
    for (at, label) in [
        (QueryAt::Nearest, "nearest"),
        (QueryAt::Trilinear, "trilinear"),
    ] {
        rows.extend(query_rows(&field.at(at), label, &queries, head, s));
    }
    Ok(rows)
}

/// Numbers per lattice point of `name`'s field.
fn name_stride(name: &MapName) -> Result<usize> {
    let model = name
        .model()?
        .ok_or_else(|| format!("{}: not a field", name.label))?;
    Ok(fif_core::VisibilityApprox::len(&model) * name.kind().map_or(1, FactorKind::width))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattices_have_the_stated_point_counts() {
        for k in [1, 2, 3, 15] {
            assert_eq!(lattice(k).unwrap().len(), (9 * k + 1).pow(2) * (4 * k + 1));
        }
        assert_eq!(lattice(2).unwrap().len(), 3249);
    }

    #[test]
    fn the_trajectory_stays_in_the_pose_box_with_small_steps() {
        let t = trajectory(200);
        let (lo, hi) = fif_sim::paper_pose_box();
        for p in &t {
            for a in 0..3 {
                assert!(p.translation[a] >= lo[a] - 1e-12 && p.translation[a] <= hi[a] + 1e-12);
            }
        }
        let step = (t[1].translation - t[0].translation).norm();
        assert!(step < 0.1, "{step}");
    }
}
