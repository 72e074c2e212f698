//! One case: the replay of one condition's exploration. At each step the field allocates the
//! blocks around the camera, the landmarks first observed at that step update the blocks
//! within their reach, and the step's cost, memory and metrics are recorded; every
//! `rebuild_every` steps (and at the last) a batch build over the same blocks and landmarks is
//! timed and compared with the grown field; every `frame_every` steps (and at the last) the
//! top-view grid is recorded.

use std::time::Instant;

use fif_core::field::{BlockField, BlockKey, QueryAt};
use fif_core::{FactorKind, Vector3, VisibilityModel};
use fif_scene::{Aabb, Condition};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::Config;
use super::known::KnownOrder;
use super::metric::best_yaw_log_det;
use super::observe::Observer;
use super::selector::ExplorationSelector;
use super::world::World;
use crate::harness::Result;

/// One record. `record` says which kind; the columns a kind does not use are NaN or 0:
/// - `step`: one replay step (camera position `x, y, z`; `value` = log det at the best yaw
///   there; field size, cost, checks, the future path's metric);
/// - `cell`: a top-view cell at frame `step` (centre `x, y` at flight height `z`; `value` = its
///   best-yaw log det);
/// - `landmark`: a candidate landmark (`x, y, z`; `step` = the step it became known, -1 never).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The scene condition.
    pub condition: String,
    /// `step`, `cell` or `landmark`.
    pub record: String,
    /// The step (see the kinds).
    pub step: i64,
    /// Position (m).
    pub x: f64,
    /// Position (m).
    pub y: f64,
    /// Position (m).
    pub z: f64,
    /// Best-yaw log det (`ln(det + offset)`).
    pub value: f64,
    /// Allocated blocks.
    pub blocks: u64,
    /// Blocks allocated at this step.
    pub new_blocks: u64,
    /// Factor bytes of the block field.
    pub bytes: u64,
    /// Bytes of a dense box over the allocated blocks' extent.
    pub dense_extent_bytes: u64,
    /// Bytes of a dense box over the whole site (interior, height band) at the same lattice.
    pub site_dense_bytes: u64,
    /// Known landmarks after this step.
    pub known: u64,
    /// Landmarks that became known at this step.
    pub new_landmarks: u64,
    /// Seconds allocating the new blocks (their factors from every known landmark).
    pub allocate_s: f64,
    /// Seconds updating the allocated blocks with the new landmarks.
    pub update_s: f64,
    /// Seconds of a batch build over the same blocks and landmarks (NaN: not measured).
    pub rebuild_s: f64,
    /// Largest relative difference grown vs batch (NaN: not compared).
    pub max_rel_diff: f64,
    /// Mean best-yaw log det over the covered poses of the next `lookahead` poses (NaN: none).
    pub future_log_det: f64,
    /// How many of them the field covers.
    pub future_covered: u64,
}

impl Row {
    fn blank(condition: Condition, record: &str, step: i64, p: [f64; 3]) -> Self {
        Self {
            condition: condition.name().into(),
            record: record.into(),
            step,
            x: p[0],
            y: p[1],
            z: p[2],
            value: f64::NAN,
            blocks: 0,
            new_blocks: 0,
            bytes: 0,
            dense_extent_bytes: 0,
            site_dense_bytes: 0,
            known: 0,
            new_landmarks: 0,
            allocate_s: f64::NAN,
            update_s: f64::NAN,
            rebuild_s: f64::NAN,
            max_rel_diff: f64::NAN,
            future_log_det: f64::NAN,
            future_covered: 0,
        }
    }
}

/// What every case shares: the field's visibility model.
pub struct Setup {
    model: VisibilityModel,
}

impl Setup {
    /// The model of `config.map`.
    pub fn new(config: &Config) -> Result<Self> {
        let name: crate::MapName = config.map.parse()?;
        let model = name.model()?.ok_or("the point cloud has no field")?;
        Ok(Self { model })
    }
}

/// Everything one replay holds.
struct Replay<'a> {
    config: &'a Config,
    world: World,
    known: KnownOrder,
    selector: ExplorationSelector,
    region: Aabb,
    field: BlockField,
}

impl<'a> Replay<'a> {
    fn new(condition: Condition, config: &'a Config, setup: &Setup) -> Result<Self> {
        let world = World::new(config, condition);
        let first = Observer::new(&world.scene, config.observe_distance)
            .first_seen(&world.path, &world.landmarks);
        let known = KnownOrder::new(&world.landmarks, &first, world.path.len());
        let selector = ExplorationSelector::new(
            world.condition,
            world.scene.clone(),
            &known.points,
            &known.views,
            config.distance,
            config.view_cone_deg,
        );
        let inside = world
            .scene
            .interior()
            .ok_or("the warehouse has no interior")?;
        let band = config.height_band;
        let region = Aabb::new(
            [inside.min[0], inside.min[1], band[0]],
            [inside.max[0], inside.max[1], band[1]],
        );
        Ok(Self {
            config,
            world,
            known,
            selector,
            region,
            field: empty_field(config, setup)?,
        })
    }

