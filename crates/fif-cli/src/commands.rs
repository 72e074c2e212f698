//! The subcommands other than `eval`.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, Subcommand};
use fif_core::field::BuildOptions;
use fif_core::io::{AnyField, FieldHeader};
use fif_core::map::SampledAt;
use fif_core::threshold::information_threshold;
use fif_core::{
    AllLandmarks, DirectMap, DistanceRange, FactorKind, Field, GpParams, InformationMap,
    LandmarkSelector, Lattice, Metric, ModelSpec, PointCloudMap, QueryAt, VisibilityApprox,
};

use crate::util::{CliResult, load_camera, load_gp_params, parse_vec3, progress, shown};

/// Distance-range options shared by `build` and `eval`.
#[derive(Args, Clone, Debug)]
pub struct RangeArgs {
    /// Admit only landmarks at least this far from the camera position (m).
    #[arg(long)]
    pub range_min: Option<f64>,
    /// Admit only landmarks at most this far from the camera position (m).
    #[arg(long)]
    pub range_max: Option<f64>,
}

impl RangeArgs {
    /// The position-only predicate these options ask for.
    pub fn selector(&self) -> CliResult<Box<dyn LandmarkSelector>> {
        match (self.range_min, self.range_max) {
            (None, None) => Ok(Box::new(AllLandmarks)),
            (lo, hi) => {
                let (min, max) = (lo.unwrap_or(0.0), hi.unwrap_or(f64::INFINITY));
                if !(min >= 0.0 && max >= min) {
                    return Err(format!(
                        "--range-min {min} / --range-max {max}: need 0 <= min <= max"
                    ));
                }
                Ok(Box::new(DistanceRange { min, max }))
            }
        }
    }
}

/// The camera and GP parameter files shared by the subcommands that build models.
#[derive(Args, Clone, Debug)]
pub struct ModelFiles {
    /// Camera JSON `{"fx","fy","cx","cy","width","height"}` (default: 320,320,320,240,640x480).
    #[arg(long)]
    pub camera: Option<PathBuf>,
    /// GP hyperparameter JSON (default: the shipped file for N_s).
    #[arg(long)]
    pub gp_params: Option<PathBuf>,
}

/// The lattice box options.
#[derive(Args, Clone, Debug)]
pub struct BoxArgs {
    /// Box minimum `x,y,z` (m).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub min: Option<[f64; 3]>,
    /// Box maximum `x,y,z` (m).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub max: Option<[f64; 3]>,
    /// Lattice spacing (m).
    #[arg(long)]
    pub res: Option<f64>,
}

impl BoxArgs {
    /// The lattice, when all three options are given.
    pub fn lattice(&self) -> CliResult<Option<Lattice>> {
        match (self.min, self.max, self.res) {
            (None, None, None) => Ok(None),
            (Some(a), Some(b), Some(r)) => Lattice::new(a, b, r)
                .map(Some)
                .map_err(|e| format!("--min/--max/--res: {e}")),
            _ => Err("--min, --max and --res go together".into()),
        }
    }
}

/// `fif build`.
#[derive(Args, Debug)]
pub struct BuildArgs {
    /// Landmark CSV (header `x,y,z`).
    #[arg(long)]
    pub landmarks: PathBuf,
    /// Map model: quad:<v_alpha>, gp:<N_s>, poly:<order>, quad-trace:<v_alpha>, gp-trace:<N_s>, poly-trace:<order>.
    #[arg(long)]
    pub model: String,
    #[command(flatten)]
    pub lattice: BoxArgs,
    /// Output field file.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub files: ModelFiles,
    /// Bearing noise sigma.
    #[arg(long, default_value_t = 1.0)]
    pub sigma: f64,
    /// Store factors in f32 (half the memory).
    #[arg(long)]
    pub f32: bool,
    #[command(flatten)]
    pub range: RangeArgs,
}

