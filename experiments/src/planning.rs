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

use std::sync::{Arc, OnceLock};

use fif_colmap::Matchability;

use fif_core::field::BuildOptions;
use fif_core::threshold::information_threshold;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    DirectMap, DistanceRange, FactorKind, Field, GpVisibility, LandmarkSelector, Lattice, Metric,
    PinholeCamera, Point3, PointCloudMap, Pose, Vector3, ViewCone, VisibilityModel,
};
use fif_plan::objective::{InformationObjective, ObjectiveMap};
use fif_scene::{Condition, LineOfSight, Scene};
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
    /// The GP field built with the matchability learned from the SfM tracks
    /// ([`fif_colmap::matchability`]) as its landmark selection, in place of the view cone about
    /// the average direction (ours, beyond the paper; issue 28).
    GpTracks(Metric),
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
            MapVariant::GpTracks(m) => format!("GP-{}-tracks", m.name()),
            MapVariant::Quad { v_alpha, metric } => format!("Quad-{}-{v_alpha}", metric.name()),
        }
    }

    /// A file-name form of the label: `no-info`, `pc-det`, `quad-det-0.5`.
    pub fn slug(&self) -> String {
        self.label().to_lowercase().replace(' ', "-")
    }

    /// The variant of a [`MapVariant::slug`] (`no-info`, `pc-det`, `quad-trace-0.5`).
    pub fn from_slug(slug: &str) -> Result<Self, String> {
        if slug == "no-info" {
            return Ok(MapVariant::NoInfo);
        }
        let label = match slug.split_once('-') {
            Some(("pc", rest)) => format!("PC-{rest}"),
            Some(("gp", rest)) => format!("GP-{rest}"),
            Some(("quad", rest)) => format!("Quad-{rest}"),
            _ => return Err(format!("'{slug}' is not a map variant's folder name")),
        };
        let v = Self::parse(&label)?;
        if v.slug() == slug {
            Ok(v)
        } else {
            Err(format!("'{slug}' is not a map variant's folder name"))
        }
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
            ("GP", Some(&"tracks")) => Ok(MapVariant::GpTracks(metric)),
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
            MapVariant::PointCloud(m)
            | MapVariant::Gp(m)
            | MapVariant::GpTracks(m)
            | MapVariant::Quad { metric: m, .. } => Some(m),
        }
    }

    /// Whether its field selects landmarks by the tracks' matchability.
    pub fn uses_tracks(&self) -> bool {
        matches!(self, MapVariant::GpTracks(_))
    }
}

/// The scene condition of a planning config by name (`dense`, `paper-like`).
pub fn condition(name: &str) -> Result<Condition, String> {
    Condition::parse(name).ok_or_else(|| {
        format!(
            "condition '{name}': expected one of {}",
            Condition::ALL.map(Condition::name).join(", ")
        )
    })
}

/// The scene and a landmark set with the landmarks' average view directions.
#[derive(Debug, Clone)]
pub struct PlanningWorld {
    /// The warehouse (shared by the maps' line-of-sight checks).
    pub scene: Arc<Scene>,
    /// Its condition.
    pub condition: Condition,
    /// Landmark positions (m).
    pub landmarks: Vec<Point3>,
    /// Unit average view direction per landmark (from the landmark towards the cameras that
    /// observed it).
    pub views: Vec<Vector3>,
    /// The set's name (`r2-a20`, `r1-a30`, `stand-in`).
    pub name: String,
    /// Whether the landmarks are a [`PlanningWorld::stand_in`] set, not COLMAP's.
    pub stand_in: bool,
    /// The SfM tracks of the landmarks with the mapping views, when exported
    /// ([`PlanningWorld::with_tracks`]).
    pub tracks: Option<Arc<WorldTracks>>,
}

/// The SfM tracks of a world's landmarks and the matchability learned from them on first use.
#[derive(Debug)]
pub struct WorldTracks {
    /// Per landmark, the mapping views that matched it.
    pub tracks: Vec<Vec<u32>>,
    /// The mapping views' `T_wc` poses.
    pub views: Vec<Pose>,
    learned: OnceLock<Result<Arc<Matchability>, String>>,
}

