//! The numeric domain of the map: the bounds inside which every factor, FIM and metric the
//! crate computes is finite, and the memory checks made before anything large is allocated.
//!
//! The policy (also stated in the README, "What bad input gets"):
//! - **Coordinates** of landmarks, poses and boxes must be finite with `|x| <=`
//!   [`MAX_COORDINATE`] (1000 km); larger ones are refused, never clamped.
//! - **Landmarks closer than** [`MIN_LANDMARK_DISTANCE`] (1 um) to the camera or lattice point
//!   contribute nothing: the bearing of such a landmark is undefined at f64 precision (its FIM
//!   grows as `1/d^2` and overflows near 1e-154 m). The authors' exact camera cut at `z > 0.05 m`;
//!   ours is only this numerical guard (a depth cut is a predicate).
//! - **Sigma** (the bearing noise of eq. `fim_gaussian`) must lie in [[`SIGMA_MIN`], [`SIGMA_MAX`]].
//! - **Sizes**: a lattice has at most [`MAX_POINTS_PER_AXIS`] points per axis, a GP at most
//!   [`MAX_GP_SAMPLES`] axes, and an allocation that an argument controls is checked against a
//!   memory budget ([`check_bytes`]) before it is made.
//!
//! Inside these bounds a result can still overflow for absurd combinations (a million landmarks
//! a micrometre away at sigma 1e-6); every build and query result is checked to be finite, and a
//! non-finite one is an error ([`crate::FifError::NotFinite`]), never a number.

use crate::error::{FifError, Result};
use crate::{Point3, Vector3};

/// Largest accepted absolute coordinate (m).
pub const MAX_COORDINATE: f64 = 1e6;
/// Landmarks closer than this to the camera (or lattice point) are skipped (m).
pub const MIN_LANDMARK_DISTANCE: f64 = 1e-6;
/// [`MIN_LANDMARK_DISTANCE`] squared.
pub const MIN_LANDMARK_DISTANCE_SQUARED: f64 = MIN_LANDMARK_DISTANCE * MIN_LANDMARK_DISTANCE;
/// Smallest accepted bearing noise sigma.
pub const SIGMA_MIN: f64 = 1e-6;
/// Largest accepted bearing noise sigma.
pub const SIGMA_MAX: f64 = 1e3;
/// Most lattice points along one axis.
pub const MAX_POINTS_PER_AXIS: usize = 1 << 24;
/// Most GP sample axes `N_s` (the kernel matrix is `N_s^2` numbers; the paper uses <= 150).
pub const MAX_GP_SAMPLES: usize = 2000;

/// Checks that a coordinate is finite and within [`MAX_COORDINATE`]; `what` names it.
pub fn check_coordinate(what: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(FifError::NotFinite {
            what: what.into(),
            value,
        });
    }
    if value.abs() > MAX_COORDINATE {
        return Err(FifError::InvalidParameter {
            what: what.into(),
            value: value.to_string(),
            why: format!("|coordinate| must be <= {MAX_COORDINATE:e} m"),
        });
    }
    Ok(value)
}

/// Checks a position's three coordinates; `what` names it (`"pose 3 position"`).
pub fn check_position(what: &str, p: &Vector3) -> Result<()> {
    for (a, name) in ["x", "y", "z"].iter().enumerate() {
        check_coordinate(&format!("{what} {name}"), p[a])?;
    }
    Ok(())
}

/// A non-empty landmark set with every coordinate finite and within [`MAX_COORDINATE`].
pub fn check_landmarks(landmarks: &[Point3]) -> Result<()> {
    if landmarks.is_empty() {
        return Err(FifError::EmptyLandmarks);
    }
    for (i, p) in landmarks.iter().enumerate() {
        check_position(&format!("landmark {i}"), &p.coords)?;
    }
    Ok(())
}

/// An axis-aligned box: finite, within [`MAX_COORDINATE`], `min <= max` on every axis.
pub fn check_box(min: [f64; 3], max: [f64; 3]) -> Result<()> {
    for a in 0..3 {
        check_coordinate(&format!("box min axis {a}"), min[a])?;
        check_coordinate(&format!("box max axis {a}"), max[a])?;
        if min[a] > max[a] {
            return Err(FifError::InvalidParameter {
                what: format!("box axis {a}"),
                value: format!("[{}, {}]", min[a], max[a]),
                why: "min must be <= max".into(),
            });
        }
    }
    Ok(())
}

