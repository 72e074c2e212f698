//! `results/timing/table.md`: our numbers in the layout of the paper's table, then the paper's
//! (from [`crate::paper::SIM_COMPLEXITY`]).

use fif_report::table::format_number;

use super::{Config, Row};
use crate::harness::Result;

fn find(rows: &[Row], map: &str, metric: &str) -> f64 {
    rows.iter()
        .find(|r| r.map == map && r.metric == metric)
        .map(|r| r.median_us)
        .unwrap_or(f64::NAN)
}

fn find_build(rows: &[Row], map: &str) -> (f64, f64) {
    rows.iter()
        .find(|r| r.map == map && r.stage == "build")
        .map(|r| (r.build_s, r.bytes))
        .unwrap_or((f64::NAN, f64::NAN))
}

/// The Markdown of the timing table.
pub fn table(rows: &[Row], config: &Config) -> Result<String> {
    let f = |v: f64| format_number(v, 2);
    let mut cols: Vec<&str> = vec!["PC"];
    cols.extend(config.maps.iter().map(String::as_str));
    let mut md = format!(
        "| | {} |\n|---|{}\n",
        cols.join(" | "),
        "---|".repeat(cols.len())
    );
    md.push_str("| build (s) |");
    for c in &cols {
        let b = if *c == "PC" {
            "-".into()
        } else {
            f(find_build(rows, c).0)
        };
        md.push_str(&format!(" {b} |"));
    }
    md.push_str("\n| memory (MB) |");
    for c in &cols {
        md.push_str(&format!(" {} |", f(find_build(rows, c).1 / 1e6)));
    }
    md.push('\n');
    for metric in ["fim", "det", "mineig", "trace"] {
        md.push_str(&format!("| {metric} (us) |"));
        for c in &cols {
            md.push_str(&format!(" {} |", f(find(rows, c, metric))));
        }
        md.push('\n');
    }
    md.push_str(&limits_table(rows));
    let lattice = crate::paper_lattice();
    let reps = config.repetitions.max(1);
    md.push_str(&format!(
        "\n{} lattice points (the paper's C++ built 16384 voxels); {} landmarks; {} poses; {reps} repetitions; machine: {}.\n",
        lattice.len(),
        config.landmarks,
        config.poses,
        fif_report::provenance::machine()
    ));
    md.push_str("\nThe paper's Table `tb:sim_complexity` (C++, 16384 voxels):\n\n| | build (s) | memory (MB) | fim (us) | det (us) | mineig (us) | trace (us) |\n|---|---|---|---|---|---|---|\n");
    for p in crate::paper::SIM_COMPLEXITY {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            p.0,
            f(p.1),
            f(p.2),
            f(p.3),
            f(p.4),
            f(p.5),
            f(p.6)
        ));
    }
    Ok(md)
}

/// The builds' phases on one thread (us per lattice point) with the rate each reaches against
/// its limit: the product and the GP's map against the FMA peak, the samples against the `exp`
/// rate (the selection and the landmark FIMs have no counted work).
pub fn phases_table(rows: &[Row]) -> String {
    let f = |v: f64| format_number(v, 2);
    let phases = fif_core::factor::Phase::ALL;
    let mut md = String::from(
        "\nEach build's phases on one thread (`fif_core::field::profile_build`; us per lattice point, and in brackets the phase's rate over its limit: GFLOP/s over the FMA peak for the product and the map, exp/s over the exp rate for the samples):\n\n| map |",
    );
    for p in phases {
        md.push_str(&format!(" {} |", p.name()));
    }
    md.push_str(" sum |\n|---|");
    md.push_str(&"---|".repeat(phases.len() + 1));
    md.push('\n');
    let maps: Vec<&str> = rows
        .iter()
        .filter(|r| r.stage == "phase")
        .map(|r| r.map.as_str())
        .fold(Vec::new(), |mut v, m| {
            if !v.contains(&m) {
                v.push(m);
            }
            v
        });
    for m in maps {
        md.push_str(&format!("| {m} |"));
        let mut sum = 0.0;
        for p in phases {
            let Some(r) = rows
                .iter()
                .find(|r| r.map == m && r.stage == "phase" && r.metric == p.name())
            else {
                md.push_str(" - |");
                continue;
            };
            sum += r.median_us;
            let ratio = if r.peak_ratio.is_finite() {
                format!(" ({})", f(r.peak_ratio))
            } else if r.exp_ratio.is_finite() {
                format!(" ({})", f(r.exp_ratio))
            } else {
                String::new()
            };
            md.push_str(&format!(" {}{ratio} |", f(r.median_us)));
        }
        md.push_str(&format!(" {} |\n", f(sum)));
    }
    md
}