    /// The blocks within the allocation radius of `p` that reach into the region.
    fn keys_near(&self, p: &Vector3) -> Vec<BlockKey> {
        let r = &self.region;
        self.field
            .keys_around(p, self.config.allocation_radius)
            .into_iter()
            .filter(|k| {
                let (lo, hi) = self.field.block_bounds(*k);
                (0..3).all(|a| lo[a] <= r.max[a] && hi[a] >= r.min[a])
            })
            .collect()
    }
}

fn empty_field(config: &Config, setup: &Setup) -> Result<BlockField> {
    Ok(BlockField::new(
        setup.model.clone(),
        FactorKind::Information,
        config.origin,
        config.resolution,
        config.block_size,
        1.0,
    )?)
}

/// The rows of one condition's replay.
pub fn run(condition: Condition, config: &Config, setup: &Setup) -> Result<Vec<Row>> {
    let mut replay = Replay::new(condition, config, setup)?;
    let steps = replay.world.path.len();
    if steps == 0 {
        return Err(format!("{}: the path has no pose", condition.name()).into());
    }
    let site = site_dense_bytes(&replay.field, &replay.region, config);
    let mut rows = Vec::new();
    for k in 0..steps {
        let last = k + 1 == steps;
        let mut row = replay.advance(k)?;
        row.site_dense_bytes = site;
        if last || (k + 1) % config.rebuild_every == 0 {
            let (seconds, diff) = replay.rebuild(k, setup)?;
            row.rebuild_s = seconds;
            row.max_rel_diff = diff;
        }
        rows.push(row);
        if last || k % config.frame_every == 0 {
            rows.extend(replay.cells(k));
        }
    }
    rows.extend(replay.landmark_rows());
    Ok(rows)
}

impl Replay<'_> {
    /// Step `k`: allocate around the camera, add the new landmarks, record.
    fn advance(&mut self, k: usize) -> Result<Row> {
        let p = self.world.path[k].translation;
        let keys = self.keys_near(&p);
        let t = Instant::now();
        let new_blocks = self.field.allocate(&keys, &self.selector)?;
        let allocate_s = t.elapsed().as_secs_f64();
        let ids = self.known.new_at(k);
        let t = Instant::now();
        if !ids.is_empty() {
            self.field
                .add_landmarks(&self.known.points[ids.clone()], &self.selector)?;
        }
        let update_s = t.elapsed().as_secs_f64();
        let mut row = Row::blank(self.world.condition, "step", k as i64, p.into());
        row.value = self.log_det(&p);
        row.blocks = self.field.n_blocks() as u64;
        row.new_blocks = new_blocks as u64;
        row.bytes = self.field.factor_bytes() as u64;
        row.dense_extent_bytes = self.field.dense_extent_bytes() as u64;
        row.known = self.field.landmarks().len() as u64;
        row.new_landmarks = ids.len() as u64;
        row.allocate_s = allocate_s;
        row.update_s = update_s;
        let ahead =
            &self.world.path[k + 1..(k + 1 + self.config.lookahead).min(self.world.path.len())];
        let values: Vec<f64> = ahead
            .iter()
            .map(|pose| self.log_det(&pose.translation))
            .filter(|v| v.is_finite())
            .collect();
        row.future_covered = values.len() as u64;
        if !values.is_empty() {
            row.future_log_det = values.iter().sum::<f64>() / values.len() as f64;
        }
        Ok(row)
    }

    /// The best-yaw log det of the grown field at `p` (NaN where it does not cover `p`).
    fn log_det(&self, p: &Vector3) -> f64 {
        best_yaw_log_det(&self.field.at(QueryAt::Trilinear), p, self.config.yaws)
            .unwrap_or(f64::NAN)
    }

    /// A batch build over the grown field's blocks and the landmarks known after step `k`:
    /// its seconds and the largest relative difference of the grown field from it.
    fn rebuild(&self, k: usize, setup: &Setup) -> Result<(f64, f64)> {
        let known = self.known.known[k];
        let t = Instant::now();
        let mut batch = empty_field(self.config, setup)?;
        if known > 0 {
            batch.add_landmarks(&self.known.points[..known], &self.selector)?;
        }
        batch.allocate(&self.field.block_keys(), &self.selector)?;
        let seconds = t.elapsed().as_secs_f64();
        Ok((seconds, self.field.max_relative_difference(&batch)?))
    }

    /// The top-view cells at frame `k`: every lattice cell (`x, y` of its lower corner) at
    /// flight height whose trilinear corners are allocated, with its best-yaw log det at the
    /// cell centre.
    fn cells(&self, k: usize) -> Vec<Row> {
        let (h, res) = (self.config.height, self.field.res());
        let mut corners = std::collections::BTreeSet::new();
        let b = self.field.block_size() as i64;
        for key in self.field.block_keys() {
            for ly in 0..b {
                for lx in 0..b {
                    corners.insert((key[0] * b + lx, key[1] * b + ly));
                }
            }
        }
        let centres: Vec<Vector3> = corners
            .into_iter()
            .map(|(gx, gy)| {
                let c = self.field.point([gx, gy, 0]);
                Vector3::new(c.x + 0.5 * res, c.y + 0.5 * res, h)
            })
            .filter(|c| self.field.covered(c))
            .collect();
        centres
            .par_iter()
            .map(|c| {
                let mut row = Row::blank(self.world.condition, "cell", k as i64, (*c).into());
                row.value = self.log_det(c);
                row
            })
            .collect()
    }

    /// One row per candidate landmark, with the step it became known (-1: never).
    fn landmark_rows(&self) -> Vec<Row> {
        let mut step = vec![-1i64; self.world.landmarks.len()];
        for k in 0..self.known.known.len() {
            for i in self.known.new_at(k) {
                step[self.known.order[i]] = k as i64;
            }
        }
        self.world
            .landmarks
            .iter()
            .zip(step)
            .map(|(l, s)| Row::blank(self.world.condition, "landmark", s, l.coords.into()))
            .collect()
    }
}

