//! `fif build`: a field from a landmark file, saved as a field file.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use fif_core::field::BuildOptions;
use fif_core::io::AnyField;
use fif_core::{Field, LandmarkSelector, Lattice, ModelSpec};

use super::Ctx;
use crate::args::{BoxArgs, ModelFiles, RangeArgs, parse_sigma};
use crate::output::{finish, open_output, say};
use crate::util::{CliResult, progress, resolve_model, shown};

/// `fif build` arguments.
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
    /// Output field file (`-`: standard output).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub files: ModelFiles,
    /// Bearing noise sigma, in [1e-6, 1e3].
    #[arg(long, default_value = "1", value_parser = parse_sigma, allow_hyphen_values = true)]
    pub sigma: f64,
    /// Store factors in f32 (half the memory).
    #[arg(long)]
    pub f32: bool,
    /// With `--f32`: also multiply the build's GEMM in f32 (sums and queries stay f64; the
    /// `precision` experiment measures what it costs in accuracy).
    #[arg(long, requires = "f32")]
    pub f32_gemm: bool,
    #[command(flatten)]
    pub range: RangeArgs,
}

/// Everything a build needs, checked.
pub struct BuildPlan<'a> {
    /// The model.
    pub spec: ModelSpec,
    /// Camera and GP files.
    pub files: &'a ModelFiles,
    /// The lattice.
    pub lattice: Lattice,
    /// Bearing noise.
    pub sigma: f64,
    /// f32 storage.
    pub f32: bool,
    /// f32 GEMM (with f32 storage).
    pub f32_gemm: bool,
}

/// Builds a field of either precision with a progress bar, within `ctx`'s memory budget.
pub fn build_field(
    plan: &BuildPlan<'_>,
    landmarks: &[fif_core::Point3],
    selector: &dyn LandmarkSelector,
    ctx: Ctx,
) -> CliResult<AnyField> {
    let spec = &plan.spec;
    let model = resolve_model(spec, plan.files)?.1.ok_or_else(|| {
        "--model pc has no field: the point cloud is queried directly (fif eval --model pc)"
            .to_string()
    })?;
    let kind = spec.kind().ok_or("a field model has a kind")?;
    let pb = progress(plan.lattice.len() as u64, "building");
    let cb = |done: usize, _total: usize| pb.set_position(done as u64);
    let opts = || BuildOptions {
        sigma: Some(plan.sigma),
        progress: Some(&cb),
        memory_budget: Some(ctx.budget),
        gemm: if plan.f32_gemm {
            fif_core::GemmPrecision::F32
        } else {
            fif_core::GemmPrecision::F64
        },
        // Ctrl-C ends the process; nothing to clean up (the output is written atomically).
        cancel: None,
    };
    let (l, lm) = (plan.lattice, landmarks);
    let field = if plan.f32 {
        Field::build(model, kind, l, lm, selector, opts()).map(AnyField::F32)
    } else {
        Field::build(model, kind, l, lm, selector, opts()).map(AnyField::F64)
    };
    pb.finish_and_clear();
    field.map_err(|e| format!("--model {spec}: {e}"))
}

/// Runs `fif build`.
pub fn run(a: BuildArgs, ctx: Ctx) -> CliResult<()> {
    let spec: ModelSpec = a.model.parse().map_err(|e| format!("--model: {e}"))?;
    let lattice = a
        .lattice
        .lattice()?
        .ok_or("fif build needs --min, --max and --res")?;
    let out = open_output(
        &a.out,
        &[
            ("--landmarks", Some(&a.landmarks)),
            ("--camera", a.files.camera.as_deref()),
            ("--gp-params", a.files.gp_params.as_deref()),
        ],
    )?;
    let landmarks = fif_sim::read_landmarks(&a.landmarks).map_err(|e| e.to_string())?;
    let selector = a.range.selector()?;
    let t0 = Instant::now();
    let plan = BuildPlan {
        spec,
        files: &a.files,
        lattice,
        sigma: a.sigma,
        f32: a.f32,
        f32_gemm: a.f32_gemm,
    };
    let field = build_field(&plan, &landmarks, &*selector, ctx)?;
    let secs = t0.elapsed().as_secs_f64();
    finish(out, |w| field.write_to(w))?;
    let (bytes, per) = (field.factor_bytes(), field.bytes_per_point());
    say(
        &a.out,
        &format!(
            "built {spec} over {}x{}x{} = {} points from {} landmarks in {secs:.3} s; {per} B per point, {:.2} MB -> {}",
            lattice.dims[0],
            lattice.dims[1],
            lattice.dims[2],
            lattice.len(),
            landmarks.len(),
            bytes as f64 / 1e6,
            shown(&a.out)
        ),
    )?;
    Ok(())
}
