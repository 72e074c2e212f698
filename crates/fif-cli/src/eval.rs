//! `fif eval`: FIMs and metrics at poses, for any map and query mode.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use fif_core::io::AnyField;
use fif_core::map::SampledAt;
use fif_core::metric::{det, mineig};
use fif_core::{DirectMap, InformationMap, ModelSpec, PointCloudMap, Pose, QueryAt};

use crate::commands::{BoxArgs, ModelFiles, RangeArgs, build_field};
use crate::util::{CliResult, load_camera, load_gp_params, shown};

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

/// `fif eval` arguments.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// Landmark CSV (header `x,y,z`); not needed with --field.
    #[arg(long)]
    pub landmarks: Option<PathBuf>,
    /// Pose CSV (header `tx,ty,tz,qw,qx,qy,qz`).
    #[arg(long)]
    pub poses: PathBuf,
    /// pc, quad:<v_alpha>, gp:<N_s>, poly:<order>, quad-trace:<v_alpha>, gp-trace:<N_s>, poly-trace:<order>.
    #[arg(long)]
    pub model: Option<String>,
    #[command(flatten)]
    pub files: ModelFiles,
    /// direct (default without --field), nearest, or trilinear (default with --field).
    #[arg(long, value_enum)]
    pub at: Option<At>,
    #[command(flatten)]
    pub lattice: BoxArgs,
    /// A field built with `fif build` (its model and lattice are used).
    #[arg(long)]
    pub field: Option<PathBuf>,
    /// Bearing noise sigma.
    #[arg(long, default_value_t = 1.0)]
    pub sigma: f64,
    #[command(flatten)]
    pub range: RangeArgs,
    /// Output CSV.
    #[arg(long)]
    pub out: PathBuf,
}

/// Writes `i,f00..f55,det,mineig,trace` (or `i,trace` for trace maps) atomically.
pub fn write_rows<M: InformationMap + ?Sized>(
    out: &Path,
    map: &M,
    poses: &[Pose],
) -> CliResult<()> {
    let mut s = String::new();
    if map.provides_fim() {
        s.push('i');
        for r in 0..6 {
            for c in 0..6 {
                let _ = write!(s, ",f{r}{c}");
            }
        }
        s.push_str(",det,mineig,trace\n");
    } else {
        s.push_str("i,trace\n");
    }
    for (i, p) in poses.iter().enumerate() {
        let ctx = |e: fif_core::FifError| format!("pose row {i}: {e}");
        let _ = write!(s, "{i}");
        if map.provides_fim() {
            let f = map.fim(p).map_err(ctx)?;
            for r in 0..6 {
                for c in 0..6 {
                    let _ = write!(s, ",{}", f[(r, c)]);
                }
            }
            let _ = writeln!(s, ",{},{},{}", det::det(&f), mineig::min_eig(&f), f.trace());
        } else {
            let _ = writeln!(s, ",{}", map.trace(p).map_err(ctx)?);
        }
    }
    fif_core::io::write_atomic(out, s.as_bytes()).map_err(|e| e.to_string())
}

pub fn eval(a: EvalArgs) -> CliResult<()> {
    let poses = fif_sim::read_poses(&a.poses).map_err(|e| e.to_string())?;
    if let Some(path) = &a.field {
        if a.lattice.lattice()?.is_some() {
            return Err("--field carries its own lattice: drop --min/--max/--res".into());
        }
        let at = match a.at.unwrap_or(At::Trilinear) {
            At::Direct => {
                return Err(
                    "--at direct evaluates landmarks, not a field: use --landmarks and --model"
                        .into(),
                );
            }
            At::Nearest => QueryAt::Nearest,
            At::Trilinear => QueryAt::Trilinear,
        };
        let field = AnyField::load(path).map_err(|e| e.to_string())?;
        // With --model, the field must hold exactly that model and factor kind.
        let check_model = |name: String, kind: fif_core::FactorKind| -> CliResult<()> {
            if let Some(m) = &a.model {
                let spec: ModelSpec = m.parse().map_err(|e| format!("--model: {e}"))?;
                let want = spec.to_string();
                if want.replace("-trace", "") != name || spec.kind() != Some(kind) {
                    let have = if kind == fif_core::FactorKind::Trace {
                        name.replacen(':', "-trace:", 1)
                    } else {
                        name
                    };
                    return Err(format!(
                        "--model {want} does not match the field's model {have} in {}",
                        shown(path)
                    ));
                }
            }
            Ok(())
        };
        return match &field {
            AnyField::F64(f) => {
                check_model(fif_core::VisibilityApprox::name(f.model()), f.kind())?;
                write_rows(&a.out, &f.at(at), &poses)
            }
            AnyField::F32(f) => {
                check_model(fif_core::VisibilityApprox::name(f.model()), f.kind())?;
                write_rows(&a.out, &f.at(at), &poses)
            }
        };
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
    let landmarks = fif_sim::read_landmarks(lm_path).map_err(|e| e.to_string())?;
    let selector = a.range.selector()?;
    let at = a.at.unwrap_or(At::Direct);
    let lattice = a.lattice.lattice()?;
    let lattice = match (at, lattice) {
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
    match spec {
        ModelSpec::PointCloud => {
            let camera = load_camera(a.files.camera.as_deref())?;
            let pc = PointCloudMap::new(landmarks, camera, selector, a.sigma)
                .map_err(|e| format!("{}: {e}", shown(lm_path)))?;
            match lattice {
                None => write_rows(&a.out, &pc, &poses),
                Some(lattice) => write_rows(
                    &a.out,
                    &SampledAt {
                        map: &pc,
                        lattice,
                        at: qa,
                    },
                    &poses,
                ),
            }
        }
        _ => match lattice {
            None => {
                let camera = load_camera(a.files.camera.as_deref())?;
                let gp = load_gp_params(a.files.gp_params.as_deref())?;
                let vis = spec
                    .visibility(&camera, gp.as_ref())
                    .map_err(|e| format!("--model {spec}: {e}"))?
                    .expect("not pc");
                let map = DirectMap::new(
                    vis,
                    spec.kind().expect("kind"),
                    landmarks,
                    selector,
                    a.sigma,
                )
                .map_err(|e| format!("{}: {e}", shown(lm_path)))?;
                write_rows(&a.out, &map, &poses)
            }
            Some(lattice) => {
                // Check every pose before the (possibly long) build.
                for (i, p) in poses.iter().enumerate() {
                    lattice
                        .check_inside(&p.translation)
                        .map_err(|e| format!("{} row {i}: {e}", shown(&a.poses)))?;
                }
                let field = build_field(
                    &spec, &a.files, lattice, &landmarks, &*selector, a.sigma, false,
                )?;
                match field {
                    AnyField::F64(f) => write_rows(&a.out, &f.at(qa), &poses),
                    AnyField::F32(f) => write_rows(&a.out, &f.at(qa), &poses),
                }
            }
        },
    }
}
