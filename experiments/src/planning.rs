//! The planning experiments' shared set-up (Sec. VI-B): the warehouse with its landmark set, the
//! map variants of Table `tb:rrt_fail_rate` (No Info, PC-det, ..., Quad-trace-0.8), their
//! information thresholds `eps_FIM` (Sec. V-B) and the metric each planner queries.
//!
//! Which landmarks a position may observe follows the original implementation's selection: the
//! landmark's average view direction within a cone (60 deg), a distance range (0.1-30 m) and an
//! unoccluded line of sight. The original used rendered depth maps for occlusion; we cast rays
//! against the scene's boxes ([`fif_scene::LineOfSight`]). The point cloud applies the same
//! selection at every query, the fields at their lattice points during the build (where it is
//! computed once and shared by all field variants).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use fif_core::field::BuildOptions;
use fif_core::threshold::information_threshold;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    DirectMap, DistanceRange, FactorKind, Field, GpVisibility, LandmarkSelector, Lattice, Metric,
    MetricValue, PinholeCamera, Point3, PointCloudMap, Pose, QueryAt, Vector3, ViewCone,
    VisibilityModel,
};
use fif_scene::{LineOfSight, Scene, TextureKind};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// One map variant of the planning experiments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MapVariant {
    /// No information term (geometry only).
    NoInfo,
    /// The exact point cloud, with a metric.
    PointCloud(Metric),
    /// The GP field (`gp_samples` of [`MapBuildSpec`]), information field for `det`, trace
    /// field for `trace`.
    Gp(Metric),
    /// The quadratic field with `v(alpha) = v_alpha`.
    Quad {
        /// `v(alpha)` (0.5 or 0.8 in the paper).
        v_alpha: f64,
        /// The metric.
        metric: Metric,
    },
}

impl MapVariant {
    /// The paper's nine variants, by label.
    pub const PAPER: [&'static str; 9] = [
        "No Info",
        "PC-det",
        "PC-trace",
        "GP-det",
        "GP-trace",
        "Quad-det-0.5",
        "Quad-trace-0.5",
        "Quad-det-0.8",
        "Quad-trace-0.8",
    ];

    /// The label of Table `tb:rrt_fail_rate`: `No Info`, `PC-det`, `GP-trace`, `Quad-det-0.5`.
    pub fn label(&self) -> String {
        match self {
            MapVariant::NoInfo => "No Info".into(),
            MapVariant::PointCloud(m) => format!("PC-{}", m.name()),
            MapVariant::Gp(m) => format!("GP-{}", m.name()),
            MapVariant::Quad { v_alpha, metric } => format!("Quad-{}-{v_alpha}", metric.name()),
        }
    }

    /// A file-name form of the label: `no-info`, `pc-det`, `quad-det-0.5`.
    pub fn slug(&self) -> String {
        self.label().to_lowercase().replace(' ', "-")
    }

    /// Parses a label (see [`MapVariant::label`]); only `det` and `trace` are planning metrics.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = |why: &str| {
            format!(
                "map variant '{s}': {why} (expected one of {})",
                Self::PAPER.join(", ")
            )
        };
        if s == "No Info" {
            return Ok(MapVariant::NoInfo);
        }
        let parts: Vec<&str> = s.splitn(3, '-').collect();
        if parts.len() < 2 {
            return Err(bad("no metric"));
        }
        let metric = match parts[1] {
            "det" => Metric::Det,
            "trace" => Metric::Trace,
            other => return Err(bad(&format!("metric '{other}' is not det or trace"))),
        };
        match (parts[0], parts.get(2)) {
            ("PC", None) => Ok(MapVariant::PointCloud(metric)),
            ("GP", None) => Ok(MapVariant::Gp(metric)),
            ("Quad", Some(v)) => {
                let v_alpha: f64 = v.parse().map_err(|_| bad("v_alpha is not a number"))?;
                if !v_alpha.is_finite() {
                    return Err(bad("v_alpha is not finite"));
                }
                Ok(MapVariant::Quad { v_alpha, metric })
            }
            _ => Err(bad("unknown family or extra part")),
        }
    }

    /// Parses a list of labels.
    pub fn parse_all(labels: &[String]) -> Result<Vec<Self>, String> {
        labels.iter().map(|s| Self::parse(s)).collect()
    }

    /// The metric the planner thresholds (None for No Info).
    pub fn metric(&self) -> Option<Metric> {
        match *self {
            MapVariant::NoInfo => None,
            MapVariant::PointCloud(m) | MapVariant::Gp(m) | MapVariant::Quad { metric: m, .. } => {
                Some(m)
            }
        }
    }
}

