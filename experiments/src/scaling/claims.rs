//! The scaling section of the results page. The rules, fixed before the data (issue 15):
//! - a field query costs the same whatever the landmark count (Sec. V-A): for every field and
//!   query (random poses, one call per pose), the largest time over the landmark sweep is at
//!   most 2x the smallest;
//! - a point-cloud query is linear in the landmark count: the fitted log-log slope of each of
//!   its queries lies in [0.8, 1.2];
//! - the build is the price, linear in both sizes: each field's fitted slope of build time on
//!   landmark count and on lattice points lies in [0.8, 1.2].

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;
use fif_report::table::format_number;

use crate::page::{Checks, run_line};

/// Largest allowed max/min ratio of a field's query time over the landmark sweep.
pub const FLAT_WITHIN: f64 = 2.0;
/// The range a linear cost's fitted log-log slope must fall in.
pub const LINEAR_SLOPE: (f64, f64) = (0.8, 1.2);

fn read(dir: &Path, stem: &str) -> Option<Table> {
    Table::read_csv(&dir.join("scaling").join(format!("{stem}.csv"))).ok()
}

fn col(t: &Table, name: &str) -> Result<Vec<f64>, String> {
    t.f64_column(name).map_err(|e| e.to_string())
}

fn text(t: &Table, name: &str) -> Result<Vec<String>, String> {
    t.str_column(name).map_err(|e| e.to_string())
}

fn linear(slope: f64) -> bool {
    (LINEAR_SLOPE.0..=LINEAR_SLOPE.1).contains(&slope)
}

/// The query rules over `summary.csv`.
fn query_rules(t: &Table, s: &mut String) -> Result<(), String> {
    let f = |v: f64| format_number(v, 2);
    let (maps, metrics, ats) = (text(t, "map")?, text(t, "metric")?, text(t, "at")?);
    let (poses, modes, cross) = (text(t, "poses")?, text(t, "mode")?, text(t, "crossover")?);
    let (lo, hi) = (col(t, "landmarks_min")?, col(t, "landmarks_max")?);
    let (t0, tp, t1) = (
        col(t, "us_at_min")?,
        col(t, "us_at_paper")?,
        col(t, "us_at_max")?,
    );
    let (ratio, slope) = (col(t, "max_over_min")?, col(t, "slope")?);
    let keep: Vec<usize> = (0..maps.len())
        .filter(|&i| poses[i] == "random" && modes[i] == "single")
        .collect();
    let Some(&first) = keep.first() else {
        s.push_str("No query series in the data.\n\n");
        return Ok(());
    };
    let _ = writeln!(
        s,
        "Time per query (us, random poses, one call per pose) over {} to {} landmarks:\n\n\
         | map | query | at min | at 1000 | at max | max/min | log-log slope | faster than PC from |\n|---|---|---|---|---|---|---|---|",
        lo[first], hi[first]
    );
    let (mut flat, mut pc_linear) = (Checks::default(), Checks::default());
    for &i in &keep {
        let _ = writeln!(
            s,
            "| {} | {} ({}) | {} | {} | {} | {} | {} | {} |",
            maps[i],
            metrics[i],
            ats[i],
            f(t0[i]),
            f(tp[i]),
            f(t1[i]),
            f(ratio[i]),
            f(slope[i]),
            cross[i]
        );
        if maps[i] == "PC" {
            pc_linear.check(linear(slope[i]));
        } else {
            flat.check(ratio[i] <= FLAT_WITHIN);
        }
    }
    let _ = writeln!(
        s,
        "\nClaim: a field query costs the same whatever the landmark count. Rule: every field's max/min over the sweep <= {FLAT_WITHIN}. {}\n\n\
         Claim: a point-cloud query grows linearly with the landmark count. Rule: every PC slope in [{}, {}]. {}\n",
        flat.verdict(),
        LINEAR_SLOPE.0,
        LINEAR_SLOPE.1,
        pc_linear.verdict()
    );
    Ok(())
}

/// The build rule over `build.csv`.
fn build_rules(t: &Table, s: &mut String) -> Result<(), String> {
    let f = |v: f64| format_number(v, 2);
    let maps = text(t, "map")?;
    let (sl, sp) = (col(t, "slope_landmarks")?, col(t, "slope_lattice")?);
    let (secs, mb, ns) = (
        col(t, "build_s_at_paper")?,
        col(t, "mb_at_paper")?,
        col(t, "ns_per_point_landmark")?,
    );
    let (built, refused) = (
        col(t, "largest_lattice_built")?,
        col(t, "smallest_lattice_refused")?,
    );
    s.push_str("Build cost per field:\n\n| map | slope vs landmarks | slope vs lattice points | build at the paper's point (s) | memory there (MB) | ns per point and landmark | largest lattice built | smallest refused by the budget |\n|---|---|---|---|---|---|---|---|\n");
    let mut linear_builds = Checks::default();
    for i in 0..maps.len() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            maps[i],
            f(sl[i]),
            f(sp[i]),
            f(secs[i]),
            f(mb[i]),
            f(ns[i]),
            built[i],
            if refused[i] > 0.0 {
                refused[i].to_string()
            } else {
                "-".into()
            }
        );
        linear_builds.check(linear(sl[i]) && (sp[i].is_nan() || linear(sp[i])));
    }
    let _ = writeln!(
        s,
        "\nClaim: the build is the price, linear in the landmarks and in the lattice points. Rule: every slope in [{}, {}]. {}\n",
        LINEAR_SLOPE.0,
        LINEAR_SLOPE.1,
        linear_builds.verdict()
    );
    Ok(())
}

/// The results-page section of `scaling`, from `dir/scaling/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from("## How the cost grows (scaling study)\n\n");
    let (Some(summary), Some(build)) = (read(dir, "summary"), read(dir, "build")) else {
        s.push_str("Not run yet (`just scaling`).\n\n");
        return Ok(s);
    };
    s.push_str("Figures: `figures/scaling_query.png` (time per query vs landmarks), `figures/scaling_build.png` (build time and memory vs landmarks and lattice points). Full tables: `results/scaling/table.md`.\n\n");
    query_rules(&summary, &mut s)?;
    build_rules(&build, &mut s)?;
    s.push_str(&run_line(dir, "scaling"));
    s.push_str("\n\n");
    Ok(s)
}
