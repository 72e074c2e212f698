//! Argument types and validators shared by the subcommands. Every numeric argument is checked
//! here, in one place, against a documented range; a bad value is one clap error naming the
//! option and the value.

use std::path::PathBuf;

use clap::Args;
use fif_core::limits::{MAX_COORDINATE, check_box, check_sigma};
use fif_core::{AllLandmarks, DistanceRange, LandmarkSelector, Lattice};

use crate::util::CliResult;

/// Parses `x,y,z`: three finite numbers within the coordinate bound.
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
        fif_core::limits::check_coordinate(&format!("'{p}' in '{s}'"), v)
            .map_err(|e| e.to_string())?;
        *o = v;
    }
    Ok(out)
}

/// Parses the bearing noise sigma (finite, within [`fif_core::limits::SIGMA_MIN`] ..
/// [`fif_core::limits::SIGMA_MAX`]).
pub fn parse_sigma(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    check_sigma(v).map_err(|e| e.to_string())
}

/// Parses a distance in metres: finite, `>= 0`, within the coordinate bound.
pub fn parse_distance(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if !(v.is_finite() && (0.0..=2.0 * MAX_COORDINATE).contains(&v)) {
        return Err(format!(
            "'{s}' must be a finite distance in [0, {:e}] m",
            2.0 * MAX_COORDINATE
        ));
    }
    Ok(v)
}

/// A parser for an integer count in `lo..=hi`.
pub fn count_in(lo: u64, hi: u64) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(lo..=hi)
}

/// A parser for a finite float in the open or closed range given.
pub fn float_in(
    lo: f64,
    hi: f64,
    open_lo: bool,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |s: &str| {
        let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
        let ok = v.is_finite() && if open_lo { v > lo } else { v >= lo } && v <= hi;
        if ok {
            Ok(v)
        } else {
            let l = if open_lo { "(" } else { "[" };
            Err(format!("'{s}' must be in {l}{lo}, {hi}]"))
        }
    }
}

/// Distance-range options shared by `build` and `eval`.
#[derive(Args, Clone, Debug)]
pub struct RangeArgs {
    /// Admit only landmarks at least this far from the camera position (m).
    #[arg(long, value_parser = parse_distance)]
    pub range_min: Option<f64>,
    /// Admit only landmarks at most this far from the camera position (m).
    #[arg(long, value_parser = parse_distance)]
    pub range_max: Option<f64>,
}

impl RangeArgs {
    /// The position-only predicate these options ask for.
    pub fn selector(&self) -> CliResult<Box<dyn LandmarkSelector>> {
        match (self.range_min, self.range_max) {
            (None, None) => Ok(Box::new(AllLandmarks)),
            (lo, hi) => {
                let (min, max) = (lo.unwrap_or(0.0), hi.unwrap_or(f64::INFINITY));
                if max < min {
                    return Err(format!(
                        "--range-min {min} / --range-max {max}: need min <= max"
                    ));
                }
                Ok(Box::new(DistanceRange { min, max }))
            }
        }
    }
}

/// The camera and GP parameter files shared by the subcommands that build models.
#[derive(Args, Clone, Debug, Default)]
pub struct ModelFiles {
    /// Camera JSON `{"fx","fy","cx","cy","width","height"}` (default: 320,320,320,240,640x480).
    #[arg(long)]
    pub camera: Option<PathBuf>,
    /// GP hyperparameter JSON (gp models only; default: the shipped file for N_s).
    #[arg(long)]
    pub gp_params: Option<PathBuf>,
}

/// A box `--min x,y,z --max x,y,z`, checked by the one box validator
/// ([`fif_core::limits::check_box`]).
pub fn checked_box(min: [f64; 3], max: [f64; 3]) -> CliResult<([f64; 3], [f64; 3])> {
    check_box(min, max).map_err(|e| format!("--min/--max: {e}"))?;
    Ok((min, max))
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
    #[arg(long, value_parser = float_in(0.0, 2.0 * MAX_COORDINATE, true))]
    pub res: Option<f64>,
}

impl BoxArgs {
    /// The lattice, when all three options are given.
    pub fn lattice(&self) -> CliResult<Option<Lattice>> {
        match (self.min, self.max, self.res) {
            (None, None, None) => Ok(None),
            (Some(a), Some(b), Some(r)) => {
                checked_box(a, b)?;
                Lattice::new(a, b, r)
                    .map(Some)
                    .map_err(|e| format!("--min/--max/--res: {e}"))
            }
            _ => Err("--min, --max and --res go together".into()),
        }
    }
}
