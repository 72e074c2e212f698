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

/// The camera and visibility model that `spec` and `files` ask for (`None` for `pc`). Refuses
/// (in `fif_core::ModelSpec::visibility`, as every front end) what would otherwise be silently
/// ignored: `--gp-params` with a model other than `gp`, and a `--camera` whose half FoV differs
/// from the GP parameters' `hfov_deg`.
pub fn resolve_model(
    spec: &ModelSpec,
    files: &ModelFiles,
) -> CliResult<(PinholeCamera, Option<VisibilityModel>)> {
    let camera = load_camera(files.camera.as_deref())?;
    let gp = load_gp_params(files.gp_params.as_deref())?;
    let given = files.camera.as_ref().map(|_| &camera);
    let model = spec.visibility(given, gp.as_ref()).map_err(|e| {
        let camera_part = match &files.camera {
            Some(c) if matches!(e, fif_core::FifError::InvalidParameter { ref what, .. } if what.starts_with("camera")) => {
                format!("--camera {}: ", c.display())
            }
            _ => String::new(),
        };
        match &files.gp_params {
            Some(p) => format!("{camera_part}--model {spec} with --gp-params {}: {e}", p.display()),
            None => format!("{camera_part}--model {spec}: {e}"),
        }
    })?;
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
