//! Axis ranges computed from the data a figure draws, and tick labels.
//!
//! Every figure takes its axis ranges from here, so a test can check them against the data:
//! the axis contains every drawn value and exceeds the data by at most [`MAX_EXCESS`] of its
//! span on each side (a chart whose data hugs one edge of a far too wide axis is a defect).

/// Padding added on each side of a padded axis, as a fraction of the data span.
pub const PAD: f64 = 0.05;

/// The most an axis may extend beyond its data on one side, as a fraction of the data span
/// (checked by [`fits`]; a little more than [`PAD`]).
pub const MAX_EXCESS: f64 = 0.08;

/// The smallest and largest finite value, or `None` when there is none.
pub fn data_range(values: impl IntoIterator<Item = f64>) -> Option<[f64; 2]> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some([v, v]),
            Some([lo, hi]) => Some([lo.min(v), hi.max(v)]),
        })
}

/// `range` widened by `pad` of its span on each side; a single value gets a span of 10 % of
/// its magnitude (1 for 0); no data gives `[0, 1]`.
pub fn padded(range: Option<[f64; 2]>, pad: f64) -> [f64; 2] {
    match range {
        None => [0.0, 1.0],
        Some([lo, hi]) if hi > lo => {
            let p = (hi - lo) * pad;
            [lo - p, hi + p]
        }
        Some([v, _]) => {
            let h = if v == 0.0 { 0.5 } else { 0.05 * v.abs() };
            [v - h, v + h]
        }
    }
}

/// Whether `axis` contains `data` and exceeds it by at most [`MAX_EXCESS`] of the data span on
/// each side (a degenerate data range may have any axis that contains it).
pub fn fits(axis: [f64; 2], data: Option<[f64; 2]>) -> bool {
    let Some([lo, hi]) = data else {
        return true;
    };
    if axis[0] > lo || axis[1] < hi {
        return false;
    }
    let span = hi - lo;
    if span <= 0.0 {
        return true;
    }
    let tol = MAX_EXCESS * span + 1e-12 * hi.abs().max(lo.abs());
    lo - axis[0] <= tol && axis[1] - hi <= tol
}

/// A tick label without trailing zeros: `180`, `0.25`, `-2.5`, and `1.2e8` / `3e-5` for very
/// large or small magnitudes.
pub fn tick_label(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let a = v.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        };
    }
    trim_zeros(&format!("{v:.3}"))
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_cover_the_data_and_no_more() {
        let d = data_range([3.0, f64::NAN, -1.0, 7.0]);
        assert_eq!(d, Some([-1.0, 7.0]));
        let axis = padded(d, PAD);
        assert!(fits(axis, d));
        // an axis running far beyond the data (the defect) and one cutting it are both refused
        assert!(!fits([-1.0, 70.0], d));
        assert!(!fits([0.0, 7.0], d));
        assert_eq!(data_range([f64::INFINITY]), None);
        assert_eq!(padded(None, PAD), [0.0, 1.0]);
        let single = padded(Some([2.0, 2.0]), PAD);
        assert!(single[0] < 2.0 && single[1] > 2.0);
    }

    #[test]
    fn tick_labels_have_no_trailing_zeros() {
        assert_eq!(tick_label(180.0), "180");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(-2.5), "-2.5");
        assert_eq!(tick_label(1e-17), "0");
        assert_eq!(tick_label(1.2e8), "1.2e8");
        assert_eq!(tick_label(3e-5), "3e-5");
    }
}
