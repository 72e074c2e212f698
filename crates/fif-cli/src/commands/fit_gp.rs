//! `fif fit-gp`: fit the GP hyperparameters (marginal likelihood, sigmoid visibility).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use crate::args::{count_in, float_in};
use crate::util::{CliResult, progress, shown};

/// The fitter's limits (`fif_gp::FitConfig::validate`), as clap bounds.
const MAX_FIT_SAMPLES: u64 = fif_gp::MAX_FIT_SAMPLES as u64;
const MAX_FIT_LANDMARKS: u64 = fif_gp::MAX_FIT_LANDMARKS as u64;

/// `fif fit-gp` arguments.
#[derive(Args, Debug)]
pub struct FitGpArgs {
    /// N_s, the number of golden-spiral sample axes (1 ..= 500).
    #[arg(long, value_parser = count_in(1, MAX_FIT_SAMPLES))]
    pub samples: usize,
    /// Random training landmarks (1 ..= 100000).
    #[arg(long, default_value_t = 1000, value_parser = count_in(1, MAX_FIT_LANDMARKS))]
    pub landmarks: usize,
    /// Seed of the landmark directions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Sigmoid steepness k_s, in (0, 1000].
    #[arg(long, default_value_t = 15.0, value_parser = float_in(0.0, 1000.0, true))]
    pub k_s: f64,
    /// Half the horizontal FoV (deg), in (0, 90) for a pinhole camera.
    #[arg(long, default_value_t = 45.0, value_parser = float_in(0.0, 89.999, true))]
    pub hfov_deg: f64,
    /// Output parameter file (JSON); its folder is created.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `fif fit-gp`.
pub fn run(a: FitGpArgs) -> CliResult<()> {
    let config = fif_gp::FitConfig {
        n_samples: a.samples,
        n_landmarks: a.landmarks,
        seed: a.seed,
        k_s: a.k_s,
        hfov_deg: a.hfov_deg,
        ..Default::default()
    };
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", shown(dir)))?;
    }
    // Fail before the fit when the output cannot be written.
    drop(crate::output::open_output(&a.out, &[])?);
    let pb = progress(a.landmarks as u64, "fitting");
    let cb = |done: usize, _total: usize| pb.set_position(done as u64);
    let t0 = Instant::now();
    let report = fif_gp::fit(&config, Some(&cb)).map_err(|e| e.to_string())?;
    pb.finish_and_clear();
    fif_gp::write_params(&a.out, &report.params).map_err(|e| e.to_string())?;
    crate::output::say(
        &a.out,
        &format!(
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
        ),
    )?;
    Ok(())
}