/// A named landmark file of a planning config (the COLMAP export of `map_warehouse`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LandmarkSet {
    /// The set's name (`r2-a20`).
    pub name: String,
    /// Its CSV (`x,y,z,view_x,view_y,view_z,...`).
    pub path: PathBuf,
}

/// The scene and a landmark set with the landmarks' average view directions.
#[derive(Debug, Clone)]
pub struct PlanningWorld {
    /// The warehouse (shared by the maps' line-of-sight checks).
    pub scene: Arc<Scene>,
    /// Landmark positions (m).
    pub landmarks: Vec<Point3>,
    /// Unit average view direction per landmark (from the landmark towards the cameras that
    /// observed it).
    pub views: Vec<Vector3>,
    /// The set's name (`r2-a20`, `r1-a30`, `stand-in`).
    pub name: String,
}

impl PlanningWorld {
    /// The warehouse of `scene_seed` with the landmark CSV at `path` (columns `x,y,z,view_x,
    /// view_y,view_z`, as written by the COLMAP mapping). Errors name the file.
    pub fn load(scene_seed: u64, path: &Path, name: &str) -> Result<Self, String> {
        let (landmarks, views) =
            fif_sim::files::read_landmarks_with_views(path).map_err(|e| e.to_string())?;
        Ok(Self {
            scene: Arc::new(Scene::warehouse(scene_seed)),
            landmarks,
            views,
            name: name.into(),
        })
    }

    /// The worlds of named landmark files. A missing file is an error unless
    /// `stand_in = Some((n, seed))`, which puts a loudly announced [`PlanningWorld::stand_in`]
    /// under that name instead; the second list names the sets that are stand-ins.
    pub fn load_sets(
        scene_seed: u64,
        sets: &[LandmarkSet],
        stand_in: Option<(usize, u64)>,
    ) -> Result<(Vec<Self>, Vec<String>), String> {
        let (mut worlds, mut stand_ins) = (Vec::new(), Vec::new());
        for LandmarkSet { name, path } in sets {
            let name = name.as_str();
            if path.exists() {
                worlds.push(Self::load(scene_seed, path, name)?);
            } else if let Some((n, seed)) = stand_in {
                println!(
                    "WARNING: {} not found: using a STAND-IN landmark set ({n} points on textured \
                     surfaces) under the name '{name}' (allow_stand_in = true); these are NOT the \
                     COLMAP landmarks",
                    path.display()
                );
                let mut w = Self::stand_in(scene_seed, n, seed);
                w.name = name.into();
                stand_ins.push(name.to_string());
                worlds.push(w);
            } else {
                return Err(format!(
                    "landmark set '{name}': {} not found (run `just map-warehouse`, or set \
                     allow_stand_in = true for a stand-in set)",
                    path.display()
                ));
            }
        }
        Ok((worlds, stand_ins))
    }

