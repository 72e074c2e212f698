//! One case: the views of one condition and landmark set (all planned views, or one slice of the
//! free-space sample, rendered and registered here), each with every predictor at its camera pose.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use fif_core::{DistanceRange, PinholeCamera, PointCloudMap, Pose, Vector3};
use fif_plan::CameraMount;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

use super::config::Config;
use super::predictor::{Population, Predictor, Row};
use crate::harness::config::{self, resolve};
use crate::harness::{HarnessError, Result};
use crate::layout::{Layout, RunKey};
use crate::planning::{MapVariant, WarehouseSelector, condition};
use crate::worlds::{WorldMaps, Worlds};
use crate::{plan_eval, rrt};

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// One unit of work.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// Planned views or free poses.
    pub population: Population,
    /// Scene condition.
    pub condition: String,
    /// Landmark set.
    pub landmarks: String,
    /// The free poses `[first, first + count)` of the condition's sample (0, 0 for planned).
    pub first: usize,
    /// How many.
    pub count: usize,
    /// The files its rows depend on besides the config ([`case_inputs`]): in the key by their
    /// names in the output root and their contents (the runner adds them), not by their paths,
    /// so that a shard under its own root keys the case the same.
    #[serde(skip)]
    pub inputs: Vec<PathBuf>,
}

/// The files the rows of a case depend on: the planners' configs this experiment reads (with
/// their quick overlays), the landmark set (with its tracks and the mapping views when the
/// tracks are evaluated), and plan_eval's views (planned) or the condition's SfM model (free).
pub fn case_inputs(
    config: &Config,
    layout: &Layout,
    population: Population,
    condition: &str,
    landmarks: &str,
) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for p in [&config.rrt_config, &config.plan_eval_config] {
        let p = resolve(p);
        v.push(config::overlay_path(&p));
        v.push(p);
    }
    v.push(layout.landmark_set(condition, landmarks));
    if config.tracks.is_some() {
        v.push(layout.landmark_tracks(condition, landmarks));
        v.push(layout.mapping_views(condition));
    }
    v.push(match population {
        Population::Planned => layout.artifact(&plan_eval::VIEWS).with_extension("parquet"),
        Population::Free => layout.model_pointer(condition),
    });
    v
}

impl Case {
    /// `planned/<condition>/<set>` or `free/<condition>/<set>/<first>`.
    pub fn id(&self) -> String {
        let base = format!(
            "{}/{}/{}",
            self.population.name(),
            self.condition,
            self.landmarks
        );
        match self.population {
            Population::Planned => base,
            Population::Free => format!("{base}/{:05}", self.first),
        }
    }
}

/// The planners' configs this experiment reads (with their quick overlays in a quick run).
pub struct Inputs {
    /// RRT*'s config.
    pub rrt: rrt::Config,
    /// plan_eval's config.
    pub eval: plan_eval::Config,
}

impl Inputs {
    /// Loads both.
    pub fn load(config: &Config, quick: bool) -> Result<Self> {
        let rrt: rrt::Config = config::load(&resolve(&config.rrt_config), quick, &[])?.config;
        rrt.check()?;
        let eval = config::load(&resolve(&config.plan_eval_config), quick, &[])?.config;
        Ok(Self { rrt, eval })
    }
}

/// What the cases share: the configs, the worlds with the maps (built on first use), and the
/// registration (the COLMAP bridge, opened by the first free case).
pub struct Setup {
    inputs: Inputs,
    variants: Vec<MapVariant>,
    worlds: Worlds,
    layout: Layout,
    registration: OnceLock<std::result::Result<plan_eval::Setup, String>>,
    fits: OnceLock<std::result::Result<Vec<MatchabilityRow>, String>>,
    /// The statistics step of the rows the tables, figures and page are made from (the rows'
    /// address and length: the harness passes the same rows to all three).
    analysed: OnceLock<((usize, usize), Vec<super::report::Analysed>)>,
}

impl Setup {
    /// The set-up of `config` under `layout`.
    pub fn new(config: &Config, layout: &Layout, quick: bool) -> Result<Self> {
        let inputs = Inputs::load(config, quick)?;
        let variants = config.all_maps()?;
        let mut source = inputs.rrt.worlds.clone();
        source.conditions = config.conditions.clone();
        source.landmark_sets = config.landmark_sets.clone();
        let mut specs = BTreeMap::new();
        for c in &config.conditions {
            specs.insert(c.clone(), inputs.rrt.build_for(c)?);
        }
        Ok(Self {
            worlds: Worlds::new(&source, layout, variants.clone(), specs),
            inputs,
            variants,
            layout: layout.clone(),
            registration: OnceLock::new(),
            fits: OnceLock::new(),
            analysed: OnceLock::new(),
        })
    }