/// Bytes of a dense box over the lattice points of `region` (the site a dense field would have
/// to cover up front).
fn site_dense_bytes(field: &BlockField, region: &Aabb, config: &Config) -> u64 {
    let res = config.resolution;
    let points: u64 = (0..3)
        .map(|a| {
            let o = config.origin[a];
            let lo = ((region.min[a] - o) / res).ceil() as i64;
            let hi = ((region.max[a] - o) / res).floor() as i64;
            (hi - lo + 1).max(0) as u64
        })
        .product();
    points * (field.stride() * std::mem::size_of::<f64>()) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Config {
        let mut c: Config =
            toml::from_str(include_str!("../../config/incremental.toml")).expect("config");
        c.max_steps = 8;
        c.landmarks = 200;
        c.rebuild_every = 3;
        c.frame_every = 4;
        c.yaws = 4;
        c
    }

    #[test]
    fn a_small_replay_grows_its_field_equal_to_batch_builds() {
        let config = small();
        config.check().expect("valid");
        let setup = Setup::new(&config).expect("model");
        let rows = run(Condition::PaperLike, &config, &setup).expect("replay");
        let steps: Vec<&Row> = rows.iter().filter(|r| r.record == "step").collect();
        assert_eq!(steps.len(), 8);
        let checked: Vec<&&Row> = steps
            .iter()
            .filter(|r| r.max_rel_diff.is_finite())
            .collect();
        assert_eq!(checked.len(), 3, "steps 3, 6 and the last");
        for r in &checked {
            assert!(
                r.max_rel_diff <= 1e-12,
                "step {}: {}",
                r.step,
                r.max_rel_diff
            );
            assert!(r.rebuild_s > 0.0);
        }
        let per_block = steps[0].bytes / steps[0].blocks;
        for w in steps.windows(2) {
            assert!(w[1].known >= w[0].known && w[1].blocks >= w[0].blocks);
            assert_eq!(w[1].known - w[0].known, w[1].new_landmarks);
            assert_eq!(w[1].blocks - w[0].blocks, w[1].new_blocks);
        }
        for r in &steps {
            assert_eq!(r.bytes, r.blocks * per_block);
            assert!(r.bytes <= r.dense_extent_bytes);
            assert!(r.value.is_finite(), "the camera's own position is covered");
        }
        assert!(steps[7].known > 0, "the camera observed landmarks");
        let cells = rows.iter().filter(|r| r.record == "cell").count();
        let frames: std::collections::BTreeSet<i64> = rows
            .iter()
            .filter(|r| r.record == "cell")
            .map(|r| r.step)
            .collect();
        assert!(cells > 0 && frames == [0, 4, 7].into_iter().collect());
        let landmarks: Vec<&Row> = rows.iter().filter(|r| r.record == "landmark").collect();
        assert_eq!(landmarks.len(), 200);
        let known = landmarks.iter().filter(|r| r.step >= 0).count() as u64;
        assert_eq!(known, steps[7].known);
    }
}
