//! The timing section of the results page: our table, the speed-up over the point cloud, the rule,
//! and the paper's sub-claims of Table `tb:sim_complexity` (issue 12), each with a rule fixed
//! before the data:
//! - quadratic faster than GP: every query and the build of each quadratic field is faster than
//!   those of every GP field of the same kind (information / trace);
//! - trace faster than information: for each model with both, the trace field's trace query,
//!   build and memory are below the information field's;
//! - cost grows with `N_s`: among the GP fields of one kind, every query time, the build time and
//!   the memory increase with `N_s`;
//! - metric queries dearer than FIM queries: for each information field, det and mineig
//!   (trilinear) take longer than the FIM (nearest);
//! - the ratio to the paper's table: ours / paper per field query; the table has the paper's
//!   shape up to one machine factor when every ratio is within 3x of their median.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::table::format_number;

use crate::page::{Checks, load, run_line, verdict};

/// The results-page section of `timing`, from `dir/timing/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## Time and memory (Table `tb:sim_complexity`)\n\n");
    match std::fs::read_to_string(dir.join("timing").join("table.md")) {
        Ok(md) => {
            s.push_str("Ours (median over repetitions, per query; builds use both cores):\n\n");
            s.push_str(&md);
            if let Some(t) = load(dir, "timing") {
                let (maps, metrics, med) = (
                    t.str_column("map").map_err(|e| e.to_string())?,
                    t.str_column("metric").map_err(|e| e.to_string())?,
                    t.f64_column("median_us").map_err(|e| e.to_string())?,
                );
                let find = |m: &str, k: &str| {
                    (0..maps.len())
                        .find(|&i| maps[i] == m && metrics[i] == k)
                        .map(|i| med[i])
                };
                let pc = |k: &str| find("PC", k).unwrap_or(f64::NAN);
                let mut faster = Checks::default();
                s.push_str("\nSpeed-up of each field query over the point cloud (same run):\n\n| map | fim | det | mineig | trace |\n|---|---|---|---|---|\n");
                let mut seen = Vec::new();
                for m in maps.iter().filter(|m| *m != "PC") {
                    if seen.contains(m) {
                        continue;
                    }
                    seen.push(m.clone());
                    let mut row = format!("| {m} |");
                    for k in ["fim", "det", "mineig", "trace"] {
                        match find(m, k) {
                            Some(v) if v.is_finite() => {
                                let r = pc(k) / v;
                                faster.check(r > 1.0);
                                let _ = write!(row, " {}x |", f(r));
                            }
                            _ => row.push_str(" - |"),
                        }
                    }
                    s.push_str(&row);
                    s.push('\n');
                }
                let _ = writeln!(
                    s,
                    "\nClaim: every field answers faster than the point cloud. Rule: every ratio above 1. {}\n\
                     Note: our point cloud is an efficient loop (no `std::set`), so these ratios are smaller than the paper's (97 us per PC query there).\n",
                    faster.verdict()
                );
            }
            if let Some(t) = load(dir, "timing") {
                s.push_str(&sub_claims(&Cells::of(&t)?));
            }
            s.push_str(&run_line(dir, "timing"));
            s.push_str("\n\n");
        }
        Err(_) => s.push_str("Not run yet (`just timing`).\n\n"),
    }

    Ok(s)
}

/// The cells of the summary: (map, metric) -> median us; (map) -> build s, memory bytes.
pub struct Cells {
    query: Vec<(String, String, f64)>,
    build: Vec<(String, f64, f64)>,
}

impl Cells {
    /// The cells of `t` (the timing summary).
    pub fn of(t: &fif_report::Table) -> Result<Self, String> {
        let e = |e: fif_report::ReportError| e.to_string();
        let (maps, stages, metrics) = (
            t.str_column("map").map_err(e)?,
            t.str_column("stage").map_err(e)?,
            t.str_column("metric").map_err(e)?,
        );
        let (med, secs, bytes) = (
            t.f64_column("median_us").map_err(e)?,
            t.f64_column("build_s").map_err(e)?,
            t.f64_column("bytes").map_err(e)?,
        );
        let mut c = Cells {
            query: Vec::new(),
            build: Vec::new(),
        };
        for i in 0..maps.len() {
            match stages[i].as_str() {
                "query" => c.query.push((maps[i].clone(), metrics[i].clone(), med[i])),
                "build" if maps[i] != "PC" => c.build.push((maps[i].clone(), secs[i], bytes[i])),
                _ => {}
            }
        }
        Ok(c)
    }

    fn q(&self, map: &str, metric: &str) -> Option<f64> {
        self.query
            .iter()
            .find(|c| c.0 == map && c.1 == metric)
            .map(|c| c.2)
    }

    /// `(family, kind, parameter)` of each field map in the build list (`G-I-70` -> G, I, 70).
    fn fields(&self) -> Vec<(String, String, f64, String)> {
        self.build
            .iter()
            .filter_map(|b| {
                let p: Vec<&str> = b.0.splitn(3, '-').collect();
                let v = p.get(2)?.parse::<f64>().ok()?;
                Some((p[0].to_string(), p.get(1)?.to_string(), v, b.0.clone()))
            })
            .collect()
    }

