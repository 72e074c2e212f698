//! `fif threshold`: the information threshold epsilon of Sec. V-B for a map and metric.

use clap::Args;
use fif_core::limits::MAX_COORDINATE;
use fif_core::threshold::information_threshold;
use fif_core::{AllLandmarks, DirectMap, Metric, ModelSpec, PointCloudMap};

use super::Ctx;
use crate::args::{ModelFiles, count_in, float_in};
use crate::util::{CliResult, progress, resolve_model};

/// Most landmarks per set.
pub const MAX_M: u64 = 100_000;
/// Most sets.
pub const MAX_SETS: u64 = 1_000_000;

/// `fif threshold` arguments.
#[derive(Args, Debug)]
pub struct ThresholdArgs {
    /// Map model (pc, quad:<v>, gp:<N_s>, ... and -trace variants).
    #[arg(long)]
    pub model: String,
    /// Metric: det, logdet, mineig, trace.
    #[arg(long, default_value = "det")]
    pub metric: String,
    /// Landmarks per set (M), 1 ..= 100000.
    #[arg(long, default_value_t = 10, value_parser = count_in(1, MAX_M))]
    pub m: usize,
    /// Smallest landmark depth (m), > 0.
    #[arg(long, default_value_t = 1.0, value_parser = float_in(0.0, MAX_COORDINATE, true))]
    pub d_min: f64,
    /// Largest landmark depth (m), >= d_min and <= 1e6.
    #[arg(long, default_value_t = 3.0, value_parser = float_in(0.0, MAX_COORDINATE, true))]
    pub d_max: f64,
    /// Number of random sets averaged, 1 ..= 1000000.
    #[arg(long, default_value_t = 50, value_parser = count_in(1, MAX_SETS))]
    pub sets: usize,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub files: ModelFiles,
}

/// Runs `fif threshold`.
pub fn run(a: ThresholdArgs, ctx: Ctx) -> CliResult<()> {
    let spec: ModelSpec = a.model.parse().map_err(|e| format!("--model: {e}"))?;
    let metric: Metric = a.metric.parse().map_err(|e| format!("--metric: {e}"))?;
    if a.d_max < a.d_min {
        return Err(format!(
            "--d-min {} / --d-max {}: need d_min <= d_max",
            a.d_min, a.d_max
        ));
    }
    fif_core::limits::check_bytes(
        &format!("--sets {} x --m {} landmarks", a.sets, a.m),
        a.sets.saturating_mul(a.m),
        24,
        Some(ctx.budget),
    )
    .map_err(|e| e.to_string())?;
    let (camera, vis) = resolve_model(&spec, &a.files)?;
    let sets =
        fif_sim::threshold_landmark_sets(a.m, a.d_min, a.d_max, camera.half_hfov(), a.sets, a.seed);
    let pb = progress(sets.len() as u64, "sets");
    let est = match vis {
        None => information_threshold(&sets, metric, |s| {
            pb.inc(1);
            PointCloudMap::new(s.to_vec(), camera, AllLandmarks, 1.0)
        }),
        Some(model) => {
            let kind = spec.kind().ok_or("a model other than pc has a kind")?;
            information_threshold(&sets, metric, |s| {
                pb.inc(1);
                DirectMap::new(model.clone(), kind, s.to_vec(), AllLandmarks, 1.0)
            })
        }
    }
    .map_err(|e| e.to_string())?;
    pb.finish_and_clear();
    crate::output::print_line(&format!(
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
    ))?;
    Ok(())
}