impl PlanningWorld {
    /// The world with the tracks of `tracks` (`landmark,image` rows) over the mapping views of
    /// `views` (a pose CSV). Errors name the file and what does not fit.
    pub fn with_tracks(mut self, tracks: &Path, views: &Path) -> Result<Self, String> {
        let t =
            fif_colmap::read_tracks_csv(tracks, self.landmarks.len()).map_err(|e| e.to_string())?;
        let v = fif_sim::read_poses(views).map_err(|e| e.to_string())?;
        if let Some((l, i)) = t
            .iter()
            .enumerate()
            .find_map(|(l, tr)| tr.iter().find(|&&i| i as usize >= v.len()).map(|i| (l, i)))
        {
            return Err(format!(
                "{}: landmark {l} is matched in view {i}, beyond the {} views of {}",
                tracks.display(),
                v.len(),
                views.display()
            ));
        }
        self.tracks = Some(Arc::new(WorldTracks {
            tracks: t,
            views: v,
            learned: OnceLock::new(),
        }));
        Ok(self)
    }

    /// The matchability of the world's landmarks, learned once from the tracks on the mapping
    /// views (the default camera, line of sight in the scene, [`fif_colmap::FitGrid::default`]).
    pub fn matchability(&self) -> Result<Arc<Matchability>, String> {
        let t = self.tracks.as_ref().ok_or_else(|| {
            format!(
                "landmark set '{}' ({}): no tracks (run `just map-warehouse`, which exports them)",
                self.name,
                self.condition.name()
            )
        })?;
        t.learned
            .get_or_init(|| {
                let los = LineOfSight::new(&self.scene);
                fif_colmap::learn(
                    &self.landmarks,
                    &t.tracks,
                    &t.views,
                    &PinholeCamera::default(),
                    |c, l| los.visible(c, l),
                    &fif_colmap::FitGrid::default(),
                )
                .map(Arc::new)
                .map_err(|e| format!("landmark set '{}': matchability: {e}", self.name))
            })
            .clone()
    }
}

impl PlanningWorld {
    /// The warehouse of `scene_seed` in `condition` with the landmark CSV at `path` (columns
    /// `x,y,z,view_x,view_y,view_z`, as written by the COLMAP mapping). Errors name the file.
    pub fn load(
        condition: Condition,
        scene_seed: u64,
        path: &Path,
        name: &str,
    ) -> Result<Self, String> {
        let (landmarks, views) =
            fif_sim::files::read_landmarks_with_views(path).map_err(|e| e.to_string())?;
        Ok(Self {
            scene: Arc::new(Scene::warehouse_with(scene_seed, condition)),
            condition,
            landmarks,
            views,
            name: name.into(),
            stand_in: false,
            tracks: None,
        })
    }

    /// The world of the landmark file `path`. A missing file is an error unless
    /// `stand_in = Some((n, seed))`, which gives a loudly announced [`PlanningWorld::stand_in`]
    /// under that name instead.
    pub fn load_or_stand_in(
        condition: Condition,
        scene_seed: u64,
        path: &Path,
        name: &str,
        stand_in: Option<(usize, u64)>,
    ) -> Result<Self, String> {
        if path.exists() {
            return Self::load(condition, scene_seed, path, name);
        }
        let Some((n, seed)) = stand_in else {
            return Err(format!(
                "landmark set '{name}' ({}): {} not found (run `just map-warehouse`, or set \
                 allow_stand_in = true for a stand-in set)",
                condition.name(),
                path.display()
            ));
        };
        println!(
            "WARNING: {} not found: using a STAND-IN landmark set ({n} points on feature-rich \
             surfaces) under the name '{name}' (allow_stand_in = true); these are NOT the COLMAP \
             landmarks",
            path.display()
        );
        let mut w = Self::stand_in(condition, scene_seed, n, seed);
        w.name = name.into();
        Ok(w)
    }