    fn registration(&self, config: &Config) -> Result<&plan_eval::Setup> {
        self.registration
            .get_or_init(|| {
                plan_eval::Setup::new(&self.inputs.eval, &self.layout, &config.conditions)
                    .map_err(|e| e.to_string())
            })
            .as_ref()
            .map_err(|e| err(e.clone()))
    }
}

/// The matchability learned from one landmark set's tracks (table `matchability`).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct MatchabilityRow {
    /// Scene condition.
    pub condition: String,
    /// Landmark set.
    pub landmarks: String,
    /// Mapping views.
    pub views: u64,
    /// Learned cone half-angle about the matched directions (deg).
    pub width_deg: f64,
    /// Learned distance factor (inf: unbounded).
    pub scale: f64,
    /// Youden's J at the choice (leave-one-view-out).
    pub youden_j: f64,
    /// Matched pairs admitted.
    pub tpr: f64,
    /// Visible, unmatched pairs admitted.
    pub fpr: f64,
    /// Matched (view, landmark) pairs.
    pub matched_pairs: u64,
    /// Visible, unmatched pairs.
    pub unmatched_pairs: u64,
}

impl Setup {
    /// The matchability of every condition and landmark set of `config` (learned from the
    /// tracks, without building any map; once per set-up: the tables and the page share it).
    pub fn matchability_rows(&self, config: &Config) -> Result<Vec<MatchabilityRow>> {
        self.fits
            .get_or_init(|| self.learn_matchability(config).map_err(|e| e.to_string()))
            .clone()
            .map_err(err)
    }

    /// `f` of the statistics step of `rows` ([`super::report::analyse`], its bootstrap included),
    /// computed once for the rows the tables, figures and page share.
    pub(crate) fn with_analysed<T>(
        &self,
        config: &Config,
        rows: &[Row],
        f: impl FnOnce(&[super::report::Analysed]) -> T,
    ) -> T {
        let id = (rows.as_ptr() as usize, rows.len());
        let (seen, a) = self
            .analysed
            .get_or_init(|| (id, super::report::analyse(config, rows)));
        if *seen == id {
            f(a)
        } else {
            f(&super::report::analyse(config, rows))
        }
    }

    fn learn_matchability(&self, config: &Config) -> Result<Vec<MatchabilityRow>> {
        let mut out = Vec::new();
        for c in &config.conditions {
            for l in &config.landmark_sets {
                // A world this run built has learned its matchability already.
                let world = match self.worlds.built(c, l) {
                    Some(wm) => wm.world.clone(),
                    None => self.worlds.world(c, l).map_err(err)?,
                };
                let m = world.matchability().map_err(err)?;
                let f = m.fit;
                out.push(MatchabilityRow {
                    condition: c.clone(),
                    landmarks: l.clone(),
                    views: world.tracks.as_ref().map_or(0, |t| t.views.len() as u64),
                    width_deg: f.width_deg,
                    scale: f.scale,
                    youden_j: f.youden_j,
                    tpr: f.tpr,
                    fpr: f.fpr,
                    matched_pairs: f.positives,
                    unmatched_pairs: f.negatives,
                });
            }
        }
        Ok(out)
    }
}

/// A view before its predictors: where, and how it registered.
struct View {
    unit: String,
    view: u64,
    pose: Pose,
    success: bool,
    inliers: u64,
    rejected_by: String,
}