/// Builds a field of either precision with a progress bar.
pub fn build_field(
    spec: &ModelSpec,
    files: &ModelFiles,
    lattice: Lattice,
    landmarks: &[fif_core::Point3],
    selector: &dyn LandmarkSelector,
    sigma: f64,
    f32: bool,
) -> CliResult<AnyField> {
    let camera = load_camera(files.camera.as_deref())?;
    let gp = load_gp_params(files.gp_params.as_deref())?;
    let model = spec
        .visibility(&camera, gp.as_ref())
        .map_err(|e| format!("--model {spec}: {e}"))?
        .ok_or_else(|| {
            "--model pc has no field: the point cloud is queried directly (fif eval --model pc)"
                .to_string()
        })?;
    let kind = spec.kind().expect("a field model has a kind");
    let pb = progress(lattice.len() as u64, "building");
    let cb = |done: usize, _total: usize| pb.set_position(done as u64);
    let opts = || BuildOptions {
        sigma: Some(sigma),
        progress: Some(&cb),
    };
    let field = if f32 {
        AnyField::F32(
            Field::build(model, kind, lattice, landmarks, selector, opts())
                .map_err(|e| e.to_string())?,
        )
    } else {
        AnyField::F64(
            Field::build(model, kind, lattice, landmarks, selector, opts())
                .map_err(|e| e.to_string())?,
        )
    };
    pb.finish_and_clear();
    Ok(field)
}

pub fn build(a: BuildArgs) -> CliResult<()> {
    let spec: ModelSpec = a.model.parse().map_err(|e| format!("--model: {e}"))?;
    let lattice = a
        .lattice
        .lattice()?
        .ok_or("fif build needs --min, --max and --res")?;
    let landmarks = fif_sim::read_landmarks(&a.landmarks).map_err(|e| e.to_string())?;
    let selector = a.range.selector()?;
    let t0 = Instant::now();
    let field = build_field(
        &spec, &a.files, lattice, &landmarks, &*selector, a.sigma, a.f32,
    )?;
    let secs = t0.elapsed().as_secs_f64();
    let (bytes, per) = match &field {
        AnyField::F64(f) => {
            f.save(&a.out).map_err(|e| e.to_string())?;
            (f.factor_bytes(), f.bytes_per_point())
        }
        AnyField::F32(f) => {
            f.save(&a.out).map_err(|e| e.to_string())?;
            (f.factor_bytes(), f.bytes_per_point())
        }
    };
    println!(
        "built {spec} over {}x{}x{} = {} points from {} landmarks in {secs:.3} s; {per} B per point, {:.2} MB -> {}",
        lattice.dims[0],
        lattice.dims[1],
        lattice.dims[2],
        lattice.len(),
        landmarks.len(),
        bytes as f64 / 1e6,
        shown(&a.out)
    );
    Ok(())
}

/// `fif info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// A field file.
    pub field: PathBuf,
}

pub fn info(a: InfoArgs) -> CliResult<()> {
    let p = shown(&a.field);
    let bytes = std::fs::read(&a.field).map_err(|e| format!("{p}: {e}"))?;
    let (header, _): (FieldHeader, _) =
        fif_core::io::parse_header(&bytes, &p).map_err(|e| e.to_string())?;
    println!(
        "{}",
        serde_json::to_string_pretty(&header).map_err(|e| e.to_string())?
    );
    Ok(())
}

/// `fif simulate`.
#[derive(Subcommand, Debug)]
pub enum SimulateCommand {
    /// Landmarks uniform in a box (default: the paper's 1000 in 10x10x5 m).
    Landmarks {
        /// How many.
        #[arg(long, default_value_t = 1000)]
        n: usize,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Box minimum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "-5,-5,-2.5")]
        min: [f64; 3],
        /// Box maximum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "5,5,2.5")]
        max: [f64; 3],
        /// Output CSV.
        #[arg(long)]
        out: PathBuf,
    },
    /// Poses uniform in a box with uniform random rotations (default box: 0.8x the paper's field).
    Poses {
        /// How many.
        #[arg(long, default_value_t = 200)]
        n: usize,
        /// Seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Box minimum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "-3.6,-3.6,-1.6")]
        min: [f64; 3],
        /// Box maximum.
        #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, default_value = "3.6,3.6,1.6")]
        max: [f64; 3],
        /// Output CSV.
        #[arg(long)]
        out: PathBuf,
    },
}