    /// A stand-in landmark set for tests and for runs without a COLMAP map: `n` points on
    /// surfaces that are not feature-poor by construction ([`fif_scene::Texture::is_feature_poor`])
    /// of the warehouse of `scene_seed` in `condition`, hit by rays cast from random free
    /// positions 1-4 m high at 0.5-15 m, each with the direction back to its ray's origin as its
    /// view direction. Deterministic in `seed`.
    pub fn stand_in(condition: Condition, scene_seed: u64, n: usize, seed: u64) -> Self {
        let scene = Scene::warehouse_with(scene_seed, condition);
        let bounds = scene
            .interior()
            .unwrap_or_else(|| fif_scene::Aabb::new([0.0; 3], fif_scene::WAREHOUSE_INTERIOR));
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
            if hit.t < 0.5 || scene.texture(hit.surface).is_feature_poor() {
                continue;
            }
            landmarks.push(Point3::from(hit.point));
            views.push(-d);
        }
        Self {
            scene: Arc::new(scene),
            condition,
            landmarks,
            views,
            name: "stand-in".into(),
            stand_in: true,
            tracks: None,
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
    /// Not a parameter (a config cannot set it): the planners' worlds put it in their output
    /// root's cache (`Layout::cache`).
    #[serde(skip)]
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
            cache_dir: None,
        }
    }
}

/// The original's landmark selection: view cone, distance, line of sight (owned, so that maps
/// need no lifetime).
#[derive(Debug, Clone)]
pub struct WarehouseSelector {
    scene: Arc<Scene>,
    cone: Cone,
    range: DistanceRange,
}

/// The direction test of a [`WarehouseSelector`].
#[derive(Debug, Clone)]
enum Cone {
    /// The paper's: within the view cone about the landmark's average view direction.
    Average(ViewCone),
    /// Within the learned width of a direction from which the landmark was matched.
    Tracks(Arc<Matchability>),
}

impl WarehouseSelector {
    /// The selection for `world` under `spec`.
    pub fn new(world: &PlanningWorld, spec: &MapBuildSpec) -> Self {
        Self {
            scene: world.scene.clone(),
            cone: Cone::Average(ViewCone {
                directions: world.views.clone(),
                max_angle: spec.view_cone_deg.to_radians(),
            }),
            range: DistanceRange {
                min: spec.distance.0,
                max: spec.distance.1,
            },
        }
    }

    /// The same distance range and line of sight with the world's learned matchability in
    /// place of the view cone ([`PlanningWorld::matchability`]).
    pub fn with_tracks(world: &PlanningWorld, spec: &MapBuildSpec) -> Result<Self, String> {
        Ok(Self {
            cone: Cone::Tracks(world.matchability()?),
            ..Self::new(world, spec)
        })
    }

    /// The selection `variant`'s field and point cloud use.
    pub fn for_variant(
        world: &PlanningWorld,
        spec: &MapBuildSpec,
        variant: &MapVariant,
    ) -> Result<Self, String> {
        if variant.uses_tracks() {
            Self::with_tracks(world, spec)
        } else {
            Ok(Self::new(world, spec))
        }
    }

    /// The learned matchability's content key (empty for the view cone).
    fn tracks_key(&self) -> String {
        match &self.cone {
            Cone::Average(_) => String::new(),
            Cone::Tracks(m) => m.cones.key(),
        }
    }
}

impl LandmarkSelector for WarehouseSelector {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        self.range.admits(position, index, landmark)
            && match &self.cone {
                Cone::Average(c) => c.admits(position, index, landmark),
                Cone::Tracks(m) => m.admits(position, index, landmark),
            }
            && LineOfSight::new(&self.scene).visible(position, landmark)
    }
    fn describe(&self) -> String {
        let cone = match &self.cone {
            Cone::Average(c) => c.describe(),
            Cone::Tracks(m) => m.describe(),
        };
        format!(
            "{} & {} & {}",
            self.range.describe(),
            cone,
            LineOfSight::new(&self.scene).describe()
        )
    }
}

