//! The precision section of the results page and the recommendation, from `summary.csv`. The
//! rules, fixed before the data (issue 15, item 3):
//! - **memory**: f32 factors take half the bytes of f64 ones (ratio within 1 % of 0.5);
//! - **accuracy**: an f32 field is accurate enough where its largest FIM error (eq.
//!   `fim_rel_diff`) and largest metric error against the f64 field stay below
//!   [`MAX_REL_ERROR`] (0.1 %, well below the fields' own approximation errors of Table
//!   `tb:sim_fim_acc`);
//! - **planning**: the f32 maps decide as the f64 ones where at most [`MAX_FLIP_SHARE`] of the
//!   collision-free states change their RRT* verdict and every optimised trajectory moves at most
//!   [`MAX_TRAJECTORY_SHIFT_M`];
//! - **recommendation** for planning maps: f32 (f32 GEMM and storage) where its accuracy and
//!   planning rules hold and its queries are at most [`MAX_QUERY_RATIO`] times the f64 ones;
//!   otherwise f32 storage after an f64 build where that meets the accuracy rule; otherwise f64.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;
use fif_report::table::format_number;

use crate::page::run_line;

/// Largest relative error of an f32 field against the f64 one that counts as accurate.
pub const MAX_REL_ERROR: f64 = 1e-3;
/// Largest share of collision-free states whose RRT* verdict may change.
pub const MAX_FLIP_SHARE: f64 = 1e-3;
/// Largest shift of an optimised trajectory (m).
pub const MAX_TRAJECTORY_SHIFT_M: f64 = 0.05;
/// Largest query time of the f32 map over the f64 one's.
pub const MAX_QUERY_RATIO: f64 = 1.1;

struct Rows {
    part: Vec<String>,
    map: Vec<String>,
    precision: Vec<String>,
    setting: Vec<String>,
    metric: Vec<String>,
    num: std::collections::BTreeMap<&'static str, Vec<f64>>,
}

const NUMS: [&str; 18] = [
    "build_s",
    "bytes",
    "reference_bytes",
    "fim_us",
    "metric_us",
    "fim_err_median",
    "fim_err_max",
    "metric_err_median",
    "metric_err_max",
    "states",
    "admitted_f64",
    "flips",
    "ratio_diff_median",
    "ratio_diff_max",
    "max_position_diff_m",
    "cost_rel_diff",
    "iterations_f64",
    "iterations_f32",
];

