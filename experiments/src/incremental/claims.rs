//! The incremental section of the results page: the replay's numbers per condition and the three
//! claims, each with the rule fixed here before the run and the verdict computed from
//! `results/incremental/summary.csv`.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;
use fif_report::table::format_number;

use crate::page::{load, run_line, verdict};

/// Rule 1: a grown field equals the batch build over the same blocks and landmarks to this
/// largest relative difference, at every checkpoint.
pub const MAX_REL_DIFF: f64 = 1e-12;
/// Rule 2: the median over the checkpoints of (allocate + update seconds of the step) / (seconds
/// of the batch rebuild at that step) is below this.
pub const MAX_COST_RATIO: f64 = 0.2;
/// Rule 3: the median over steps of block-field bytes / bytes of a dense box over the same
/// extent is below this (and bytes per allocated block are the same at every step).
pub const MAX_EXTENT_RATIO: f64 = 1.0;

/// The numbers of one condition.
struct Numbers {
    steps: usize,
    blocks: f64,
    mb: f64,
    extent_mb: f64,
    site_mb: f64,
    bytes_per_block: f64,
    constant_per_block: bool,
    known: f64,
    worst_diff: f64,
    checkpoints: usize,
    median_ratio: f64,
    median_step_s: f64,
    median_rebuild_s: f64,
    median_extent_ratio: f64,
    half_site_ratio: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn numbers(t: &Table, condition: &str) -> Result<Option<Numbers>, String> {
    let col = |n: &str| t.f64_column(n).map_err(|e| e.to_string());
    let cond = t.str_column("condition").map_err(|e| e.to_string())?;
    let pick = |v: Vec<f64>| -> Vec<f64> {
        v.into_iter()
            .zip(&cond)
            .filter(|(_, c)| *c == condition)
            .map(|(x, _)| x)
            .collect()
    };
    let (blocks, bytes, extent, site) = (
        pick(col("blocks")?),
        pick(col("bytes")?),
        pick(col("dense_extent_bytes")?),
        pick(col("site_dense_bytes")?),
    );
    let (alloc, update, rebuild) = (
        pick(col("allocate_s")?),
        pick(col("update_s")?),
        pick(col("rebuild_s")?),
    );
    let (diff, known) = (pick(col("max_rel_diff")?), pick(col("known")?));
    let n = blocks.len();
    if n == 0 {
        return Ok(None);
    }
    let step_s: Vec<f64> = alloc.iter().zip(&update).map(|(a, u)| a + u).collect();
    let checks: Vec<usize> = (0..n).filter(|&i| rebuild[i].is_finite()).collect();
    let per_block: Vec<f64> = (0..n)
        .filter(|&i| blocks[i] > 0.0)
        .map(|i| bytes[i] / blocks[i])
        .collect();
    Ok(Some(Numbers {
        steps: n,
        blocks: blocks[n - 1],
        mb: bytes[n - 1] * 1e-6,
        extent_mb: extent[n - 1] * 1e-6,
        site_mb: site[n - 1] * 1e-6,
        bytes_per_block: per_block.last().copied().unwrap_or(f64::NAN),
        constant_per_block: !per_block.is_empty() && per_block.iter().all(|b| *b == per_block[0]),
        known: known[n - 1],
        worst_diff: checks.iter().map(|&i| diff[i]).fold(
            if checks.is_empty() { f64::NAN } else { 0.0 },
            |m, d| {
                if d.is_nan() || m.is_nan() {
                    f64::NAN
                } else {
                    m.max(d)
                }
            },
        ),
        checkpoints: checks.len(),
        median_ratio: median(checks.iter().map(|&i| step_s[i] / rebuild[i]).collect()),
        median_step_s: median(step_s.clone()),
        median_rebuild_s: median(checks.iter().map(|&i| rebuild[i]).collect()),
        median_extent_ratio: median((0..n).map(|i| bytes[i] / extent[i]).collect()),
        half_site_ratio: bytes[n / 2] / site[n / 2],
    }))
}

/// The results-page section of `incremental`, from `dir/incremental/` (a "not run yet" line
/// without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from("## A field that grows (Sec. VI-C, `subsec:inc_update`)\n\n");
    let Some(t) = load(dir, "incremental") else {
        s.push_str("Not run yet (`just incremental`).\n\n");
        return Ok(s);
    };
    s.push_str(
        "The paper shows the incremental build only in a video. Replay of an exploration of the warehouse (`just incremental`): \
         along a camera path through the lanes, the block field allocates the blocks within reach of the camera, and the landmarks \
         first observed at a step (in the image, in range, unoccluded: a geometric stand-in for feature tracks, on textured surfaces) \
         update the blocks within their reach. Figures: `figures/incremental_top_<condition>.png`, `figures/incremental_<condition>.gif`, \
         `figures/incremental_cost.png`.\n\n\
         | condition | steps | blocks | memory (MB) | dense box of the extent (MB) | dense box of the site (MB) | bytes per block | known landmarks | checkpoints | max rel. diff | median step (s) | median rebuild (s) | median step / rebuild |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let f = |v: f64, d: usize| format_number(v, d);
    let conditions = t.str_column("condition").map_err(|e| e.to_string())?;
    let mut names: Vec<String> = Vec::new();
    for c in conditions {
        if !names.contains(&c) {
            names.push(c);
        }
    }
    let mut all = Vec::new();
    for name in &names {
        let Some(n) = numbers(&t, name)? else {
            continue;
        };
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1e} | {} | {} | {} |",
            n.steps,
            n.blocks,
            f(n.mb, 1),
            f(n.extent_mb, 1),
            f(n.site_mb, 1),
            n.bytes_per_block,
            n.known,
            n.checkpoints,
            n.worst_diff,
            f(n.median_step_s, 4),
            f(n.median_rebuild_s, 3),
            f(n.median_ratio, 3),
        );
        all.push((name.clone(), n));
    }
    s.push_str(&claim_lines(&all));
    s.push_str(&run_line(dir, "incremental"));
    s.push_str("\n\n");
    Ok(s)
}

