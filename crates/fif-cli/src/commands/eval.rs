//! `fif eval`: FIMs and metrics at poses, for any map and query mode.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use fif_core::io::AnyField;
use fif_core::map::SampledAt;
use fif_core::metric::{det, mineig};
use fif_core::{DirectMap, FactorKind, InformationMap, ModelSpec, PointCloudMap, Pose, QueryAt};

use super::Ctx;
use super::build::{BuildPlan, build_field};
use crate::args::{BoxArgs, ModelFiles, RangeArgs, parse_sigma};
use crate::output::{check_distinct, open_output};
use crate::util::{CliResult, progress, resolve_model, shown};

/// Where the map is evaluated.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum At {
    /// At the exact pose position (no grid).
    Direct,
    /// At the nearest lattice point `floor((p - min)/res + 0.5)`, with the query's rotation.
    Nearest,
    /// Trilinear over the cell `clamp(floor((p - min)/res), 0, n - 2)`.
    Trilinear,
}

/// `fif eval` arguments. With `--field`, the field carries its model, lattice, sigma, camera
/// model and landmark selection: the options that would set them are refused, not ignored.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// Landmark CSV (header `x,y,z`); not with --field.
    #[arg(long, conflicts_with = "field")]
    pub landmarks: Option<PathBuf>,
    /// Pose CSV (header `tx,ty,tz,qw,qx,qy,qz`).
    #[arg(long)]
    pub poses: PathBuf,
    /// pc, quad:<v_alpha>, gp:<N_s>, poly:<order>, quad-trace:<v_alpha>, gp-trace:<N_s>, poly-trace:<order>.
    /// With --field, a check: the field must hold exactly this model.
    #[arg(long)]
    pub model: Option<String>,
    /// Camera JSON (default 320,320,320,240,640x480); not with --field.
    #[arg(long, conflicts_with = "field")]
    pub camera: Option<PathBuf>,
    /// GP hyperparameter JSON (gp models only); not with --field.
    #[arg(long, conflicts_with = "field")]
    pub gp_params: Option<PathBuf>,
    /// direct (default without --field), nearest, or trilinear (default with --field).
    #[arg(long, value_enum)]
    pub at: Option<At>,
    #[command(flatten)]
    pub lattice: BoxArgs,
    /// A field built with `fif build` (its model and lattice are used).
    #[arg(long, conflicts_with_all = ["min", "max", "res", "sigma", "range_min", "range_max"])]
    pub field: Option<PathBuf>,
    /// Bearing noise sigma, in [1e-6, 1e3] (default 1); not with --field.
    #[arg(long, value_parser = parse_sigma, allow_hyphen_values = true)]
    pub sigma: Option<f64>,
    #[command(flatten)]
    pub range: RangeArgs,
    /// Output CSV (`-`: standard output).
    #[arg(long)]
    pub out: PathBuf,
}

/// The header of the output CSV.
fn header(fim: bool) -> String {
    if !fim {
        return "i,trace\n".into();
    }
    let mut s = String::from("i");
    for r in 0..6 {
        for c in 0..6 {
            s.push_str(&format!(",f{r}{c}"));
        }
    }
    s.push_str(",det,mineig,trace\n");
    s
}

/// Streams `i,f00..f55,det,mineig,trace` (or `i,trace` for trace maps) to `out`, one row per
/// pose; a non-finite number is an error naming its pose row, never a row.
pub fn write_rows<M: InformationMap + ?Sized>(
    out: &mut dyn Write,
    map: &M,
    poses: &[Pose],
) -> CliResult<()> {
    let io = |e: std::io::Error| e.to_string();
    out.write_all(header(map.provides_fim()).as_bytes())
        .map_err(io)?;
    let pb = progress(poses.len() as u64, "evaluating");
    let mut line = String::with_capacity(1024);
    for (i, p) in poses.iter().enumerate() {
        let ctx = |e: fif_core::FifError| format!("pose row {i}: {e}");
        line.clear();
        let values: Vec<f64> = if map.provides_fim() {
            let f = map.fim(p).map_err(ctx)?;
            // Row-major, as the header says.
            let mut v: Vec<f64> = (0..36).map(|k| f[(k / 6, k % 6)]).collect();
            v.extend([det::det(&f), mineig::min_eig(&f), f.trace()]);
            v
        } else {
            vec![map.trace(p).map_err(ctx)?]
        };
        if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "pose row {i}: value {bad} of the row is {} (the map's numbers overflow at this pose; check the landmarks' coordinates and sigma)",
                values[bad]
            ));
        }
        line.push_str(&i.to_string());
        for v in &values {
            line.push(',');
            line.push_str(&v.to_string());
        }
        line.push('\n');
        out.write_all(line.as_bytes()).map_err(io)?;
        if i % 1024 == 0 {
            pb.set_position(i as u64);
        }
    }
    pb.finish_and_clear();
    Ok(())
}

