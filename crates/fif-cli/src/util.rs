//! Shared CLI helpers: argument values, camera and GP files, progress bars.

use std::path::Path;
use std::time::Duration;

use fif_core::{GpParams, PinholeCamera};
use indicatif::{ProgressBar, ProgressStyle};

/// CLI results carry one-line messages.
pub type CliResult<T> = Result<T, String>;

/// Parses `x,y,z`.
pub fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected x,y,z, got '{s}'"));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("'{p}' in '{s}' is not a number"))?;
        if !v.is_finite() {
            return Err(format!("'{p}' in '{s}' is not finite"));
        }
        *o = v;
    }
    Ok(out)
}

/// Reads a camera JSON `{"fx","fy","cx","cy","width","height"}`, or the default camera.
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
