//! The summaries: per query series of the landmark sweep, its range, the ratio of its largest to
//! its smallest time, its fitted log-log slope and where it crosses the point cloud; per map, the
//! fitted slopes of the build against the landmark count and the lattice size.

use serde::{Deserialize, Serialize};

use super::run::Row;

/// One query series (map, metric, at, pose set, mode) of the landmark sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// The map.
    pub map: String,
    /// `fim`, `det` or `trace`.
    pub metric: String,
    /// `nearest`, `trilinear` or `exact`.
    pub at: String,
    /// `random` or `trajectory`.
    pub poses: String,
    /// `single` or `batched`.
    pub mode: String,
    /// Smallest landmark count.
    pub landmarks_min: u64,
    /// Largest landmark count.
    pub landmarks_max: u64,
    /// Time per pose at the smallest count (us).
    pub us_at_min: f64,
    /// Time per pose at the paper's 1000 landmarks (NaN when not swept).
    pub us_at_paper: f64,
    /// Time per pose at the largest count (us).
    pub us_at_max: f64,
    /// Largest over smallest time over the sweep.
    pub max_over_min: f64,
    /// Least-squares slope of log time on log landmark count.
    pub slope: f64,
    /// Landmark count from which this field answers faster than the point cloud (log-log
    /// interpolated between the two swept counts around the crossing; NaN: see `crossover`).
    pub crossover_landmarks: f64,
    /// The crossover as text: a count, `< first count` (faster throughout), `> last count`
    /// (never faster), `-` for the point cloud.
    pub crossover: String,
}

/// One map's build costs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuildRow {
    /// The map.
    pub map: String,
    /// Slope of log build time on log landmark count (landmark sweep).
    pub slope_landmarks: f64,
    /// Slope of log build time on log lattice points (lattice sweep).
    pub slope_lattice: f64,
    /// Build time at the paper's operating point (1000 landmarks, 3249 points; s).
    pub build_s_at_paper: f64,
    /// Memory at the paper's operating point (MB).
    pub mb_at_paper: f64,
    /// Build time per lattice point and landmark at the paper's operating point (ns).
    pub ns_per_point_landmark: f64,
    /// The largest lattice built within the memory budget (points).
    pub largest_lattice_built: u64,
    /// The smallest lattice the budget refused (points; 0 when none was refused).
    pub smallest_lattice_refused: u64,
}

/// The paper's operating point: landmarks, lattice points.
pub const PAPER_POINT: (u64, u64) = (1000, 3249);

/// Least-squares slope of `ln y` on `ln x` over the positive finite points (NaN below two).
pub fn loglog_slope(points: &[(f64, f64)]) -> f64 {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if p.len() < 2 {
        return f64::NAN;
    }
    let n = p.len() as f64;
    let (mx, my) = (
        p.iter().map(|q| q.0).sum::<f64>() / n,
        p.iter().map(|q| q.1).sum::<f64>() / n,
    );
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    if sxx > 0.0 { sxy / sxx } else { f64::NAN }
}

/// Where `field` (count, time) becomes faster than `pc` at the same counts: the count, log-log
/// interpolated where the ratio crosses 1, and its text.
pub fn crossover(pc: &[(f64, f64)], field: &[(f64, f64)]) -> (f64, String) {
    let ratio: Vec<(f64, f64)> = field
        .iter()
        .filter_map(|&(n, t)| {
            pc.iter()
                .find(|q| q.0 == n)
                .map(|q| (n, (q.1 / t).ln()))
                .filter(|r| r.1.is_finite())
        })
        .collect();
    let Some(&(first, r0)) = ratio.first() else {
        return (f64::NAN, "-".into());
    };
    if r0 >= 0.0 {
        return (f64::NAN, format!("< {first}"));
    }
    for w in ratio.windows(2) {
        let ((n0, a), (n1, b)) = (w[0], w[1]);
        if a < 0.0 && b >= 0.0 {
            let s = a / (a - b);
            let n = (n0.ln() + s * (n1.ln() - n0.ln())).exp();
            return (n, format!("{n:.0}"));
        }
    }
    let last = ratio.last().map_or(first, |r| r.0);
    (f64::NAN, format!("> {last}"))
}

fn series<'a>(rows: &'a [Row], like: &Row) -> Vec<&'a Row> {
    rows.iter()
        .filter(|r| {
            r.sweep == "landmarks"
                && r.stage == "query"
                && r.map == like.map
                && r.metric == like.metric
                && r.at == like.at
                && r.poses == like.poses
                && r.mode == like.mode
        })
        .collect()
}

fn points(rows: &[&Row]) -> Vec<(f64, f64)> {
    rows.iter()
        .map(|r| (r.landmarks as f64, r.median_us))
        .collect()
}