/// [`WarehouseSelector`] evaluated once at every lattice point (a bit per point and landmark),
/// shared by the field builds; other positions fall back to the full check.
pub type LatticeSelection = fif_core::lattice_selection::LatticeSelection<WarehouseSelector>;

pub use fif_plan::objective::{LOG_DET_OFFSET, planning_log_det};

/// The information objective of a planning map: the point cloud carries the warehouse selector.
pub type Objective = InformationObjective<PointCloudMap<WarehouseSelector>>;

/// A built map variant with its objective (the threshold included): what a planner queries.
pub struct PlanningMap {
    /// The variant.
    pub variant: MapVariant,
    /// Bytes of the map's storage (field factors; the point cloud's landmarks and views).
    pub bytes: usize,
    /// Seconds it took to build (0 when loaded from the cache).
    pub build_seconds: f64,
    /// The map, metric and `eps_FIM` of Sec. V-B (0 for No Info).
    pub objective: Objective,
}

impl std::fmt::Debug for PlanningMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanningMap")
            .field("variant", &self.variant)
            .field("epsilon", &self.objective.epsilon)
            .field("bytes", &self.bytes)
            .finish()
    }
}

impl PlanningMap {
    /// The variant's label.
    pub fn label(&self) -> String {
        self.variant.label()
    }
}

/// The visibility model of a field variant (None for No Info and the point cloud).
pub fn variant_model(
    variant: &MapVariant,
    spec: &MapBuildSpec,
) -> Result<Option<VisibilityModel>, String> {
    let camera = PinholeCamera::default();
    match *variant {
        MapVariant::NoInfo | MapVariant::PointCloud(_) => Ok(None),
        MapVariant::Gp(_) | MapVariant::GpTracks(_) => GpVisibility::shipped(spec.gp_samples)
            .map(|g| Some(g.into()))
            .map_err(|e| format!("GP-{}: {e}", spec.gp_samples)),
        MapVariant::Quad { v_alpha, .. } => QuadraticVisibility::new(camera.half_hfov(), v_alpha)
            .map(|q| Some(q.into()))
            .map_err(|e| format!("{}: {e}", variant.label())),
    }
}

/// The factor a field thresholded on `metric` stores: the trace factor for the trace.
pub fn factor_kind(metric: Metric) -> FactorKind {
    if metric == Metric::Trace {
        FactorKind::Trace
    } else {
        FactorKind::Information
    }
}

/// The cache key of configs and builds (FNV-1a over the parts, 16 hex digits).
pub fn content_hash(parts: &[&[u8]]) -> String {
    fif_core::hash::content_key(parts)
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
    content_hash(&[
        &bytes,
        &(world.scene.boxes().len() as u64).to_le_bytes(),
        world.condition.name().as_bytes(),
    ])
}

/// `eps_FIM` of `metric` for the map family of `variant` (Sec. V-B): the mean metric at the
/// identity pose over `spec.threshold_sets` sets of `spec.threshold_m` landmarks in the FoV (for
/// `det`, [`planning_log_det`] of the mean determinant, the scale of [`fif_plan::InformationObjective::value`]).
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
    Ok(fif_plan::objective::planning_scale(metric, mean))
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
    let mut fields = FieldSource::new(world, spec)?;
    let mut maps = Vec::with_capacity(variants.len());
    for variant in variants {
        let label = variant.label();
        let epsilon = threshold_for(variant, spec)?;
        let started = std::time::Instant::now();
        let (inner, bytes) = match (variant, variant_model(variant, spec)?) {
            (MapVariant::NoInfo, _) => (ObjectiveMap::None, 0),
            (MapVariant::PointCloud(_), _) => {
                let pc = PointCloudMap::new(
                    world.landmarks.clone(),
                    PinholeCamera::default(),
                    fields.selector.clone(),
                    1.0,
                )
                .map_err(|e| format!("{label}: {e}"))?;
                (
                    ObjectiveMap::PointCloud(Box::new(pc)),
                    world.landmarks.len() * 2 * 3 * 8,
                )
            }
            (_, None) => unreachable!("field variants have a model"),
            (_, Some(model)) => {
                let field = fields.field(variant, model, progress)?;
                let bytes = field.factor_bytes();
                (ObjectiveMap::Field(Box::new(field)), bytes)
            }
        };
        maps.push(PlanningMap {
            variant: *variant,
            bytes,
            build_seconds: started.elapsed().as_secs_f64(),
            objective: InformationObjective::new(inner, variant.metric(), epsilon),
        });
        progress(&format!("{label}: epsilon = {epsilon:.6e}"));
    }
    Ok(maps)
}