/// With `--model`, the field must hold exactly that model and factor kind.
fn check_field_model(a: &EvalArgs, name: String, kind: FactorKind) -> CliResult<()> {
    let Some(m) = &a.model else { return Ok(()) };
    let spec: ModelSpec = m.parse().map_err(|e| format!("--model: {e}"))?;
    let want = spec.to_string();
    if want.replace("-trace", "") != name || spec.kind() != Some(kind) {
        let have = if kind == FactorKind::Trace {
            name.replacen(':', "-trace:", 1)
        } else {
            name
        };
        let path = a.field.as_deref().map(shown).unwrap_or_default();
        return Err(format!(
            "--model {want} does not match the field's model {have} in {path}"
        ));
    }
    Ok(())
}

fn eval_field(a: &EvalArgs, path: &std::path::Path, poses: &[Pose]) -> CliResult<()> {
    let at = match a.at.unwrap_or(At::Trilinear) {
        At::Direct => {
            return Err(
                "--at direct evaluates landmarks, not a field: use --landmarks and --model".into(),
            );
        }
        At::Nearest => QueryAt::Nearest,
        At::Trilinear => QueryAt::Trilinear,
    };
    let mut out = open_output(
        &a.out,
        &[("--poses", Some(&a.poses)), ("--field", Some(path))],
    )?;
    let field = AnyField::load(path).map_err(|e| e.to_string())?;
    check_field_model(
        a,
        fif_core::VisibilityApprox::name(field.model()),
        field.kind(),
    )?;
    match &field {
        AnyField::F64(f) => write_rows(&mut out, &f.at(at), poses)?,
        AnyField::F32(f) => write_rows(&mut out, &f.at(at), poses)?,
    }
    out.commit().map_err(|e| e.to_string())
}

/// Runs `fif eval`.
pub fn run(a: EvalArgs, ctx: Ctx) -> CliResult<()> {
    check_distinct(&a.out, &[("--poses", Some(&a.poses))])?;
    let poses = fif_sim::read_poses(&a.poses).map_err(|e| e.to_string())?;
    if let Some(path) = a.field.clone() {
        return eval_field(&a, &path, &poses);
    }
    let model = a
        .model
        .as_ref()
        .ok_or("--model is required without --field")?;
    let spec: ModelSpec = model.parse().map_err(|e| format!("--model: {e}"))?;
    let lm_path = a
        .landmarks
        .as_ref()
        .ok_or("--landmarks is required without --field")?;
    let files = ModelFiles {
        camera: a.camera.clone(),
        gp_params: a.gp_params.clone(),
    };
    let mut out = open_output(
        &a.out,
        &[
            ("--poses", Some(&a.poses)),
            ("--landmarks", Some(lm_path)),
            ("--camera", files.camera.as_deref()),
            ("--gp-params", files.gp_params.as_deref()),
        ],
    )?;
    let sigma = a.sigma.unwrap_or(1.0);
    let at = a.at.unwrap_or(At::Direct);
    let lattice = match (at, a.lattice.lattice()?) {
        (At::Direct, None) => None,
        (At::Direct, Some(_)) => {
            return Err("--at direct uses no lattice: drop --min/--max/--res".into());
        }
        (_, Some(l)) => Some(l),
        (_, None) => {
            return Err("--at nearest/trilinear needs --min, --max and --res (or --field)".into());
        }
    };
    let qa = if at == At::Nearest {
        QueryAt::Nearest
    } else {
        QueryAt::Trilinear
    };
    let (camera, vis) = resolve_model(&spec, &files)?;
    let landmarks = fif_sim::read_landmarks(lm_path).map_err(|e| e.to_string())?;
    let selector = a.range.selector()?;
    let lm_err = |e: fif_core::FifError| format!("{}: {e}", shown(lm_path));
    match (vis, lattice) {
        (None, lattice) => {
            let pc = PointCloudMap::new(landmarks, camera, selector, sigma).map_err(lm_err)?;
            match lattice {
                None => write_rows(&mut out, &pc, &poses)?,
                Some(lattice) => {
                    let sampled = SampledAt {
                        map: &pc,
                        lattice,
                        at: qa,
                    };
                    write_rows(&mut out, &sampled, &poses)?
                }
            }
        }
        (Some(vis), None) => {
            let kind = spec.kind().ok_or("a model other than pc has a kind")?;
            let map = DirectMap::new(vis, kind, landmarks, selector, sigma).map_err(lm_err)?;
            write_rows(&mut out, &map, &poses)?
        }
        (Some(_), Some(lattice)) => {
            // Check every pose before the (possibly long) build.
            for (i, p) in poses.iter().enumerate() {
                lattice
                    .check_inside(&p.translation)
                    .map_err(|e| format!("{} row {i}: {e}", shown(&a.poses)))?;
            }
            let plan = BuildPlan {
                spec,
                files: &files,
                lattice,
                sigma,
                f32: false,
                f32_gemm: false,
            };
            match build_field(&plan, &landmarks, &*selector, ctx)? {
                AnyField::F64(f) => write_rows(&mut out, &f.at(qa), &poses)?,
                AnyField::F32(f) => write_rows(&mut out, &f.at(qa), &poses)?,
            }
        }
    }
    out.commit().map_err(|e| e.to_string())
}