/// The rows of `case`.
pub fn run(case: &Case, config: &Config, setup: &Setup) -> Result<Vec<Row>> {
    let views = match case.population {
        Population::Planned => planned_views(case, setup)?,
        Population::Free => free_views(case, config, setup)?,
    };
    let wm = setup.worlds.get(&case.condition, &case.landmarks)?;
    let spec = setup.inputs.rrt.build_for(&case.condition)?;
    let counts = Counts::new(&wm, config, &spec)?;
    let (lo, hi) = (spec.region_min, spec.region_max);
    Ok(views
        .into_iter()
        .map(|v| {
            let t = v.pose.translation;
            let axis = v.pose.optical_axis();
            let inside = (0..3).all(|k| t[k] >= lo[k] && t[k] <= hi[k]);
            let mut row = Row {
                condition: case.condition.clone(),
                landmarks: case.landmarks.clone(),
                population: case.population,
                unit: v.unit,
                view: v.view,
                x: t.x,
                y: t.y,
                z: t.z,
                yaw_deg: axis.y.atan2(axis.x).to_degrees(),
                inside,
                success: v.success,
                inliers: v.inliers,
                rejected_by: v.rejected_by,
                pc_det: f64::NAN,
                pc_trace: f64::NAN,
                gp_det: f64::NAN,
                gp_trace: f64::NAN,
                quad_det_05: f64::NAN,
                quad_trace_05: f64::NAN,
                quad_det_08: f64::NAN,
                quad_trace_08: f64::NAN,
                fov_count: counts.fov.visible_count(&v.pose) as u64,
                selected_count: counts.selected.visible_count(&v.pose) as u64,
                gp_det_tracks: f64::NAN,
                tracks_count: counts
                    .tracks
                    .as_ref()
                    .map_or(0, |t| t.visible_count(&v.pose) as u64),
            };
            for variant in &setup.variants {
                let Some(col) = Predictor::Map(*variant).column() else {
                    continue;
                };
                let value = wm
                    .map(variant)
                    .ok()
                    .and_then(|m| m.objective.value(&v.pose).ok())
                    .filter(|_| inside || matches!(variant, MapVariant::PointCloud(_)))
                    .unwrap_or(f64::NAN);
                row.set(col, value);
            }
            row
        })
        .collect())
}

/// The landmark-count baselines of a world.
struct Counts {
    fov: PointCloudMap<DistanceRange>,
    selected: PointCloudMap<WarehouseSelector>,
    tracks: Option<PointCloudMap<WarehouseSelector>>,
}

impl Counts {
    fn new(wm: &WorldMaps, config: &Config, spec: &crate::planning::MapBuildSpec) -> Result<Self> {
        let camera = PinholeCamera::default();
        let lm = wm.world.landmarks.clone();
        let range = DistanceRange {
            min: config.fov_range_m.0,
            max: config.fov_range_m.1,
        };
        let tracks = match config.tracks {
            None => None,
            Some(_) => Some(
                PointCloudMap::new(
                    lm.clone(),
                    camera,
                    WarehouseSelector::with_tracks(&wm.world, spec).map_err(err)?,
                    1.0,
                )
                .map_err(err)?,
            ),
        };
        Ok(Self {
            fov: PointCloudMap::new(lm.clone(), camera, range, 1.0).map_err(err)?,
            selected: PointCloudMap::new(lm, camera, WarehouseSelector::new(&wm.world, spec), 1.0)
                .map_err(err)?,
            tracks,
        })
    }
}

/// The planned views of the case's condition and landmark set, with their outcomes from
/// plan_eval's rows and their poses from the runs' pose files.
fn planned_views(case: &Case, setup: &Setup) -> Result<Vec<View>> {
    let rows = crate::harness::table::read(&setup.layout, &plan_eval::VIEWS)?;
    let mut poses: BTreeMap<String, Vec<Pose>> = BTreeMap::new();
    let mut out = Vec::new();
    for r in rows
        .into_iter()
        .filter(|r| r.condition == case.condition && r.landmarks == case.landmarks)
    {
        let key = RunKey {
            experiment: r.planner.clone(),
            condition: r.condition.clone(),
            config: r.config.clone(),
            landmarks: r.landmarks.clone(),
            map: MapVariant::parse(&r.map).map_err(err)?,
            seed: (r.planner == "rrt").then_some(r.seed),
        };
        let unit = format!("{}/{}", key.experiment, key.id());
        if !poses.contains_key(&unit) {
            let path = setup.layout.run_poses(&key);
            let p = fif_sim::read_poses(&path).map_err(err)?;
            poses.insert(unit.clone(), p);
        }
        let pose = poses[&unit].get(r.view as usize).copied().ok_or_else(|| {
            err(format!(
                "{}: view {} is not among its {} poses",
                setup.layout.run_poses(&key).display(),
                r.view,
                poses[&unit].len()
            ))
        })?;
        out.push(View {
            unit,
            view: r.view,
            pose,
            success: !r.failure,
            inliers: r.inliers,
            rejected_by: r.rejected_by,
        });
    }
    Ok(out)
}

