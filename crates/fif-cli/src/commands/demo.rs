//! `fif demo`: the small default job. Simulates the paper's landmarks, builds a field, queries it
//! against the point cloud and prints a summary. Everything is computed before anything is
//! written, so a failed demo leaves no mixed folder.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use fif_core::io::AnyField;
use fif_core::map::SampledAt;
use fif_core::stats::quantile_sorted as quantile;
use fif_core::{
    AllLandmarks, FactorKind, InformationMap, Metric, ModelSpec, PointCloudMap, QueryAt,
    VisibilityApprox,
};

use super::Ctx;
use super::build::{BuildPlan, build_field};
use crate::args::{ModelFiles, count_in};
use crate::util::{CliResult, shown};

/// `fif demo` arguments.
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
    /// Number of query poses, 1 ..= 100000.
    #[arg(long, default_value_t = 200, value_parser = count_in(1, 100_000))]
    pub poses: usize,
}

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

/// Runs `fif demo`.
pub fn run(a: DemoArgs, ctx: Ctx) -> CliResult<()> {
    let spec: ModelSpec = a.model.parse().map_err(|e| format!("--model: {e}"))?;
    if spec.kind() != Some(FactorKind::Information) {
        return Err(format!(
            "--model {spec}: the demo needs an information-factor model (quad:<v>, gp:<N_s>, poly:<p>)"
        ));
    }
    // The output folder first: one that cannot be made fails before the work, not after it.
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", shown(&a.out)))?;
    let fif_sim::PaperSetting {
        landmarks,
        lattice,
        poses,
    } = fif_sim::PaperSetting::new(1000, a.seed, a.poses, a.seed + 1);
    crate::output::print_line(&format!(
        "fif demo: {} landmarks (seed {}) uniform in 10 x 10 x 5 m; field over 9 x 9 x 4 m at {} m = {}x{}x{} = {} lattice points",
        landmarks.len(),
        a.seed,
        lattice.res,
        lattice.dims[0],
        lattice.dims[1],
        lattice.dims[2],
        lattice.len()
    ))?;
    let t0 = Instant::now();
    let files = ModelFiles::default();
    let plan = BuildPlan {
        spec,
        files: &files,
        lattice,
        sigma: 1.0,
        f32: false,
        f32_gemm: false,
    };
    let AnyField::F64(field) = build_field(&plan, &landmarks, &AllLandmarks, ctx)? else {
        return Err("the demo builds an f64 field".into());
    };
    let secs = t0.elapsed().as_secs_f64();
    crate::output::print_line(&format!(
        "built {spec} (N_v = {}) in {secs:.2} s ({:.3} ms per point, {} threads); {} B per point, {:.1} MB",
        field.model().len(),
        secs * 1e3 / lattice.len() as f64,
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        field.bytes_per_point(),
        field.factor_bytes() as f64 / 1e6,
    ))?;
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
    let mut diffs = Vec::with_capacity(poses.len());
    for p in &poses {
        let exact = pc_near.fim(p).map_err(|e| e.to_string())?;
        let approx = near.fim(p).map_err(|e| e.to_string())?;
        diffs.push(fif_core::fim_rel_diff::fim_rel_diff_pct(&approx, &exact));
    }
    diffs.sort_by(f64::total_cmp);
    crate::output::print_line(&format!(
        "{} random poses (seed {}), FIM at the nearest lattice point vs the exact point-cloud FIM there (eq. fim_rel_diff): median {:.2} % (p25 {:.2} %, p75 {:.2} %)",
        poses.len(),
        a.seed + 1,
        quantile(&diffs, 0.5),
        quantile(&diffs, 0.25),
        quantile(&diffs, 0.75)
    ))?;
    let pc_fim = time_us(&poses, |p| pc.fim(p).map(|m| m[(0, 0)]).unwrap_or(0.0));
    let pc_det = time_us(&poses, |p| Metric::Det.eval(&pc, p).unwrap_or(0.0));
    let f_fim = time_us(&poses, |p| near.fim(p).map(|m| m[(0, 0)]).unwrap_or(0.0));
    let f_det = time_us(&poses, |p| Metric::Det.eval(&tri, p).unwrap_or(0.0));
    crate::output::print_line(&format!(
        "query time per pose (this machine, one thread): point cloud FIM {pc_fim:.2} us, det {pc_det:.2} us"
    ))?;
    crate::output::print_line(&format!(
        "                                              field FIM (nearest) {f_fim:.2} us ({:.0}x faster), det (trilinear) {f_det:.2} us ({:.0}x faster)",
        pc_fim / f_fim,
        pc_det / f_det
    ))?;
    let p0 = &poses[0];
    let g = Metric::LogDet.eval_with_gradient(&tri, p0);
    crate::output::print_line(&format!(
        "pose 0 at ({:.3}, {:.3}, {:.3}): det PC {:.6e}, field (trilinear) {:.6e}{}",
        p0.translation.x,
        p0.translation.y,
        p0.translation.z,
        Metric::Det.eval(&pc, p0).map_err(|e| e.to_string())?,
        Metric::Det.eval(&tri, p0).map_err(|e| e.to_string())?,
        match g {
            Ok(g) => format!(
                "; d(log det)/dt = ({:.4}, {:.4}, {:.4}) per m, d(log det)/dtheta = ({:.4}, {:.4}, {:.4}) per rad",
                g.dt_wc.x, g.dt_wc.y, g.dt_wc.z, g.dtheta.x, g.dtheta.y, g.dtheta.z
            ),
            Err(e) => format!("; {e}"),
        }
    ))?;
    let mut rows = Vec::new();
    super::eval::write_rows(&mut rows, &tri, &poses)?;
    // Everything is computed: now write the four files.
    // The demo names these files itself: a symlink planted at one is replaced, not followed.
    let files: [(&str, Vec<u8>); 4] = [
        (
            "landmarks.csv",
            fif_sim::landmarks_csv(&landmarks).into_bytes(),
        ),
        ("poses.csv", fif_sim::poses_csv(&poses).into_bytes()),
        ("field.fif", field.to_bytes()),
        ("eval.csv", rows),
    ];
    for (name, bytes) in &files {
        fif_core::io::write_atomic_own(&a.out.join(name), bytes).map_err(|e| e.to_string())?;
    }
    crate::output::print_line(&format!(
        "wrote {}/{{landmarks.csv, poses.csv, field.fif, eval.csv}}",
        shown(&a.out)
    ))?;
    Ok(())
}