/// The query summary of the landmark sweep, one row per series, in row order.
pub fn summary(rows: &[Row]) -> Vec<SummaryRow> {
    let mut out: Vec<SummaryRow> = Vec::new();
    for r in rows
        .iter()
        .filter(|r| r.sweep == "landmarks" && r.stage == "query")
    {
        let seen = out.iter().any(|s| {
            s.map == r.map
                && s.metric == r.metric
                && s.at == r.at
                && s.poses == r.poses
                && s.mode == r.mode
        });
        if seen {
            continue;
        }
        let mut ser = series(rows, r);
        ser.sort_by_key(|q| q.landmarks);
        let pts = points(&ser);
        let (first, last) = (ser[0], ser[ser.len() - 1]);
        let times: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let (lo, hi) = times
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &t| (a.min(t), b.max(t)));
        let pc_like = Row {
            map: "PC".into(),
            at: "exact".into(),
            ..r.clone()
        };
        let (cross_n, cross) = if r.map == "PC" {
            (f64::NAN, "-".to_string())
        } else {
            crossover(&points(&series(rows, &pc_like)), &pts)
        };
        out.push(SummaryRow {
            map: r.map.clone(),
            metric: r.metric.clone(),
            at: r.at.clone(),
            poses: r.poses.clone(),
            mode: r.mode.clone(),
            landmarks_min: first.landmarks,
            landmarks_max: last.landmarks,
            us_at_min: first.median_us,
            us_at_paper: ser
                .iter()
                .find(|q| q.landmarks == PAPER_POINT.0)
                .map_or(f64::NAN, |q| q.median_us),
            us_at_max: last.median_us,
            max_over_min: hi / lo,
            slope: loglog_slope(&pts),
            crossover_landmarks: cross_n,
            crossover: cross,
        });
    }
    out
}

fn builds<'a>(rows: &'a [Row], map: &'a str, sweep: &'a str) -> impl Iterator<Item = &'a Row> {
    rows.iter()
        .filter(move |r| r.map == map && r.sweep == sweep && r.stage == "build")
}

/// The build summary, one row per field map.
pub fn build_summary(rows: &[Row]) -> Vec<BuildRow> {
    let mut maps: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| r.stage == "build" && r.map != "PC") {
        if !maps.contains(&r.map.as_str()) {
            maps.push(&r.map);
        }
    }
    maps.into_iter()
        .map(|m| {
            let ok = |r: &&Row| r.status == "ok";
            let lm: Vec<(f64, f64)> = builds(rows, m, "landmarks")
                .filter(ok)
                .map(|r| (r.landmarks as f64, r.median_us))
                .collect();
            let lat: Vec<(f64, f64)> = builds(rows, m, "lattice")
                .filter(ok)
                .map(|r| (r.lattice_points as f64, r.median_us))
                .collect();
            let paper = rows.iter().find(|r| {
                r.map == m
                    && r.stage == "build"
                    && r.status == "ok"
                    && (r.landmarks, r.lattice_points) == PAPER_POINT
            });
            let (secs, bytes) =
                paper.map_or((f64::NAN, f64::NAN), |r| (r.median_us / 1e6, r.bytes));
            BuildRow {
                map: m.to_string(),
                slope_landmarks: loglog_slope(&lm),
                slope_lattice: loglog_slope(&lat),
                build_s_at_paper: secs,
                mb_at_paper: bytes / 1e6,
                ns_per_point_landmark: secs * 1e9 / (PAPER_POINT.0 * PAPER_POINT.1) as f64,
                largest_lattice_built: builds(rows, m, "lattice")
                    .filter(ok)
                    .map(|r| r.lattice_points)
                    .max()
                    .unwrap_or(0),
                smallest_lattice_refused: builds(rows, m, "lattice")
                    .filter(|r| r.status != "ok")
                    .map(|r| r.lattice_points)
                    .min()
                    .unwrap_or(0),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_of_a_power_law_is_its_exponent() {
        let p: Vec<(f64, f64)> = [1e2, 1e3, 1e4].iter().map(|&x| (x, 3.0 * x)).collect();
        assert!((loglog_slope(&p) - 1.0).abs() < 1e-12);
        let flat: Vec<(f64, f64)> = [1e2, 1e3].iter().map(|&x| (x, 5.0)).collect();
        assert!(loglog_slope(&flat).abs() < 1e-12);
        assert!(loglog_slope(&[(1.0, 1.0)]).is_nan());
    }

    #[test]
    fn the_crossover_is_interpolated_between_the_counts_around_it() {
        // PC t = n / 100 us; a field at 5 us: equal at n = 500.
        let pc: Vec<(f64, f64)> = [100.0, 1000.0, 10000.0]
            .iter()
            .map(|&n| (n, n / 100.0))
            .collect();
        let field: Vec<(f64, f64)> = pc.iter().map(|p| (p.0, 5.0)).collect();
        let (n, text) = crossover(&pc, &field);
        assert!((n - 500.0).abs() < 1e-6, "{n}");
        assert_eq!(text, "500");
        let fast: Vec<(f64, f64)> = pc.iter().map(|p| (p.0, 0.5)).collect();
        assert_eq!(crossover(&pc, &fast).1, "< 100");
        let slow: Vec<(f64, f64)> = pc.iter().map(|p| (p.0, 500.0)).collect();
        assert_eq!(crossover(&pc, &slow).1, "> 10000");
    }
}