/// The three claims with their rules and verdicts.
fn claim_lines(all: &[(String, Numbers)]) -> String {
    let every = |f: &dyn Fn(&Numbers) -> bool| !all.is_empty() && all.iter().all(|(_, n)| f(n));
    let list = |f: &dyn Fn(&Numbers) -> String| {
        all.iter()
            .map(|(c, n)| format!("{c} {}", f(n)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nClaim: incremental updates equal a batch build over the same blocks and landmarks. Rule: the largest relative difference \
         of the factors (per lattice point, relative to the batch's largest entry there) is <= {MAX_REL_DIFF:.0e} at every checkpoint \
         (every `rebuild_every` steps and the last) of every condition. Largest: {}. {}",
        list(&|n| format!("{:.1e}", n.worst_diff)),
        verdict(every(&|n| n.worst_diff <= MAX_REL_DIFF))
    );
    let _ = writeln!(
        s,
        "\nClaim: an update costs a small fraction of a rebuild. Rule: the median over the checkpoints of (allocate + update seconds \
         of the step) / (seconds of the batch rebuild over the same blocks and landmarks) is < {MAX_COST_RATIO}. Medians: {}. {}",
        list(&|n| format_number(n.median_ratio, 3)),
        verdict(every(&|n| n.median_ratio < MAX_COST_RATIO))
    );
    let _ = writeln!(
        s,
        "\nClaim: memory grows with the explored volume, not with the bounding box. Rule: the bytes per allocated block are the same \
         at every step (memory = blocks x block bytes), and the median over steps of the block field's bytes / a dense box over the \
         extent of the allocated blocks is < {MAX_EXTENT_RATIO}. Medians: {}; half-way through the replay the block field holds {} \
         of the dense box of the whole site. {}\n",
        list(&|n| format_number(n.median_extent_ratio, 3)),
        list(&|n| format!("{:.0} %", 100.0 * n.half_site_ratio)),
        verdict(every(
            &|n| n.constant_per_block && n.median_extent_ratio < MAX_EXTENT_RATIO
        ))
    );
    s
}
