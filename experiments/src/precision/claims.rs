//! The precision section of the results page and the recommendation, from `summary.csv`. The
//! rules, fixed before the data (issue 15, item 3):
//! - **memory**: f32 factors take half the bytes of f64 ones (ratio within 1 % of 0.5);
//! - **accuracy**: an f32 field is accurate enough where its largest FIM error (eq.
//!   `fim_rel_diff`) and largest metric error against the f64 field stay below
//!   [`MAX_REL_ERROR`] (0.1 %, well below the fields' own approximation errors of Table
//!   `tb:sim_fim_acc`);
//! - **planning**: the f32 maps decide as the f64 ones where at most [`MAX_FLIP_SHARE`] of the
//!   collision-free states change their RRT* verdict and every optimised trajectory moves at most
//!   [`MAX_TRAJECTORY_SHIFT_M`] or [`SENSITIVITY_FACTOR`] times the optimiser's own shift under a
//!   1e-7 change of its threshold, whichever is larger;
//! - **recommendation** for planning maps: f32 (f32 GEMM and storage) where every rule holds and
//!   its queries are at most [`MAX_QUERY_RATIO`] times the f64 ones; otherwise f32 storage after
//!   an f64 build where the same holds for it; otherwise f64.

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
/// A trajectory may move this many times the optimiser's own shift under a 1e-7 change of its
/// threshold (set after the quick run showed 100-iteration trajectories moving 0.13 m under that
/// change alone; before the full run).
pub const SENSITIVITY_FACTOR: f64 = 2.0;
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

const NUMS: [&str; 19] = [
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
    "nudged_shift_m",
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
         GP's K^-1 and every query accumulate in f64). The quadratic fields (10 components, \
         accumulated as outer products) and the trace fields have no GEMM, so for them `f32` \
         builds exactly what `f32-storage` does. Builds on one thread (median); queries \
         trilinear, one call per pose (median us); errors against the f64 field.\n\n\
         | field | precision | build s | vs f64 | MB | metric | query us | vs f64 | FIM err median / max | metric err median / max |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    sim_table(&r, &mut s);
    let mut planning = rrt_table(&r, &mut s);
    trajopt_table(&r, &mut planning, &mut s);
    recommendation(&r, &planning, &mut s);
    s.push_str(&run_line(dir, "precision"));
    s.push_str("\n\n");
    Ok(s)
}

/// The simulation part: one row per field and precision.
fn sim_table(r: &Rows, s: &mut String) {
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
}

/// Per precision: (planning rows seen, every rule held).
type Planning = std::collections::BTreeMap<String, (usize, bool)>;

/// The RRT* validity part; the planning rules' state per precision.
fn rrt_table(r: &Rows, s: &mut String) -> Planning {
    s.push_str(
        "\nPlanning decisions of the f32 maps in place of the f64 ones (the planners' configs, \
         world and thresholds): RRT*'s information validity at uniform collision-free states, and \
         the paper's trajectory settings optimised with either map.\n\n\
         | variant | precision | states | admitted (f64) | verdicts changed | value/eps diff median / max | f32 build s | MB f32 / f64 |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    let mut planning = Planning::default();
    for i in 0..r.part.len() {
        if r.part[i] != "rrt" {
            continue;
        }
        let (states, flips) = (r.v("states", i), r.v("flips", i));
        let e = planning.entry(r.precision[i].clone()).or_insert((0, true));
        e.0 += 1;
        e.1 &= flips <= MAX_FLIP_SHARE * states;
        let _ = writeln!(
            s,
            "| {} | {} | {states:.0} | {:.0} | {flips:.0} ({} %) | {} / {} | {} | {} / {} |",
            r.map[i],
            r.precision[i],
            r.v("admitted_f64", i),
            n(100.0 * flips / states),
            n(r.v("ratio_diff_median", i)),
            n(r.v("ratio_diff_max", i)),
            n(r.v("build_s", i)),
            n(r.v("bytes", i) / 1e6),
            n(r.v("reference_bytes", i) / 1e6),
        );
    }
    planning
}

/// The trajectory part, folding its rule into `planning`.
fn trajopt_table(r: &Rows, planning: &mut Planning, s: &mut String) {
    s.push_str(
        "\nThe column `with eps x (1 + 1e-7)` is the optimiser's own sensitivity: the largest shift \
         of the f64 trajectory when only its threshold moves by 1e-7 (relative), a change of the \
         size of f32 rounding.\n\n\
         | variant | precision | setting | largest trajectory shift m | with eps x (1 + 1e-7) m | final cost rel. diff | iterations f64 / f32 |\n|---|---|---|---|---|---|---|\n",
    );
    for i in 0..r.part.len() {
        if r.part[i] != "trajopt" {
            continue;
        }
        let shift = r.v("max_position_diff_m", i);
        if let Some(e) = planning.get_mut(&r.precision[i]) {
            e.1 &=
                shift <= MAX_TRAJECTORY_SHIFT_M.max(SENSITIVITY_FACTOR * r.v("nudged_shift_m", i));
        }
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.0} / {:.0} |",
            r.map[i],
            r.precision[i],
            r.setting[i],
            n(shift),
            n(r.v("nudged_shift_m", i)),
            n(r.v("cost_rel_diff", i)),
            r.v("iterations_f64", i),
            r.v("iterations_f32", i),
        );
    }
}

/// The rules, each f32 variant's verdicts and the recommended default.
fn recommendation(r: &Rows, planning: &Planning, s: &mut String) {
    let _ = writeln!(
        s,
        "\nRules (fixed before the run): f32 halves the memory (within 1 %); an f32 field is \
         accurate where its largest FIM and metric errors stay below {} %; the f32 maps decide as \
         the f64 ones where at most {} % of the states change verdict and no trajectory moves more \
         than {} m or {}x the optimiser's own shift under a 1e-7 change of its threshold, whichever \
         is larger; an f32 variant is recommended where all of those hold and its queries take at \
         most {}x the f64 ones.\n",
        100.0 * MAX_REL_ERROR,
        100.0 * MAX_FLIP_SHARE,
        MAX_TRAJECTORY_SHIFT_M,
        SENSITIVITY_FACTOR,
        MAX_QUERY_RATIO
    );
    let mut chosen = None;
    for name in ["f32", "f32-storage"] {
        let Some((acc, worst, halved)) = judge(r, name) else {
            continue;
        };
        let plan = planning.get(name).copied();
        let plan_ok = plan.is_some_and(|(n, ok)| n > 0 && ok);
        let _ = writeln!(
            s,
            "- `{name}`: memory halved: **{}**; accurate: **{}**; slowest query {}x f64; planning \
             decisions unchanged: **{}**.",
            if halved { "yes" } else { "no" },
            if acc { "yes" } else { "no" },
            n(worst),
            match plan {
                None => "not run",
                Some(_) if plan_ok => "yes",
                Some(_) => "no",
            }
        );
        if chosen.is_none() && acc && halved && plan_ok && worst <= MAX_QUERY_RATIO {
            chosen = Some(name);
        }
    }
    let rec = match chosen {
        Some("f32") => "f32 (f32 GEMM and f32 storage)",
        Some(_) => "f32 storage after an f64 build",
        None => "f64 (no f32 variant meets every rule above)",
    };
    let _ = writeln!(s, "\n**Recommended default for planning maps: {rec}.**\n");
}