pub fn simulate(c: SimulateCommand) -> CliResult<()> {
    match c {
        SimulateCommand::Landmarks {
            n,
            seed,
            min,
            max,
            out,
        } => {
            fif_sim::write_landmarks(&out, &fif_sim::uniform_box(n, min, max, seed))
                .map_err(|e| e.to_string())?;
            println!("wrote {n} landmarks (seed {seed}) -> {}", shown(&out));
        }
        SimulateCommand::Poses {
            n,
            seed,
            min,
            max,
            out,
        } => {
            fif_sim::write_poses(&out, &fif_sim::random_poses(n, min, max, seed))
                .map_err(|e| e.to_string())?;
            println!("wrote {n} poses (seed {seed}) -> {}", shown(&out));
        }
    }
    Ok(())
}

/// `fif threshold`.
#[derive(Args, Debug)]
pub struct ThresholdArgs {
    /// Map model (pc, quad:<v>, gp:<N_s>, ... and -trace variants).
    #[arg(long)]
    pub model: String,
    /// Metric: det, logdet, mineig, trace.
    #[arg(long, default_value = "det")]
    pub metric: String,
    /// Landmarks per set (M).
    #[arg(long, default_value_t = 10)]
    pub m: usize,
    /// Smallest landmark depth (m).
    #[arg(long, default_value_t = 1.0)]
    pub d_min: f64,
    /// Largest landmark depth (m).
    #[arg(long, default_value_t = 3.0)]
    pub d_max: f64,
    /// Number of random sets averaged.
    #[arg(long, default_value_t = 50)]
    pub sets: usize,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub files: ModelFiles,
}

pub fn threshold(a: ThresholdArgs) -> CliResult<()> {
    let spec: ModelSpec = a.model.parse().map_err(|e| format!("--model: {e}"))?;
    let metric: Metric = a.metric.parse().map_err(|e| format!("--metric: {e}"))?;
    let camera = load_camera(a.files.camera.as_deref())?;
    let gp = load_gp_params(a.files.gp_params.as_deref())?;
    if !(a.d_min > 0.0 && a.d_max >= a.d_min) || a.m == 0 {
        return Err(format!(
            "need m >= 1 and 0 < d_min <= d_max (got m {}, d_min {}, d_max {})",
            a.m, a.d_min, a.d_max
        ));
    }
    let sets =
        fif_sim::threshold_landmark_sets(a.m, a.d_min, a.d_max, camera.half_hfov(), a.sets, a.seed);
    let est = match spec
        .visibility(&camera, gp.as_ref())
        .map_err(|e| e.to_string())?
    {
        None => information_threshold(&sets, metric, |s| {
            PointCloudMap::new(s.to_vec(), camera, AllLandmarks, 1.0)
        }),
        Some(model) => {
            let kind = spec.kind().expect("kind");
            information_threshold(&sets, metric, |s| {
                DirectMap::new(model.clone(), kind, s.to_vec(), AllLandmarks, 1.0)
            })
        }
    }
    .map_err(|e| e.to_string())?;
    println!(
        "model,metric,m,d_min,d_max,sets,seed,epsilon,std,n_used,n_degenerate\n{spec},{metric},{},{},{},{},{},{},{},{},{}",
        a.m,
        a.d_min,
        a.d_max,
        a.sets,
        a.seed,
        est.epsilon,
        est.std_dev,
        est.n_used,
        est.n_degenerate
    );
    Ok(())
}