    /// A stand-in landmark set for tests and for runs without a COLMAP map: `n` points on
    /// textured (not plain) surfaces of the warehouse of `scene_seed`, hit by rays cast from
    /// random free positions 1-4 m high at 0.5-15 m, each with the direction back to its ray's
    /// origin as its view direction. Deterministic in `seed`.
    pub fn stand_in(scene_seed: u64, n: usize, seed: u64) -> Self {
        let scene = Scene::warehouse(scene_seed);
        let bounds = scene
            .interior()
            .unwrap_or_else(|| fif_scene::Aabb::new([0.0; 3], [50.0, 30.0, 9.0]));
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let (mut landmarks, mut views) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let mut tries = 0usize;
        while landmarks.len() < n && tries < 200 * n.max(1) {
            tries += 1;
            let o = Vector3::new(
                rng.random_range(bounds.min[0] + 0.5..bounds.max[0] - 0.5),
                rng.random_range(bounds.min[1] + 0.5..bounds.max[1] - 0.5),
                rng.random_range(1.0..4.0),
            );
            if scene.signed_distance(&o) < 0.3 {
                continue;
            }
            let d = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-0.6..0.6),
            );
            if d.norm() < 1e-3 {
                continue;
            }
            let d = d.normalize();
            let Some(hit) = scene.cast_ray(&o, &d, 0.0, 15.0) else {
                continue;
            };
            if hit.t < 0.5 || scene.texture(hit.surface).kind == TextureKind::Plain {
                continue;
            }
            landmarks.push(Point3::from(hit.point));
            views.push(-d);
        }
        Self {
            scene: Arc::new(scene),
            landmarks,
            views,
            name: "stand-in".into(),
        }
    }
}

/// How the maps are built and thresholded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapBuildSpec {
    /// Field region, lower corner (m).
    pub region_min: [f64; 3],
    /// Field region, upper corner (m); extents are whole multiples of `resolution`.
    pub region_max: [f64; 3],
    /// Lattice spacing (m).
    pub resolution: f64,
    /// GP samples `N_s` of the GP variants.
    pub gp_samples: usize,
    /// View cone half-angle about a landmark's average view direction (deg; paper 60).
    pub view_cone_deg: f64,
    /// Admitted camera-landmark distances (m; paper 0.1-30).
    pub distance: (f64, f64),
    /// Landmarks per threshold set `M` (Sec. V-B; RRT* 10, trajectory optimisation 200).
    pub threshold_m: usize,
    /// Their depth range (m; RRT* 1-3, trajectory optimisation 0.3-1.0).
    pub threshold_depth: (f64, f64),
    /// Number of threshold sets averaged (50).
    pub threshold_sets: usize,
    /// Seed of the threshold sets.
    pub seed: u64,
    /// Where built fields are cached (by a hash of everything they depend on); none: no cache.
    pub cache_dir: Option<PathBuf>,
}

impl Default for MapBuildSpec {
    /// The warehouse interior 1 m from the walls, heights 0.5-4.5 m, 1 m voxels (the paper's
    /// planning FIF, Table `tb:plan_sim_spec`), GP-70, RRT*'s threshold (10 landmarks at 1-3 m,
    /// 50 sets).
    fn default() -> Self {
        Self {
            region_min: [1.0, 1.0, 0.5],
            region_max: [49.0, 29.0, 4.5],
            resolution: 1.0,
            gp_samples: 70,
            view_cone_deg: 60.0,
            distance: (0.1, 30.0),
            threshold_m: 10,
            threshold_depth: (1.0, 3.0),
            threshold_sets: 50,
            seed: 7,
            cache_dir: Some(PathBuf::from("out/cache/fields")),
        }
    }
}

/// The original's landmark selection: view cone, distance, line of sight (owned, so that maps
/// need no lifetime).
#[derive(Debug, Clone)]
pub struct WarehouseSelector {
    scene: Arc<Scene>,
    cone: ViewCone,
    range: DistanceRange,
}

impl WarehouseSelector {
    /// The selection for `world` under `spec`.
    pub fn new(world: &PlanningWorld, spec: &MapBuildSpec) -> Self {
        Self {
            scene: world.scene.clone(),
            cone: ViewCone {
                directions: world.views.clone(),
                max_angle: spec.view_cone_deg.to_radians(),
            },
            range: DistanceRange {
                min: spec.distance.0,
                max: spec.distance.1,
            },
        }
    }
}

impl LandmarkSelector for WarehouseSelector {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        self.range.admits(position, index, landmark)
            && self.cone.admits(position, index, landmark)
            && LineOfSight::new(&self.scene).visible(position, landmark)
    }
    fn describe(&self) -> String {
        format!(
            "{} & {} & {}",
            self.range.describe(),
            self.cone.describe(),
            LineOfSight::new(&self.scene).describe()
        )
    }
}