/// The fields of one world: loaded from the cache by a key of everything they depend on, or
/// built over the lattice with the selection computed once (on the first build) and shared.
struct FieldSource<'a> {
    world: &'a PlanningWorld,
    spec: &'a MapBuildSpec,
    lattice: Lattice,
    selector: WarehouseSelector,
    selection: Option<LatticeSelection>,
    /// The tracks' selection and its lattice bits, made for the first tracks variant.
    tracks: Option<(WarehouseSelector, Option<LatticeSelection>)>,
    world_hash: String,
    spec_json: String,
}

impl<'a> FieldSource<'a> {
    fn new(world: &'a PlanningWorld, spec: &'a MapBuildSpec) -> Result<Self, String> {
        let lattice = Lattice::new(spec.region_min, spec.region_max, spec.resolution)
            .map_err(|e| format!("planning field region: {e}"))?;
        let spec_json = serde_json::to_string(&(
            spec.region_min,
            spec.region_max,
            spec.resolution,
            spec.gp_samples,
            spec.view_cone_deg,
            spec.distance,
        ))
        .map_err(|e| e.to_string())?;
        Ok(Self {
            world,
            spec,
            lattice,
            selector: WarehouseSelector::new(world, spec),
            selection: None,
            tracks: None,
            world_hash: world_hash(world),
            spec_json,
        })
    }

    /// The cache file of `variant`'s field (the file format version is part of the key: a cache
    /// written by an older build is rebuilt, not refused).
    fn cache_path(&self, variant: &MapVariant, kind: FactorKind) -> Option<PathBuf> {
        let tracks = match (&self.tracks, variant.uses_tracks()) {
            (Some((sel, _)), true) => sel.tracks_key(),
            _ => String::new(),
        };
        let key = content_hash(&[
            self.world_hash.as_bytes(),
            self.spec_json.as_bytes(),
            model_key(variant, self.spec).as_bytes(),
            tracks.as_bytes(),
            format!("{kind:?}").as_bytes(),
            &fif_core::io::FIELD_FILE_VERSION.to_le_bytes(),
        ]);
        self.spec
            .cache_dir
            .as_ref()
            .map(|d| d.join(format!("{}-{key}.fif", self.world.name)))
    }

    fn field(
        &mut self,
        variant: &MapVariant,
        model: VisibilityModel,
        progress: &dyn Fn(&str),
    ) -> Result<Field, String> {
        let label = variant.label();
        let kind = factor_kind(variant.metric().unwrap_or(Metric::Det));
        if variant.uses_tracks() && self.tracks.is_none() {
            let sel = WarehouseSelector::with_tracks(self.world, self.spec)?;
            if let Ok(m) = self.world.matchability() {
                progress(&format!(
                    "matchability learned from the tracks: width {} deg, distance factor {}, \
                     J {:.3} (TPR {:.3}, FPR {:.3}; {} matched / {} unmatched pairs)",
                    m.fit.width_deg,
                    m.fit.scale,
                    m.fit.youden_j,
                    m.fit.tpr,
                    m.fit.fpr,
                    m.fit.positives,
                    m.fit.negatives
                ));
            }
            self.tracks = Some((sel, None));
        }
        let cached = self.cache_path(variant, kind);
        if let Some(p) = cached.as_ref().filter(|p| p.exists()) {
            progress(&format!("{label}: field from cache {}", p.display()));
            return Field::load(p).map_err(|e| format!("{label}: {e}"));
        }
        let (lattice, landmarks) = (&self.lattice, &self.world.landmarks);
        let (selector, selection) = match (variant.uses_tracks(), &mut self.tracks) {
            (true, Some((sel, bits))) => (&*sel, bits),
            _ => (&self.selector, &mut self.selection),
        };
        let sel = selection.get_or_insert_with(|| {
            progress(&format!(
                "selection at {} lattice points x {} landmarks",
                lattice.len(),
                landmarks.len()
            ));
            let s = LatticeSelection::compute(lattice, landmarks, selector.clone());
            progress(&format!(
                "selection done: {:.0} landmarks admitted per point on average",
                s.mean_admitted()
            ));
            s
        });
        progress(&format!("{label}: building over {} points", lattice.len()));
        let field = Field::build(
            model,
            kind,
            *lattice,
            landmarks,
            sel,
            BuildOptions::default(),
        )
        .map_err(|e| format!("{label}: {e}"))?;
        if let Some(p) = &cached {
            if let Some(dir) = p.parent() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            field.save(p).map_err(|e| format!("{label}: {e}"))?;
        }
        Ok(field)
    }
}