/// The first `n` poses of the free-space sample of `condition`: body positions uniform in RRT*'s
/// sampling bounds with at least the robot radius of clearance, yaw uniform, the camera mounted as
/// RRT*'s. The same for every landmark set; a prefix of a longer sample.
pub fn free_sample(config: &Config, rrt: &rrt::Config, cond: &str, n: usize) -> Result<Vec<Pose>> {
    let settings = rrt.settings(cond)?;
    let scene =
        fif_scene::Scene::warehouse_with(rrt.worlds.scene_seed, condition(cond).map_err(err)?);
    let mount: CameraMount = rrt::run::mount(rrt);
    let (lo, hi) = (settings.bounds_min, settings.bounds_max);
    let mut rng = rand::rngs::StdRng::seed_from_u64(config.free.seed);
    let mut out = Vec::with_capacity(n);
    let mut tries = 0usize;
    while out.len() < n {
        tries += 1;
        if tries > 1000 * n.max(1) {
            return Err(err(format!(
                "{cond}: found {} of {n} free poses with {} m clearance in {lo:?}-{hi:?}",
                out.len(),
                settings.robot_radius
            )));
        }
        let p = Vector3::new(
            rng.random_range(lo[0]..=hi[0]),
            rng.random_range(lo[1]..=hi[1]),
            rng.random_range(lo[2]..=hi[2]),
        );
        let yaw = rng.random_range(0.0..std::f64::consts::TAU);
        if scene.signed_distance(&p) > settings.robot_radius {
            out.push(mount.camera_pose_level(&p, yaw));
        }
    }
    Ok(out)
}

/// The case's slice of the free sample, rendered and registered against the landmark set's model.
fn free_views(case: &Case, config: &Config, setup: &Setup) -> Result<Vec<View>> {
    let all = free_sample(
        config,
        &setup.inputs.rrt,
        &case.condition,
        case.first + case.count,
    )?;
    let poses = &all[case.first..];
    let eval = &setup.inputs.eval;
    let what = format!("free poses {} of {}", case.id(), case.condition);
    let opts = plan_eval::run::registration_for_set(eval, &case.landmarks, &what)?;
    let regs = plan_eval::run::register(
        setup.registration(config)?,
        eval,
        &case.condition,
        poses,
        &opts,
        &what,
    )?;
    Ok(poses
        .iter()
        .zip(regs)
        .enumerate()
        .map(|(i, (pose, g))| View {
            unit: format!("pose-{}", case.first + i),
            view: (case.first + i) as u64,
            pose: *pose,
            success: !g.is_failure(eval.max_position_m, eval.max_rotation_deg),
            inliers: g.num_inliers as u64,
            rejected_by: g.rejected_by.name().into(),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_free_sample_is_seeded_collision_free_and_a_prefix_of_a_longer_one() {
        let path = config::default_path("predictive");
        let c: Config = config::load(&path, false, &[]).expect("loads").config;
        let rrt: rrt::Config = config::load(&resolve(&c.rrt_config), false, &[])
            .expect("loads")
            .config;
        let long = free_sample(&c, &rrt, "paper-like", 40).expect("samples");
        let short = free_sample(&c, &rrt, "paper-like", 15).expect("samples");
        assert_eq!(&long[..15], &short[..]);
        let s = rrt.settings("paper-like").expect("settings");
        let scene = fif_scene::Scene::warehouse_with(
            rrt.worlds.scene_seed,
            fif_scene::Condition::PaperLike,
        );
        let mount = rrt::run::mount(&rrt);
        let mut yaws = Vec::new();
        for p in &long {
            // The body sits camera_offset behind the camera along its level optical axis.
            let axis = p.optical_axis();
            assert!(axis.z.abs() < 1e-12, "a level camera");
            let body = p.translation - axis * mount.t_bc.x;
            assert!(scene.signed_distance(&body) > s.robot_radius);
            for k in 0..3 {
                assert!(body[k] >= s.bounds_min[k] - 1e-9 && body[k] <= s.bounds_max[k] + 1e-9);
            }
            yaws.push(axis.y.atan2(axis.x));
        }
        // Yaws cover the circle: some in each quadrant.
        for q in 0..4 {
            let lo = -std::f64::consts::PI + q as f64 * std::f64::consts::FRAC_PI_2;
            assert!(
                yaws.iter()
                    .any(|&y| y >= lo && y < lo + std::f64::consts::FRAC_PI_2)
            );
        }
    }
}