/// [`WarehouseSelector`] evaluated once at every lattice point (a bit per point and landmark),
/// shared by the field builds; other positions fall back to the full check.
#[derive(Debug, Clone)]
pub struct LatticeSelection {
    lattice: Lattice,
    n_landmarks: usize,
    bits: Vec<u64>,
    fallback: WarehouseSelector,
}

impl LatticeSelection {
    /// Evaluates `selector` at every point of `lattice` (in parallel).
    pub fn compute(lattice: &Lattice, landmarks: &[Point3], selector: WarehouseSelector) -> Self {
        use rayon::prelude::*;
        let n = landmarks.len();
        let words = n.div_ceil(64);
        let mut bits = vec![0u64; lattice.len() * words];
        bits.par_chunks_mut(words.max(1))
            .enumerate()
            .for_each(|(k, row)| {
                let p = lattice.point_flat(k);
                for (i, l) in landmarks.iter().enumerate() {
                    if selector.admits(&p, i, l) {
                        row[i / 64] |= 1 << (i % 64);
                    }
                }
            });
        Self {
            lattice: *lattice,
            n_landmarks: n,
            bits,
            fallback: selector,
        }
    }

    /// Mean number of admitted landmarks per lattice point.
    pub fn mean_admitted(&self) -> f64 {
        let total: u64 = self.bits.iter().map(|w| w.count_ones() as u64).sum();
        total as f64 / self.lattice.len().max(1) as f64
    }

    fn lattice_index(&self, p: &Vector3) -> Option<usize> {
        let i = self.lattice.nearest(p).ok()?;
        let q = self.lattice.point(i);
        ((q - p).norm() <= 1e-9).then(|| self.lattice.flat(i))
    }
}

impl LandmarkSelector for LatticeSelection {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        match self.lattice_index(position) {
            Some(k) if index < self.n_landmarks => {
                let words = self.n_landmarks.div_ceil(64);
                self.bits[k * words + index / 64] >> (index % 64) & 1 == 1
            }
            _ => self.fallback.admits(position, index, landmark),
        }
    }
    fn describe(&self) -> String {
        self.fallback.describe()
    }
}

/// The offset of the planners' determinant metric `ln(det + 2 + 5e-13)` (the original
/// implementation's; the log keeps the information potential's scale sane: the raw determinant
/// of a threshold set can be 1e7 times that along a real path).
pub const LOG_DET_OFFSET: f64 = 2.0 + 5e-13;

/// The planners' determinant metric `ln(max(det, 0) + LOG_DET_OFFSET)` and its derivative with
/// respect to `det` (0 where clamped: indefinite quadratic FIMs have `det < 0`).
pub fn planning_log_det(det: f64) -> (f64, f64) {
    if det > 0.0 {
        ((det + LOG_DET_OFFSET).ln(), 1.0 / (det + LOG_DET_OFFSET))
    } else {
        (LOG_DET_OFFSET.ln(), 0.0)
    }
}

enum Inner {
    None,
    PointCloud(Box<PointCloudMap<WarehouseSelector>>),
    Field(Box<Field>),
}

/// A built map variant with its threshold: what a planner queries.
pub struct PlanningMap {
    /// The variant.
    pub variant: MapVariant,
    /// `eps_FIM` of Sec. V-B for this map and metric (0 for No Info).
    pub epsilon: f64,
    /// Bytes of the map's storage (field factors; the point cloud's landmarks and views).
    pub bytes: usize,
    /// Seconds it took to build (0 when loaded from the cache).
    pub build_seconds: f64,
    inner: Inner,
}

impl std::fmt::Debug for PlanningMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanningMap")
            .field("variant", &self.variant)
            .field("epsilon", &self.epsilon)
            .field("bytes", &self.bytes)
            .finish()
    }
}

impl PlanningMap {
    /// The variant's label.
    pub fn label(&self) -> String {
        self.variant.label()
    }