    /// Whether every cost of `a` (queries it shares with `b`, build, optionally memory) is below `b`'s.
    fn cheaper(&self, a: &str, b: &str, memory: bool) -> bool {
        let metrics = ["fim", "det", "mineig", "trace"];
        let queries = metrics.iter().all(|m| match (self.q(a, m), self.q(b, m)) {
            (Some(x), Some(y)) => x < y,
            _ => true,
        });
        let (ba, bb) = (
            self.build.iter().find(|c| c.0 == a),
            self.build.iter().find(|c| c.0 == b),
        );
        let builds = match (ba, bb) {
            (Some(x), Some(y)) => x.1 < y.1 && (!memory || x.2 < y.2),
            _ => false,
        };
        queries && builds
    }
}

/// One sub-claim's line: the pairs compared and the verdict (none compared: not testable).
fn claim_line(claim: &str, rule: &str, pairs: &[(String, bool)]) -> String {
    if pairs.is_empty() {
        return format!("- {claim}: no pair of maps in this run to compare.\n");
    }
    let ok = pairs.iter().all(|p| p.1);
    let fails: Vec<&str> = pairs
        .iter()
        .filter(|p| !p.1)
        .map(|p| p.0.as_str())
        .collect();
    format!(
        "- {claim}. Rule: {rule} ({} comparisons{}). {}\n",
        pairs.len(),
        if fails.is_empty() {
            String::new()
        } else {
            format!("; fails: {}", fails.join(", "))
        },
        verdict(ok)
    )
}

/// The paper's sub-claims of the timing table, each verdict from `c`.
pub fn sub_claims(c: &Cells) -> String {
    let fields = c.fields();
    let mut s = String::from("\nThe paper's sub-claims of Table `tb:sim_complexity`:\n\n");
    let mut pairs = Vec::new();
    for q in fields.iter().filter(|f| f.0 == "Q") {
        for g in fields.iter().filter(|f| f.0 == "G" && f.1 == q.1) {
            pairs.push((format!("{} vs {}", q.3, g.3), c.cheaper(&q.3, &g.3, false)));
        }
    }
    s.push_str(&claim_line(
        "Quadratic faster than GP",
        "every query and the build of each Q field below every G field of its kind",
        &pairs,
    ));
    let mut pairs = Vec::new();
    for t in fields.iter().filter(|f| f.1 == "T") {
        if let Some(i) = fields
            .iter()
            .find(|f| f.1 == "I" && f.0 == t.0 && f.2 == t.2)
        {
            pairs.push((format!("{} vs {}", t.3, i.3), c.cheaper(&t.3, &i.3, true)));
        }
    }
    s.push_str(&claim_line(
        "Trace faster than information",
        "the V-T trace query, build and memory below the V-I field's",
        &pairs,
    ));
    let mut pairs = Vec::new();
    for kind in ["I", "T"] {
        let mut gp: Vec<&(String, String, f64, String)> = fields
            .iter()
            .filter(|f| f.0 == "G" && f.1 == kind)
            .collect();
        gp.sort_by(|a, b| a.2.total_cmp(&b.2));
        for w in gp.windows(2) {
            pairs.push((
                format!("{} vs {}", w[0].3, w[1].3),
                c.cheaper(&w[0].3, &w[1].3, true),
            ));
        }
    }
    s.push_str(&claim_line("Cost grows with N_s", "every query, the build and the memory of each GP field below the next larger N_s of its kind", &pairs));
    let mut pairs = Vec::new();
    for f in fields.iter().filter(|f| f.1 == "I") {
        let fim = c.q(&f.3, "fim").unwrap_or(f64::NAN);
        for m in ["det", "mineig"] {
            if let Some(v) = c.q(&f.3, m) {
                pairs.push((format!("{} {m}", f.3), v > fim));
            }
        }
    }
    s.push_str(&claim_line(
        "Metric queries dearer than FIM queries",
        "det and mineig (trilinear) above the FIM (nearest) for each information field",
        &pairs,
    ));
    s.push_str(&paper_ratio(c));
    s
}

/// Ours / the paper's per field query, and the rule: every ratio within 3x of their median.
fn paper_ratio(c: &Cells) -> String {
    let metrics = ["fim", "det", "mineig", "trace"];
    let mut ratios = Vec::new();
    let mut table = String::from(
        "\nOurs / the paper's time per query (the paper's C++ on its machine, Table `tb:sim_complexity`):\n\n| map | fim | det | mineig | trace |\n|---|---|---|---|---|\n",
    );
    for p in crate::paper::SIM_COMPLEXITY.iter().filter(|p| p.0 != "PC") {
        let paper = [p.3, p.4, p.5, p.6];
        let mut row = format!("| {} |", p.0);
        let mut any = false;
        for (m, pv) in metrics.iter().zip(paper) {
            match c.q(p.0, m) {
                Some(v) if pv.is_finite() && v.is_finite() => {
                    any = true;
                    ratios.push(v / pv);
                    row.push_str(&format!(" {} |", format_number(v / pv, 2)));
                }
                _ => row.push_str(" - |"),
            }
        }
        if any {
            table.push_str(&row);
            table.push('\n');
        }
    }
    let med = crate::quantile(&crate::sorted(&ratios), 0.5);
    let ok = !ratios.is_empty() && ratios.iter().all(|r| *r <= 3.0 * med && *r >= med / 3.0);
    table.push_str(&format!(
        "\n- The paper's cost pattern up to one machine factor. Rule: every ratio within 3x of their median ({}). {}\n\n",
        format_number(med, 2),
        verdict(ok)
    ));
    table
}