/// `fif gp-params`.
#[derive(Args, Debug)]
pub struct GpParamsArgs {
    /// N_s: 30, 50, 70, 100, 120 or 150.
    #[arg(long)]
    pub samples: usize,
}

pub fn gp_params(a: GpParamsArgs) -> CliResult<()> {
    let p = GpParams::shipped(a.samples).map_err(|e| e.to_string())?;
    println!(
        "{}",
        serde_json::to_string_pretty(&p).map_err(|e| e.to_string())?
    );
    Ok(())
}

/// `fif fit-gp`.
#[derive(Args, Debug)]
pub struct FitGpArgs {
    /// N_s, the number of golden-spiral sample axes.
    #[arg(long)]
    pub samples: usize,
    /// Random training landmarks.
    #[arg(long, default_value_t = 1000)]
    pub landmarks: usize,
    /// Seed of the landmark directions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Sigmoid steepness k_s.
    #[arg(long, default_value_t = 15.0)]
    pub k_s: f64,
    /// Half the horizontal FoV (deg).
    #[arg(long, default_value_t = 45.0)]
    pub hfov_deg: f64,
    /// Output parameter file (JSON).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn fit_gp(a: FitGpArgs) -> CliResult<()> {
    let config = fif_gp::FitConfig {
        n_samples: a.samples,
        n_landmarks: a.landmarks,
        seed: a.seed,
        k_s: a.k_s,
        hfov_deg: a.hfov_deg,
        ..Default::default()
    };
    let pb = progress(a.landmarks as u64, "fitting");
    let cb = |done: usize, _total: usize| pb.set_position(done as u64);
    let t0 = Instant::now();
    let report = fif_gp::fit(&config, Some(&cb)).map_err(|e| e.to_string())?;
    pb.finish_and_clear();
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", shown(dir)))?;
    }
    fif_gp::write_params(&a.out, &report.params).map_err(|e| e.to_string())?;
    println!(
        "N_s {}: length scale {:.4} (p25 {:.4}, p75 {:.4}), variance {:.4} (p25 {:.4}, p75 {:.4}) over {} landmarks (seed {}), {} jittered, {} at a search bound, max |grad| {:.1e}, {:.1} s -> {}",
        a.samples,
        report.params.length_scale,
        report.length_scale_p25,
        report.length_scale_p75,
        report.params.variance,
        report.variance_p25,
        report.variance_p75,
        report.n_landmarks,
        a.seed,
        report.n_jittered,
        report.n_at_bound,
        report.max_grad_norm,
        t0.elapsed().as_secs_f64(),
        shown(&a.out)
    );
    Ok(())
}

/// `fif render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene: `warehouse` or `room`.
    #[arg(long, default_value = "warehouse")]
    pub scene: String,
    /// Scene seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Pose CSV (header `tx,ty,tz,qw,qx,qy,qz`, T_wc).
    #[arg(long)]
    pub poses: PathBuf,
    /// Camera JSON (default 320,320,320,240,640x480).
    #[arg(long)]
    pub camera: Option<PathBuf>,
    /// Supersampling factor (n x n samples per pixel).
    #[arg(long, default_value_t = 1)]
    pub supersample: u32,
    /// Output folder: `NNNNNN.png` (RGB) and `NNNNNN_depth.png` (16-bit, millimetres) per pose.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn render(a: RenderArgs) -> CliResult<()> {
    let scene = match a.scene.as_str() {
        "warehouse" => fif_scene::Scene::warehouse(a.seed),
        "room" => fif_scene::Scene::room(a.seed),
        other => return Err(format!("--scene {other}: expected warehouse or room")),
    };
    let cam = load_camera(a.camera.as_deref())?;
    let camera = cam;
    fif_render::image_size(&camera).map_err(|e| e.to_string())?;
    let poses = fif_sim::read_poses(&a.poses).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", shown(&a.out)))?;
    let options = fif_render::RenderOptions {
        supersample: a.supersample,
        ..Default::default()
    };
    let pb = progress(poses.len() as u64, "rendering");
    let t0 = Instant::now();
    for (i, p) in poses.iter().enumerate() {
        let img = fif_render::render(&scene, &camera, p, &options).map_err(|e| e.to_string())?;
        fif_render::write_png(a.out.join(format!("{i:06}.png")), &img)
            .map_err(|e| format!("{}: {e}", shown(&a.out)))?;
        fif_render::write_depth_png(a.out.join(format!("{i:06}_depth.png")), &img, 65.0)
            .map_err(|e| format!("{}: {e}", shown(&a.out)))?;
        pb.inc(1);
    }
    pb.finish_and_clear();
    println!(
        "rendered {} views of {} (seed {}) at {}x{} in {:.2} s ({:.0} ms per view) -> {}",
        poses.len(),
        a.scene,
        a.seed,
        camera.width,
        camera.height,
        t0.elapsed().as_secs_f64(),
        t0.elapsed().as_secs_f64() * 1e3 / poses.len().max(1) as f64,
        shown(&a.out)
    );
    Ok(())
}