    /// The metric value at the camera pose (`ln(det + 2 + 5e-13)` by [`planning_log_det`], or
    /// the trace; `+inf` for No Info). Fields are queried trilinearly; a pose outside the field
    /// is an error.
    pub fn info(&self, camera: &Pose) -> fif_core::error::Result<f64> {
        let Some(metric) = self.variant.metric() else {
            return Ok(f64::INFINITY);
        };
        let raw = match &self.inner {
            Inner::None => return Ok(f64::INFINITY),
            Inner::PointCloud(pc) => metric.eval(pc.as_ref(), camera)?,
            Inner::Field(f) => metric.eval(&f.at(QueryAt::Trilinear), camera)?,
        };
        Ok(if metric == Metric::Det {
            planning_log_det(raw).0
        } else {
            raw
        })
    }

    /// The metric and its analytic gradient (position; left rotation). For the point cloud the
    /// visible set is held fixed (the gradient of eq. `vis_fim` with constant visibility). No
    /// Info gives value `+inf` and a zero gradient.
    pub fn info_with_gradient(&self, camera: &Pose) -> fif_core::error::Result<MetricValue> {
        let zero = MetricValue {
            value: f64::INFINITY,
            d_position: Vector3::zeros(),
            d_rotation: Vector3::zeros(),
        };
        let Some(metric) = self.variant.metric() else {
            return Ok(zero);
        };
        let raw = match &self.inner {
            Inner::None => return Ok(zero),
            Inner::PointCloud(pc) => metric.eval_with_gradient(pc.as_ref(), camera)?,
            Inner::Field(f) => metric.eval_with_gradient(&f.at(QueryAt::Trilinear), camera)?,
        };
        if metric != Metric::Det {
            return Ok(raw);
        }
        let (value, d) = planning_log_det(raw.value);
        Ok(MetricValue {
            value,
            d_position: raw.d_position * d,
            d_rotation: raw.d_rotation * d,
        })
    }

    /// Whether the camera pose has at least the threshold information (false on any error, e.g.
    /// outside the field). Always true for No Info.
    pub fn admits(&self, camera: &Pose) -> bool {
        match self.info(camera) {
            Ok(v) => v >= self.epsilon,
            Err(_) => false,
        }
    }
}

/// The visibility model of a field variant (None for No Info and the point cloud).
fn variant_model(
    variant: &MapVariant,
    spec: &MapBuildSpec,
) -> Result<Option<VisibilityModel>, String> {
    let camera = PinholeCamera::default();
    match *variant {
        MapVariant::NoInfo | MapVariant::PointCloud(_) => Ok(None),
        MapVariant::Gp(_) => GpVisibility::shipped(spec.gp_samples)
            .map(|g| Some(g.into()))
            .map_err(|e| format!("GP-{}: {e}", spec.gp_samples)),
        MapVariant::Quad { v_alpha, .. } => QuadraticVisibility::new(camera.half_hfov(), v_alpha)
            .map(|q| Some(q.into()))
            .map_err(|e| format!("{}: {e}", variant.label())),
    }
}

fn factor_kind(metric: Metric) -> FactorKind {
    if metric == Metric::Trace {
        FactorKind::Trace
    } else {
        FactorKind::Information
    }
}

/// The cache key of configs and builds (FNV-1a over the parts, 16 hex digits).
pub fn content_hash(parts: &[&[u8]]) -> String {
    fif_colmap::content_key(parts)
}

/// The hash of any serialisable config (its JSON form): for `done.json` resume markers.
pub fn config_hash<T: Serialize>(config: &T) -> String {
    let json = serde_json::to_string(config).unwrap_or_default();
    content_hash(&[json.as_bytes()])
}