impl Rows {
    fn read(path: &Path) -> Result<Self, String> {
        let t = Table::read_csv(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let s = |n: &str| {
            t.str_column(n)
                .map_err(|e| format!("{}: {e}", path.display()))
        };
        let mut num = std::collections::BTreeMap::new();
        for n in NUMS {
            num.insert(
                n,
                t.f64_column(n)
                    .map_err(|e| format!("{}: {e}", path.display()))?,
            );
        }
        Ok(Self {
            part: s("part")?,
            map: s("map")?,
            precision: s("precision")?,
            setting: s("setting")?,
            metric: s("metric")?,
            num,
        })
    }

    fn v(&self, col: &str, i: usize) -> f64 {
        self.num
            .get(col)
            .and_then(|c| c.get(i))
            .copied()
            .unwrap_or(f64::NAN)
    }

    fn find(&self, part: &str, map: &str, precision: &str) -> Option<usize> {
        (0..self.part.len())
            .find(|&i| self.part[i] == part && self.map[i] == map && self.precision[i] == precision)
    }
}

fn n(v: f64) -> String {
    format_number(v, 3)
}

/// What the data say about one precision of the sim part: (every field accurate, query ratio
/// worst over the fields, memory ratio rule held).
fn judge(r: &Rows, precision: &str) -> Option<(bool, f64, bool)> {
    let mut any = false;
    let (mut accurate, mut worst, mut halved) = (true, 0.0f64, true);
    for i in 0..r.part.len() {
        if r.part[i] != "sim" || r.precision[i] != precision {
            continue;
        }
        let f64_row = r.find("sim", &r.map[i], "f64")?;
        any = true;
        let err = r.v("fim_err_max", i).max(r.v("metric_err_max", i));
        // An information field has a FIM error; a NaN maximum (a non-finite error) fails.
        let fim = r.v("fim_err_max", i);
        accurate &= r.v("metric_err_max", i) <= MAX_REL_ERROR
            && (fim.is_nan() && r.metric[i] == "trace" || fim <= MAX_REL_ERROR)
            && err.is_finite();
        worst = worst.max(r.v("metric_us", i) / r.v("metric_us", f64_row));
        halved &= (r.v("bytes", i) / r.v("bytes", f64_row) - 0.5).abs() <= 0.005;
    }
    any.then_some((accurate, worst, halved))
}

/// The section.
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from("## An f32 path, measured (issue 15)\n\n");
    let path = dir.join("precision").join("summary.csv");
    if !path.exists() {
        s.push_str("_Not run (`just precision`)._\n\n");
        return Ok(s);
    }
    let r = Rows::read(&path)?;
    s.push_str(
        "Each field of the paper's setting (1000 landmarks, 3249 lattice points, the accuracy \
         experiment's poses) built and stored in f64, built in f64 and stored in f32 \
         (`f32-storage`), and built with an f32 GEMM and stored in f32 (`f32`; chunk sums, the \
         GP's K^-1 and every query accumulate in f64). Builds on one thread (median); queries \
         trilinear, one call per pose (median us); errors against the f64 field.\n\n\
         | field | precision | build s | vs f64 | MB | metric | query us | vs f64 | FIM err median / max | metric err median / max |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for i in 0..r.part.len() {
        if r.part[i] != "sim" {
            continue;
        }
        let base = r.find("sim", &r.map[i], "f64");
        let ratio = |c: &str| base.map_or(f64::NAN, |b| r.v(c, i) / r.v(c, b));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}x | {} | {} | {} | {}x | {} / {} | {} / {} |",
            r.map[i],
            r.precision[i],
            n(r.v("build_s", i)),
            n(ratio("build_s")),
            n(r.v("bytes", i) / 1e6),
            r.metric[i],
            n(r.v("metric_us", i)),
            n(ratio("metric_us")),
            n(r.v("fim_err_median", i)),
            n(r.v("fim_err_max", i)),
            n(r.v("metric_err_median", i)),
            n(r.v("metric_err_max", i)),
        );
    }
    s.push_str(
        "\nPlanning decisions of the f32 maps (f32 GEMM and storage) in place of the f64 ones \
         (the planners' configs, world and thresholds): RRT*'s information validity at uniform \
         collision-free states, and the paper's trajectory settings optimised with either map.\n\n\
         | variant | states | admitted (f64) | verdicts changed | value/eps diff median / max | f32 build s | MB f32 / f64 |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let (mut flips_ok, mut shift_ok, mut planning_rows) = (true, true, 0);
    for i in 0..r.part.len() {
        if r.part[i] != "rrt" {
            continue;
        }
        planning_rows += 1;
        let (states, flips) = (r.v("states", i), r.v("flips", i));
        flips_ok &= flips <= MAX_FLIP_SHARE * states;
        let _ = writeln!(
            s,
            "| {} | {states:.0} | {:.0} | {flips:.0} ({} %) | {} / {} | {} | {} / {} |",
            r.map[i],
            r.v("admitted_f64", i),
            n(100.0 * flips / states),
            n(r.v("ratio_diff_median", i)),
            n(r.v("ratio_diff_max", i)),
            n(r.v("build_s", i)),
            n(r.v("bytes", i) / 1e6),
            n(r.v("reference_bytes", i) / 1e6),
        );
    }
    s.push_str(
        "\n| variant | setting | largest trajectory shift m | final cost rel. diff | iterations f64 / f32 |\n|---|---|---|---|---|\n",
    );
    for i in 0..r.part.len() {
        if r.part[i] != "trajopt" {
            continue;
        }
        let shift = r.v("max_position_diff_m", i);
        shift_ok &= shift <= MAX_TRAJECTORY_SHIFT_M;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.0} / {:.0} |",
            r.map[i],
            r.setting[i],
            n(shift),
            n(r.v("cost_rel_diff", i)),
            r.v("iterations_f64", i),
            r.v("iterations_f32", i),
        );
    }
    let full = judge(&r, "f32");
    let storage = judge(&r, "f32-storage");
    let _ = writeln!(
        s,
        "\nRules (fixed before the run): f32 halves the memory (within 1 %); an f32 field is \
         accurate where its largest FIM and metric errors stay below {} %; the f32 maps decide as \
         the f64 ones where at most {} % of the states change verdict and no trajectory moves more \
         than {} m; f32 is recommended where those hold and its queries take at most {}x the f64 \
         ones.\n",
        100.0 * MAX_REL_ERROR,
        100.0 * MAX_FLIP_SHARE,
        MAX_TRAJECTORY_SHIFT_M,
        MAX_QUERY_RATIO
    );
    for (name, j) in [("f32", full), ("f32-storage", storage)] {
        if let Some((acc, worst, halved)) = j {
            let _ = writeln!(
                s,
                "- `{name}`: memory halved: **{}**; accurate: **{}**; slowest query {}x f64.",
                if halved { "yes" } else { "no" },
                if acc { "yes" } else { "no" },
                n(worst)
            );
        }
    }
    let planning_ok = planning_rows > 0 && flips_ok && shift_ok;
    let _ = writeln!(
        s,
        "- planning decisions unchanged by the f32 maps: **{}**.\n",
        if planning_rows == 0 {
            "not run"
        } else if planning_ok {
            "yes"
        } else {
            "no"
        }
    );
    let rec = match (full, storage) {
        (Some((true, w, true)), _) if planning_ok && w <= MAX_QUERY_RATIO => {
            "f32 (f32 GEMM and storage): half the memory, the same planning decisions"
        }
        (_, Some((true, w, true))) if w <= MAX_QUERY_RATIO => {
            "f32 storage after an f64 build (the f32 GEMM fails a rule above)"
        }
        _ => "f64 (no f32 variant meets every rule above)",
    };
    let _ = writeln!(s, "**Recommended default for planning maps: {rec}.**\n");
    s.push_str(&run_line(dir, "precision"));
    s.push_str("\n\n");
    Ok(s)
}