/// Checks the bearing noise sigma is within [[`SIGMA_MIN`], [`SIGMA_MAX`]].
pub fn check_sigma(sigma: f64) -> Result<f64> {
    if !(sigma.is_finite() && (SIGMA_MIN..=SIGMA_MAX).contains(&sigma)) {
        return Err(FifError::InvalidParameter {
            what: "sigma".into(),
            value: sigma.to_string(),
            why: format!("must be finite and in [{SIGMA_MIN:e}, {SIGMA_MAX:e}]"),
        });
    }
    Ok(sigma)
}

/// Whether a landmark at squared distance `d2` from the camera contributes (see
/// [`MIN_LANDMARK_DISTANCE`]).
#[inline(always)]
pub fn far_enough(d2: f64) -> bool {
    d2 >= MIN_LANDMARK_DISTANCE_SQUARED
}

/// `count * each` bytes, refused when the product overflows or exceeds `budget` (when given).
/// `what` names the allocation in the error.
pub fn check_bytes(what: &str, count: usize, each: usize, budget: Option<usize>) -> Result<usize> {
    let bytes = count
        .checked_mul(each)
        .ok_or_else(|| FifError::MemoryBudget {
            what: what.into(),
            bytes: format!("{count} x {each} (overflows)"),
            budget: budget.map_or("none".into(), |b| b.to_string()),
        })?;
    if let Some(b) = budget
        && bytes > b
    {
        return Err(FifError::MemoryBudget {
            what: what.into(),
            bytes: bytes.to_string(),
            budget: b.to_string(),
        });
    }
    Ok(bytes)
}

/// An empty vector with room for `n` values, allocated fallibly: an allocation failure is an
/// error naming `what` ([`FifError::OutOfMemory`]), not an abort.
pub fn try_with_capacity<T>(what: &str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| FifError::OutOfMemory {
        what: what.into(),
        bytes: n.saturating_mul(std::mem::size_of::<T>()),
    })?;
    Ok(v)
}

/// `n` default values, the allocation fallible ([`try_with_capacity`]).
pub fn try_vec<T: Clone + Default>(what: &str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| FifError::OutOfMemory {
        what: what.into(),
        bytes: n.saturating_mul(std::mem::size_of::<T>()),
    })?;
    v.resize(n, T::default());
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_refuse_what_they_say() {
        assert!(check_coordinate("x", 1e6).is_ok());
        assert!(check_coordinate("x", 1.0000001e6).is_err());
        assert!(check_coordinate("x", f64::NAN).is_err());
        assert!(check_sigma(1e-6).is_ok() && check_sigma(1e3).is_ok());
        for s in [0.0, -1.0, 1e-170, f64::INFINITY, f64::NAN, 1e4] {
            assert!(check_sigma(s).is_err(), "{s}");
        }
        assert!(check_box([0.0; 3], [0.0; 3]).is_ok());
        assert!(check_box([1.0, 0.0, 0.0], [0.0; 3]).is_err());
        assert!(check_bytes("x", usize::MAX, 2, None).is_err());
        assert!(check_bytes("x", 10, 8, Some(79)).is_err());
        assert_eq!(check_bytes("x", 10, 8, Some(80)).unwrap(), 80);
        assert!(!far_enough(1e-320) && far_enough(1e-12));
    }

    #[test]
    fn try_vec_refuses_an_impossible_allocation() {
        assert!(try_vec::<f64>("huge", usize::MAX / 8).is_err());
        let e = try_with_capacity::<f64>("poses of the batch", usize::MAX / 16).unwrap_err();
        assert!(
            matches!(&e, FifError::OutOfMemory { what, .. } if what == "poses of the batch"),
            "{e}"
        );
        let v = try_with_capacity::<u8>("small", 10).unwrap();
        assert!(v.is_empty() && v.capacity() >= 10);
        assert_eq!(try_vec::<f64>("small", 3).unwrap(), vec![0.0; 3]);
    }
}