fn model_key(variant: &MapVariant, spec: &MapBuildSpec) -> String {
    match variant {
        MapVariant::Gp(_) => format!("gp:{}", spec.gp_samples),
        MapVariant::GpTracks(_) => format!("gp:{}:tracks", spec.gp_samples),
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
        let t = MapVariant::parse("GP-det-tracks").unwrap();
        assert_eq!(t, MapVariant::GpTracks(Metric::Det));
        assert_eq!(
            (t.label(), t.slug()),
            ("GP-det-tracks".into(), "gp-det-tracks".into())
        );
        assert_eq!(MapVariant::from_slug("gp-det-tracks"), Ok(t));
        assert!(t.uses_tracks() && !MapVariant::Gp(Metric::Det).uses_tracks());
        assert!(MapVariant::parse("PC-det-tracks").is_err());
        assert!(MapVariant::parse("PC-mineig").is_err());
        assert!(MapVariant::parse("Quad-det-x").is_err());
        assert_eq!(
            MapVariant::parse("Quad-trace-0.8").unwrap().slug(),
            "quad-trace-0.8"
        );
    }

    #[test]
    fn a_world_reads_its_tracks_and_refuses_a_view_it_does_not_have() {
        let dir = std::env::temp_dir().join(format!("fif-world-tracks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let world = PlanningWorld::stand_in(Condition::Dense, 3, 20, 1);
        let views = dir.join("mapping-views.csv");
        let poses: Vec<Pose> = (0..4)
            .map(|i| Pose::from_translation(Vector3::new(10.0 + i as f64, 20.0, 2.0)))
            .collect();
        fif_sim::write_poses(&views, &poses).unwrap();
        let tracks = dir.join("set-tracks.csv");
        std::fs::write(&tracks, "landmark,image\n0,1\n0,3\n5,2\n").unwrap();
        let w = world.clone().with_tracks(&tracks, &views).expect("reads");
        let t = w.tracks.as_ref().expect("has tracks");
        assert_eq!(
            (t.tracks[0].clone(), t.tracks[5].clone()),
            (vec![1, 3], vec![2])
        );
        assert_eq!(t.views.len(), 4);
        std::fs::write(&tracks, "landmark,image\n0,4\n").unwrap();
        let e = world.clone().with_tracks(&tracks, &views).unwrap_err();
        assert!(e.contains("view 4") && e.contains("set-tracks.csv"), "{e}");
        // No tracks: the tracks selection names the set and what to run.
        let spec = MapBuildSpec::default();
        let e = WarehouseSelector::with_tracks(&world, &spec).unwrap_err();
        assert!(
            e.contains("no tracks") && e.contains("map-warehouse"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn fields_agree_with_the_point_cloud_selection_at_lattice_points() {
        // At a lattice point the lattice selection must admit exactly what the full check does.
        let world = PlanningWorld::stand_in(Condition::Dense, 3, 300, 1);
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
