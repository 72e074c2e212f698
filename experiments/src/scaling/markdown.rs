//! `results/scaling/table.md`: time per query against the landmark count (random poses, one call
//! per pose; single vs batched at the paper's point), build time against both sizes.

use std::fmt::Write as _;

use fif_report::table::format_number;

use super::run::Row;
use super::tables::{PAPER_POINT, SummaryRow};

fn sizes(rows: &[Row], sweep: &str, x: impl Fn(&Row) -> u64) -> Vec<u64> {
    let mut v: Vec<u64> = rows.iter().filter(|r| r.sweep == sweep).map(x).collect();
    v.sort_unstable();
    v.dedup();
    v
}

fn header(md: &mut String, first: &str, cols: &[u64], extra: &str) {
    let _ = write!(md, "| {first} |");
    for c in cols {
        let _ = write!(md, " {c} |");
    }
    let _ = writeln!(
        md,
        "{extra}\n|---|{}{}",
        "---|".repeat(cols.len()),
        if extra.is_empty() { "" } else { "---|" }
    );
}

/// The query table: one line per (map, metric) series of random poses, one call per pose.
fn query_table(md: &mut String, rows: &[Row], summary: &[SummaryRow]) {
    let counts = sizes(rows, "landmarks", |r| r.landmarks);
    md.push_str("Time per query (us), random poses, one call per pose; columns: landmarks.\n\n");
    header(md, "map / query", &counts, " crosses PC at |");
    for s in summary
        .iter()
        .filter(|s| s.poses == "random" && s.mode == "single")
    {
        let _ = write!(md, "| {} {} ({}) |", s.map, s.metric, s.at);
        for n in &counts {
            let t = rows.iter().find(|r| {
                r.sweep == "landmarks"
                    && r.stage == "query"
                    && r.landmarks == *n
                    && r.map == s.map
                    && r.metric == s.metric
                    && r.at == s.at
                    && r.poses == s.poses
                    && r.mode == s.mode
            });
            let _ = write!(
                md,
                " {} |",
                t.map_or("-".into(), |r| format_number(r.median_us, 2))
            );
        }
        let _ = writeln!(md, " {} |", s.crossover);
    }
}

/// Single vs batched at the paper's landmark count, both pose sets.
fn batched_table(md: &mut String, summary: &[SummaryRow]) {
    md.push_str("\nSingle vs batched (`fif_core::batch`) at 1000 landmarks (us per pose):\n\n| map / query | random single | random batched | trajectory single | trajectory batched |\n|---|---|---|---|---|\n");
    let find = |s: &SummaryRow, poses: &str, mode: &str| {
        summary
            .iter()
            .find(|q| {
                q.map == s.map
                    && q.metric == s.metric
                    && q.at == s.at
                    && q.poses == poses
                    && q.mode == mode
            })
            .map_or("-".into(), |q| format_number(q.us_at_paper, 2))
    };
    for s in summary
        .iter()
        .filter(|s| s.poses == "random" && s.mode == "single")
    {
        let _ = writeln!(
            md,
            "| {} {} ({}) | {} | {} | {} | {} |",
            s.map,
            s.metric,
            s.at,
            find(s, "random", "single"),
            find(s, "random", "batched"),
            find(s, "trajectory", "single"),
            find(s, "trajectory", "batched")
        );
    }
}

/// Build time per map against one sweep's sizes ("over budget" where refused).
fn build_table(md: &mut String, rows: &[Row], sweep: &str) {
    let x = |r: &Row| {
        if sweep == "landmarks" {
            r.landmarks
        } else {
            r.lattice_points
        }
    };
    let cols = sizes(rows, sweep, x);
    let fixed = if sweep == "landmarks" {
        format!(
            "{} lattice points",
            rows.iter()
                .find(|r| r.sweep == sweep && r.lattice_points > 0)
                .map_or(0, |r| r.lattice_points)
        )
    } else {
        format!(
            "{} landmarks",
            rows.iter()
                .find(|r| r.sweep == sweep)
                .map_or(0, |r| r.landmarks)
        )
    };
    let _ = writeln!(
        md,
        "\nBuild time (s) and memory (MB) vs {sweep} ({fixed}); columns: {sweep}.\n"
    );
    header(md, "map", &cols, "");
    let mut maps: Vec<&str> = Vec::new();
    for r in rows
        .iter()
        .filter(|r| r.sweep == sweep && r.stage == "build" && r.map != "PC")
    {
        if !maps.contains(&r.map.as_str()) {
            maps.push(&r.map);
        }
    }
    for m in maps {
        let _ = write!(md, "| {m} |");
        for c in &cols {
            let cell = rows
                .iter()
                .find(|r| r.sweep == sweep && r.stage == "build" && r.map == m && x(r) == *c)
                .map_or("-".into(), |r| match r.status.as_str() {
                    "ok" => format!(
                        "{} s, {} MB",
                        format_number(r.median_us / 1e6, 3),
                        format_number(r.bytes / 1e6, 1)
                    ),
                    _ => format!("over budget ({} MB)", format_number(r.bytes / 1e6, 0)),
                });
            let _ = write!(md, " {cell} |");
        }
        md.push('\n');
    }
}

/// The Markdown of the scaling tables.
pub fn table(rows: &[Row], summary: &[SummaryRow]) -> String {
    let mut md = String::new();
    query_table(&mut md, rows, summary);
    batched_table(&mut md, summary);
    build_table(&mut md, rows, "landmarks");
    build_table(&mut md, rows, "lattice");
    let threads = |stage: &str, mode: &str| {
        rows.iter()
            .find(|r| r.stage == stage && r.mode == mode && r.map != "PC")
            .map_or(0, |r| r.threads)
    };
    let _ = writeln!(
        md,
        "\nThe paper's operating point: {} landmarks, {} lattice points. Builds on {} threads, batched queries on {}, one call per pose on 1; machine: {}.",
        PAPER_POINT.0,
        PAPER_POINT.1,
        threads("build", "-"),
        threads("query", "batched"),
        fif_report::provenance::machine()
    );
    md
}