/// The read bandwidths by array size (the cache levels), one line.
fn reads_line(rows: &[Row]) -> String {
    let reads: Vec<String> = rows
        .iter()
        .filter(|r| r.map == super::run::LIMITS && r.metric.starts_with("read_"))
        .map(|r| {
            format!(
                "{} ({} MB, read over {} MB) {} GB/s",
                r.metric,
                format_number(r.level_bytes / 1048576.0, 3),
                format_number(r.bytes_read / 1048576.0, 3),
                format_number(r.gb_per_s, 2)
            )
        })
        .collect();
    if reads.is_empty() {
        return String::new();
    }
    format!(
        "\nRead bandwidth on one core by the size of the array read (the cache level that holds it): {}. Each query below is set against the smallest level that holds what its timed poses touch (the poses times the bytes one query reads, at most the whole field).\n",
        reads.join(", ")
    )
}

/// Each build and query against the machine's limits measured in the same run.
pub fn limits_table(rows: &[Row]) -> String {
    let f = |v: f64| format_number(v, 2);
    let limit = |m: &str| {
        rows.iter()
            .find(|r| r.map == super::run::LIMITS && r.metric == m)
    };
    let mut md = String::from(
        "\nAgainst the machine's limits (measured in this run on one core, best of the passes):",
    );
    match (limit("fma_peak"), limit("exp_rate"), limit("triad")) {
        (Some(p), Some(e), Some(t)) => md.push_str(&format!(
            " f64 FMA peak {} GFLOP/s (GEMM micro-kernel), exp {} G/s (`fastexp`), triad bandwidth {} GB/s ({} MB arrays).\n\n",
            f(p.gflops),
            f(e.exps_per_s / 1e9),
            f(t.gb_per_s),
            f(t.bytes_read / 1e6)
        )),
        _ => md.push_str(" not measured.\n\n"),
    }
    md.push_str("| map | build: GEMM GFLOP/s | / peak x threads | exp G/s | / exp rate x threads |\n|---|---|---|---|---|\n");
    for r in rows.iter().filter(|r| r.stage == "build" && r.map != "PC") {
        md.push_str(&format!(
            "| {} ({} threads) | {} | {} | {} | {} |\n",
            r.map,
            r.threads,
            f(r.gflops),
            f(r.peak_ratio),
            f(r.exps_per_s / 1e9),
            f(r.exp_ratio)
        ));
    }
    md.push_str(&phases_table(rows));
    md.push_str(&reads_line(rows));
    md.push_str(
        "\n| map | query | bytes read | GB/s | / triad bandwidth | data in | / that read bandwidth |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows.iter().filter(|r| r.stage == "query") {
        let level = if r.level.is_empty() {
            "-"
        } else {
            r.level.as_str()
        };
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {level} | {} |\n",
            r.map,
            r.metric,
            r.bytes_read,
            f(r.gb_per_s),
            f(r.bw_ratio),
            f(r.level_ratio)
        ));
    }
    md.push_str("\nBuild FLOPs count the products `S^T U` and the GP's solves only, over the whole build time (a lower bound of the products' own rate); bytes read count the factors of the 1 (fim: nearest) or 8 (det, mineig, trace: trilinear) lattice points, or the landmarks of the point cloud.\n");
    md
}
