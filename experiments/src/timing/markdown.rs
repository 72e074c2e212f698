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