fn world_hash(world: &PlanningWorld) -> String {
    let mut bytes = Vec::with_capacity(world.landmarks.len() * 48);
    for (p, v) in world.landmarks.iter().zip(&world.views) {
        for x in [p.x, p.y, p.z, v.x, v.y, v.z] {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
    }
    content_hash(&[&bytes, &(world.scene.boxes().len() as u64).to_le_bytes()])
}

/// `eps_FIM` of `metric` for the map family of `variant` (Sec. V-B): the mean metric at the
/// identity pose over `spec.threshold_sets` sets of `spec.threshold_m` landmarks in the FoV (for
/// `det`, [`planning_log_det`] of the mean determinant, the scale [`PlanningMap::info`] uses).
pub fn threshold_for(variant: &MapVariant, spec: &MapBuildSpec) -> Result<f64, String> {
    let Some(metric) = variant.metric() else {
        return Ok(0.0);
    };
    let camera = PinholeCamera::default();
    let sets = fif_sim::threshold_landmark_sets(
        spec.threshold_m,
        spec.threshold_depth.0,
        spec.threshold_depth.1,
        camera.half_hfov(),
        spec.threshold_sets,
        spec.seed,
    );
    let label = variant.label();
    let est = match variant_model(variant, spec)? {
        None => information_threshold(&sets, metric, |s| {
            PointCloudMap::new(s.to_vec(), camera, fif_core::AllLandmarks, 1.0)
        }),
        Some(model) => information_threshold(&sets, metric, |s| {
            DirectMap::new(
                model.clone(),
                factor_kind(metric),
                s.to_vec(),
                fif_core::AllLandmarks,
                1.0,
            )
        }),
    };
    let mean = est
        .map(|e| e.epsilon)
        .map_err(|e| format!("{label}: threshold: {e}"))?;
    Ok(if metric == Metric::Det {
        planning_log_det(mean).0
    } else {
        mean
    })
}

/// Builds every variant for `world` (fields over the spec's lattice, with the lattice selection
/// computed once), with their thresholds. `progress` gets one line per step.
pub fn build_planning_maps(
    world: &PlanningWorld,
    variants: &[MapVariant],
    spec: &MapBuildSpec,
    progress: &dyn Fn(&str),
) -> Result<Vec<PlanningMap>, String> {
    if world.landmarks.is_empty() {
        return Err(format!("landmark set '{}': no landmarks", world.name));
    }
    if world.views.len() != world.landmarks.len() {
        return Err(format!(
            "landmark set '{}': {} view directions for {} landmarks",
            world.name,
            world.views.len(),
            world.landmarks.len()
        ));
    }
    let lattice = Lattice::new(spec.region_min, spec.region_max, spec.resolution)
        .map_err(|e| format!("planning field region: {e}"))?;
    let selector = WarehouseSelector::new(world, spec);
    let mut selection: Option<LatticeSelection> = None;
    let whash = world_hash(world);
    let spec_json = serde_json::to_string(&(
        spec.region_min,
        spec.region_max,
        spec.resolution,
        spec.gp_samples,
        spec.view_cone_deg,
        spec.distance,
    ))
    .map_err(|e| e.to_string())?;
    let mut maps = Vec::with_capacity(variants.len());
    for variant in variants {
        let label = variant.label();
        let epsilon = threshold_for(variant, spec)?;
        let started = std::time::Instant::now();
        let (inner, bytes) = match (variant, variant_model(variant, spec)?) {
            (MapVariant::NoInfo, _) => (Inner::None, 0),
            (MapVariant::PointCloud(_), _) => {
                let pc = PointCloudMap::new(
                    world.landmarks.clone(),
                    PinholeCamera::default(),
                    selector.clone(),
                    1.0,
                )
                .map_err(|e| format!("{label}: {e}"))?;
                (
                    Inner::PointCloud(Box::new(pc)),
                    world.landmarks.len() * 2 * 3 * 8,
                )
            }
            (_, None) => unreachable!("field variants have a model"),
            (_, Some(model)) => {
                let kind = factor_kind(variant.metric().unwrap_or(Metric::Det));
                let key = content_hash(&[
                    whash.as_bytes(),
                    spec_json.as_bytes(),
                    model_key(variant, spec).as_bytes(),
                    format!("{kind:?}").as_bytes(),
                ]);
                let cached = spec
                    .cache_dir
                    .as_ref()
                    .map(|d| d.join(format!("{}-{key}.fif", world.name)));
                let field = match cached.as_ref().filter(|p| p.exists()) {
                    Some(p) => {
                        progress(&format!("{label}: field from cache {}", p.display()));
                        Field::load(p).map_err(|e| format!("{label}: {e}"))?
                    }
                    None => {
                        if selection.is_none() {
                            progress(&format!(
                                "selection at {} lattice points x {} landmarks",
                                lattice.len(),
                                world.landmarks.len()
                            ));
                            let s = LatticeSelection::compute(
                                &lattice,
                                &world.landmarks,
                                selector.clone(),
                            );
                            progress(&format!(
                                "selection done: {:.0} landmarks admitted per point on average",
                                s.mean_admitted()
                            ));
                            selection = Some(s);
                        }
                        let sel = selection.as_ref().expect("computed above");
                        progress(&format!("{label}: building over {} points", lattice.len()));
                        let field = Field::build(
                            model,
                            kind,
                            lattice,
                            &world.landmarks,
                            sel,
                            BuildOptions::default(),
                        )
                        .map_err(|e| format!("{label}: {e}"))?;
                        if let Some(p) = &cached {
                            if let Some(dir) = p.parent() {
                                std::fs::create_dir_all(dir)
                                    .map_err(|e| format!("{}: {e}", dir.display()))?;
                            }
                            field.save(p).map_err(|e| format!("{label}: {e}"))?;
                        }
                        field
                    }
                };
                let bytes = field.factor_bytes();
                (Inner::Field(Box::new(field)), bytes)
            }
        };
        maps.push(PlanningMap {
            variant: *variant,
            epsilon,
            bytes,
            build_seconds: started.elapsed().as_secs_f64(),
            inner,
        });
        progress(&format!("{label}: epsilon = {epsilon:.6e}"));
    }
    Ok(maps)
}

fn model_key(variant: &MapVariant, spec: &MapBuildSpec) -> String {
    match variant {
        MapVariant::Gp(_) => format!("gp:{}", spec.gp_samples),
        MapVariant::Quad { v_alpha, .. } => format!("quad:{v_alpha}"),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_round_trip() {
        for l in MapVariant::PAPER {
            let v = MapVariant::parse(l).unwrap();
            assert_eq!(v.label(), l);
        }
        assert!(MapVariant::parse("PC-mineig").is_err());
        assert!(MapVariant::parse("Quad-det-x").is_err());
        assert_eq!(
            MapVariant::parse("Quad-trace-0.8").unwrap().slug(),
            "quad-trace-0.8"
        );
    }

    #[test]
    fn the_log_det_metric_and_its_derivative() {
        let (v, d) = planning_log_det(3.0);
        assert!((v - (5.0f64 + 5e-13).ln()).abs() < 1e-15);
        let h = 1e-6;
        let fd = (planning_log_det(3.0 + h).0 - planning_log_det(3.0 - h).0) / (2.0 * h);
        assert!((fd - d).abs() < 1e-9);
        assert_eq!(planning_log_det(-1.0), (LOG_DET_OFFSET.ln(), 0.0));
        // Monotone: thresholding the log is thresholding the determinant.
        assert!(planning_log_det(1e6).0 > planning_log_det(1e5).0);
    }

    #[test]
    fn fields_agree_with_the_point_cloud_selection_at_lattice_points() {
        // At a lattice point the lattice selection must admit exactly what the full check does.
        let world = PlanningWorld::stand_in(3, 300, 1);
        assert_eq!(world.landmarks.len(), 300);
        let spec = MapBuildSpec {
            region_min: [10.0, 18.0, 1.0],
            region_max: [14.0, 22.0, 3.0],
            resolution: 1.0,
            ..Default::default()
        };
        let lattice = Lattice::new(spec.region_min, spec.region_max, spec.resolution).unwrap();
        let full = WarehouseSelector::new(&world, &spec);
        let sel = LatticeSelection::compute(&lattice, &world.landmarks, full.clone());
        let mut admitted = 0;
        for k in 0..lattice.len() {
            let p = lattice.point_flat(k);
            for (i, l) in world.landmarks.iter().enumerate() {
                let a = full.admits(&p, i, l);
                assert_eq!(sel.admits(&p, i, l), a);
                admitted += a as usize;
            }
        }
        assert!(
            admitted > 0,
            "the stand-in set must be visible from the open area"
        );
    }
}
