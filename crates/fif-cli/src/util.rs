//! Shared CLI helpers: camera and GP files, the model a spec names, progress bars.

use std::path::Path;
use std::time::Duration;

use fif_core::{GpParams, ModelSpec, PinholeCamera, VisibilityModel};
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::ModelFiles;

/// CLI results carry one-line messages.
pub type CliResult<T> = Result<T, String>;

/// Reads a camera JSON `{"fx","fy","cx","cy","width","height"}` (unknown keys refused), or the
/// default camera.
pub fn load_camera(path: Option<&Path>) -> CliResult<PinholeCamera> {
    let Some(path) = path else {
        return Ok(PinholeCamera::default());
    };
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let cam: PinholeCamera = serde_json::from_str(&text)
        .map_err(|e| format!("{}: bad camera file: {e}", path.display()))?;
    cam.validate()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(cam)
}

/// Reads a GP parameter file, if given.
pub fn load_gp_params(path: Option<&Path>) -> CliResult<Option<GpParams>> {
    let Some(path) = path else { return Ok(None) };
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    GpParams::from_json(&text, &path.display().to_string())
        .map(Some)
        .map_err(|e| e.to_string())
}

/// Largest difference (deg) between the camera's half FoV and a GP's `hfov_deg`.
pub const GP_FOV_TOLERANCE_DEG: f64 = 0.01;

/// The camera and visibility model that `spec` and `files` ask for (`None` for `pc`). Refuses
/// what would otherwise be silently ignored: `--gp-params` with a model other than `gp`, and a
/// camera whose half FoV differs from the GP parameters' `hfov_deg` (the GP's visibility is fitted
/// for one FoV; it would not follow the camera).
pub fn resolve_model(
    spec: &ModelSpec,
    files: &ModelFiles,
) -> CliResult<(PinholeCamera, Option<VisibilityModel>)> {
    let camera = load_camera(files.camera.as_deref())?;
    let is_gp = matches!(spec, ModelSpec::Gp { .. });
    if files.gp_params.is_some() && !is_gp {
        return Err(format!(
            "--gp-params applies to gp models only, not --model {spec}"
        ));
    }
    let gp = load_gp_params(files.gp_params.as_deref())?;
    let model = spec
        .visibility(&camera, gp.as_ref())
        .map_err(|e| match &files.gp_params {
            Some(p) => format!("--model {spec} with --gp-params {}: {e}", p.display()),
            None => format!("--model {spec}: {e}"),
        })?;
    if let Some(VisibilityModel::Gp(g)) = &model
        && let Some(cam_path) = &files.camera
    {
        let cam_deg = camera.half_hfov().to_degrees();
        let gp_deg = g.params().hfov_deg;
        if (cam_deg - gp_deg).abs() > GP_FOV_TOLERANCE_DEG {
            return Err(format!(
                "--camera {}: its half FoV atan(cx/fx) is {cam_deg:.4} deg, but the GP parameters of --model {spec} are fitted for hfov_deg {gp_deg} (the GP visibility does not follow the camera); fit parameters for this camera with `fif fit-gp --samples N --hfov-deg {cam_deg:.4} --out gp.json` and pass --gp-params gp.json",
                cam_path.display()
            ));
        }
    }
    Ok((camera, model))
}

/// A progress bar on stderr (drawn only on a terminal).
pub fn progress(total: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(total);
    pb.set_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} ({eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb.enable_steady_tick(Duration::from_millis(200));
    pb
}

/// `path` as given, for messages.
pub fn shown(p: &Path) -> String {
    p.display().to_string()
}
