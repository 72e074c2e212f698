//! The summary of Table `tb:sim_fim_acc`: median and quartiles per (map, query mode), beside the
//! paper's median.

use serde::{Deserialize, Serialize};

use super::Row;

/// One line of the summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// The map.
    pub map: String,
    /// `nearest` or `trilinear`.
    pub at: String,
    /// Median difference (%).
    pub median_pct: f64,
    /// 25th percentile (%).
    pub p25_pct: f64,
    /// 75th percentile (%).
    pub p75_pct: f64,
    /// Poses.
    pub n: u64,
    /// The paper's median (nearest only; NaN where the paper has none).
    pub paper_median_pct: f64,
}

/// The summary table (`results/accuracy/summary.*`), read by the results page.
pub const SUMMARY: crate::layout::Artifact<SummaryRow> =
    crate::layout::Artifact::new("accuracy", "summary");

/// The summary of `rows`, in the order the (map, mode) groups first appear.
pub fn summary(rows: &[Row]) -> Vec<SummaryRow> {
    let mut groups: Vec<((&str, &str), Vec<f64>)> = Vec::new();
    for r in rows {
        let k = (r.map.as_str(), r.at.as_str());
        match groups.iter_mut().find(|g| g.0 == k) {
            Some(g) => g.1.push(r.rel_diff_pct),
            None => groups.push((k, vec![r.rel_diff_pct])),
        }
    }
    groups
        .into_iter()
        .map(|((map, at), diffs)| {
            let (med, p25, p75) = crate::median_iqr(&diffs);
            let paper = if at == "nearest" {
                crate::paper::sim_fim_acc(map)
            } else {
                None
            };
            SummaryRow {
                map: map.into(),
                at: at.into(),
                median_pct: med,
                p25_pct: p25,
                p75_pct: p75,
                n: diffs.len() as u64,
                paper_median_pct: paper.unwrap_or(f64::NAN),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_groups_by_map_and_mode_and_adds_the_papers_median() {
        let row = |map: &str, at: &str, pose: u64, d: f64| Row {
            map: map.into(),
            at: at.into(),
            pose,
            rel_diff_pct: d,
        };
        let rows = [
            row("G-I-70", "nearest", 0, 1.0),
            row("G-I-70", "nearest", 1, 3.0),
            row("G-I-70", "nearest", 2, 2.0),
            row("G-I-70", "trilinear", 0, 5.0),
            row("P-I-8", "nearest", 0, 7.0),
        ];
        let s = summary(&rows);
        assert_eq!(s.len(), 3);
        assert_eq!((s[0].median_pct, s[0].n), (2.0, 3));
        assert_eq!(s[0].paper_median_pct, 9.49);
        assert!(s[1].paper_median_pct.is_nan() && s[1].at == "trilinear");
        assert!(s[2].paper_median_pct.is_nan() && s[2].map == "P-I-8");
        let t = crate::harness::table::table(&s).unwrap();
        let names: Vec<String> =
            t.df.get_column_names()
                .iter()
                .map(|n| n.to_string())
                .collect();
        assert_eq!(
            names,
            [
                "map",
                "at",
                "median_pct",
                "p25_pct",
                "p75_pct",
                "n",
                "paper_median_pct"
            ]
        );
    }
}