/// `fif demo`.
#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
    /// Information-factor model to build.
    #[arg(long, default_value = "gp:70")]
    pub model: String,
    /// Landmark seed (poses use seed + 1).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Number of query poses.
    #[arg(long, default_value_t = 200)]
    pub poses: usize,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    quantile(v, 0.5)
}

use fif_core::stats::quantile_sorted as quantile;

/// Median time per call of `f` over `poses`, in microseconds (best of 5 passes).
fn time_us(poses: &[fif_core::Pose], mut f: impl FnMut(&fif_core::Pose) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    let mut sink = 0.0;
    for _ in 0..5 {
        let t = Instant::now();
        for p in poses {
            sink += f(std::hint::black_box(p));
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e6 / poses.len() as f64);
    }
    std::hint::black_box(sink);
    best
}

pub fn demo(a: DemoArgs) -> CliResult<()> {
    let spec: ModelSpec = a.model.parse().map_err(|e| format!("--model: {e}"))?;
    if spec.kind() != Some(FactorKind::Information) {
        return Err(format!(
            "--model {spec}: the demo needs an information-factor model (quad:<v>, gp:<N_s>, poly:<p>)"
        ));
    }
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", shown(&a.out)))?;
    let landmarks = fif_sim::paper_landmarks(a.seed);
    let lattice = Lattice::new(
        fif_sim::PAPER_FIELD_MIN,
        fif_sim::PAPER_FIELD_MAX,
        fif_sim::PAPER_RESOLUTION,
    )
    .map_err(|e| e.to_string())?;
    let pose_min = fif_sim::PAPER_FIELD_MIN.map(|v| 0.8 * v);
    let pose_max = fif_sim::PAPER_FIELD_MAX.map(|v| 0.8 * v);
    let poses = fif_sim::random_poses(a.poses, pose_min, pose_max, a.seed + 1);
    fif_sim::write_landmarks(&a.out.join("landmarks.csv"), &landmarks)
        .map_err(|e| e.to_string())?;
    fif_sim::write_poses(&a.out.join("poses.csv"), &poses).map_err(|e| e.to_string())?;
    println!(
        "fif demo: {} landmarks (seed {}) uniform in 10 x 10 x 5 m; field over 9 x 9 x 4 m at {} m = {}x{}x{} = {} lattice points",
        landmarks.len(),
        a.seed,
        lattice.res,
        lattice.dims[0],
        lattice.dims[1],
        lattice.dims[2],
        lattice.len()
    );
    let t0 = Instant::now();
    let field = match build_field(
        &spec,
        &ModelFiles {
            camera: None,
            gp_params: None,
        },
        lattice,
        &landmarks,
        &AllLandmarks,
        1.0,
        false,
    )? {
        AnyField::F64(f) => f,
        AnyField::F32(_) => unreachable!("f64 requested"),
    };
    let secs = t0.elapsed().as_secs_f64();
    let field_path = a.out.join("field.fif");
    field.save(&field_path).map_err(|e| e.to_string())?;
    println!(
        "built {spec} (N_v = {}) in {secs:.2} s ({:.3} ms per point, {} threads); {} B per point, {:.1} MB -> {}",
        field.model().len(),
        secs * 1e3 / lattice.len() as f64,
        rayon_threads(),
        field.bytes_per_point(),
        field.factor_bytes() as f64 / 1e6,
        shown(&field_path)
    );
    let camera = fif_core::PinholeCamera::default();
    let pc = PointCloudMap::new(landmarks.clone(), camera, AllLandmarks, 1.0)
        .map_err(|e| e.to_string())?;
    let pc_near = SampledAt {
        map: &pc,
        lattice,
        at: QueryAt::Nearest,
    };
    let near = field.at(QueryAt::Nearest);
    let tri = field.at(QueryAt::Trilinear);
    let mut diffs = Vec::new();
    for p in &poses {
        let exact = pc_near.fim(p).map_err(|e| e.to_string())?;
        let approx = near.fim(p).map_err(|e| e.to_string())?;
        diffs.push(100.0 * (approx - exact).norm() / exact.norm());
    }
    let med = median(&mut diffs);
    println!(
        "{} random poses (seed {}), FIM at the nearest lattice point vs the exact point-cloud FIM there (eq. fim_rel_diff): median {med:.2} % (p25 {:.2} %, p75 {:.2} %)",
        poses.len(),
        a.seed + 1,
        quantile(&diffs, 0.25),
        quantile(&diffs, 0.75)
    );
    let pc_fim = time_us(&poses, |p| pc.fim(p).map(|m| m[(0, 0)]).unwrap_or(0.0));
    let pc_det = time_us(&poses, |p| Metric::Det.eval(&pc, p).unwrap_or(0.0));
    let f_fim = time_us(&poses, |p| near.fim(p).map(|m| m[(0, 0)]).unwrap_or(0.0));
    let f_det = time_us(&poses, |p| Metric::Det.eval(&tri, p).unwrap_or(0.0));
    println!(
        "query time per pose (this machine, one thread): point cloud FIM {pc_fim:.2} us, det {pc_det:.2} us"
    );
    println!(
        "                                              field FIM (nearest) {f_fim:.2} us ({:.0}x faster), det (trilinear) {f_det:.2} us ({:.0}x faster)",
        pc_fim / f_fim,
        pc_det / f_det
    );
    let p0 = &poses[0];
    let g = Metric::LogDet.eval_with_gradient(&tri, p0);
    println!(
        "pose 0 at ({:.3}, {:.3}, {:.3}): det PC {:.6e}, field (trilinear) {:.6e}{}",
        p0.translation.x,
        p0.translation.y,
        p0.translation.z,
        Metric::Det.eval(&pc, p0).map_err(|e| e.to_string())?,
        Metric::Det.eval(&tri, p0).map_err(|e| e.to_string())?,
        match g {
            Ok(g) => format!(
                "; d(log det)/dt = ({:.4}, {:.4}, {:.4}) per m, d(log det)/dtheta = ({:.4}, {:.4}, {:.4}) per rad",
                g.d_position.x,
                g.d_position.y,
                g.d_position.z,
                g.d_rotation.x,
                g.d_rotation.y,
                g.d_rotation.z
            ),
            Err(e) => format!("; {e}"),
        }
    );
    let eval_path = a.out.join("eval.csv");
    crate::eval::write_rows(&eval_path, &tri, &poses)?;
    println!(
        "wrote {}/{{landmarks.csv, poses.csv, field.fif, eval.csv}}",
        shown(&a.out)
    );
    Ok(())
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}
