//! Does the localization protocol's matcher fail the same views as COLMAP's own registration
//! pipeline, for every map? (Issue 24, item 4: a matcher whose errors depend on the map confounds
//! every comparison between maps.)
//!
//! **The rule, fixed before the run** (this file's commit precedes the table it writes): for each
//! condition and map variant, a stratified sample of the committed planned views (`views.csv` of
//! plan_eval, both planners) is registered again with COLMAP's pipeline (`fif_colmap::Matcher::
//! Colmap`: SIFT matching against the mapping images that see the view's frustum, two-view
//! geometric verification, then absolute pose) under plan_eval's options otherwise (landmark
//! set's model, floors, 0.5 m / 10 deg). The agreement of a cell is the share of its views whose
//! failure outcome is the same under both, post-stratified to the cell's committed distribution
//! of inliers (strata: the committed matcher's inlier count in [0, 20), [20, 30), [30, 40),
//! [40, 60), [60, 120), [120, inf); 10 views drawn per stratum, seeded, the shortfall of a small
//! stratum drawn from the others; each stratum weighted by its share of the cell's views). If
//! any cell's agreement is below 90 %, COLMAP's pipeline becomes plan_eval's primary matcher and
//! the localization is recomputed with it; otherwise the committed matcher stays. Intervals: the
//! stratified percentile bootstrap (resampling within strata, 2,000 resamples, each cell's
//! generator seeded with the cell's place in the report's order, 0 for the first). To check
//! that the committed outcomes are what today's code gives, every 4th sampled view is also
//! registered again with the committed matcher.
//!
//! Run from the repository root, after `map_warehouse` (the models) and before the committed
//! planning runs are replaced (the views must be the ones `views.csv` was computed from): one
//! process per condition, then the report.
//!
//! ```text
//! cargo run --release -p fif-experiments --example registration_agreement -- sample paper-like
//! cargo run --release -p fif-experiments --example registration_agreement -- sample dense
//! cargo run --release -p fif-experiments --example registration_agreement -- report
//! ```
//!
//! `sample` writes `results/registration/agreement/<condition>.json` (one record per view, with
//! the commit; the conditions may be sampled in different sittings); `report`
//! writes `results/registration/agreement.md`, `agreement.csv` (per cell) and
//! `agreement_views.csv` (per view).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::path::PathBuf;

use fif_colmap::Matcher;
use fif_experiments::harness::{config, table};
use fif_experiments::layout::{Layout, RunKey};
use fif_experiments::plan_eval::{self, Config, Row, Setup};
use fif_experiments::planning::MapVariant;
use fif_report::Table;
use fif_report::table::Values;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Stratum edges on the committed inlier count.
const EDGES: [u64; 5] = [20, 30, 40, 60, 120];
const PER_STRATUM: usize = 10;
const RULE: f64 = 0.90;
const RESAMPLES: usize = 2000;
/// Every this many sampled views is registered again with the committed matcher.
const RECHECK_EVERY: usize = 4;
/// Views per bridge call.
const CHUNK: usize = 24;

fn stratum(inliers: u64) -> usize {
    EDGES.iter().take_while(|&&e| inliers >= e).count()
}

fn stratum_name(s: usize) -> String {
    let lo = if s == 0 { 0 } else { EDGES[s - 1] };
    match EDGES.get(s) {
        Some(hi) => format!("[{lo}, {hi})"),
        None => format!("[{lo}, inf)"),
    }
}

/// One sampled view: its committed outcome and COLMAP's.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct View {
    condition: String,
    planner: String,
    config: String,
    landmarks: String,
    map: String,
    seed: u64,
    view: u64,
    stratum: usize,
    committed_inliers: u64,
    committed_failure: bool,
    /// The committed matcher again (every 4th view): inliers and failure.
    recheck: Option<(u64, bool)>,
    colmap_inliers: u64,
    colmap_failure: bool,
    /// NaN where COLMAP gave no pose (written as JSON `null`).
    #[serde(deserialize_with = "nan_if_null")]
    colmap_position_error_m: f64,
    #[serde(deserialize_with = "nan_if_null")]
    colmap_rotation_error_deg: f64,
    colmap_seconds: f64,
    recheck_seconds: Option<f64>,
}

/// A commit's first 7 hex digits, with its `-dirty` mark kept (uncommitted changes when it ran).
fn short_commit(c: &str) -> String {
    let (rev, dirty) = c.strip_suffix("-dirty").map_or((c, ""), |r| (r, "-dirty"));
    format!("{}{dirty}", &rev[..rev.len().min(7)])
}

/// A number that JSON holds as `null` when it was NaN (serde_json writes NaN so).
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// One cell's agreement and failure rates (percent, post-stratified).
struct CellSummary {
    condition: String,
    map: String,
    views: u64,
    sampled: u64,
    agreement: f64,
    lo: f64,
    hi: f64,
    failure_committed: f64,
    failure_colmap: f64,
    only_committed: u64,
    only_colmap: u64,
    reproduced: u64,
    rechecked: u64,
}

/// The cell (condition, map) of a committed view row.
fn cell(r: &Row) -> (String, String) {
    (r.condition.clone(), r.map.clone())
}

/// The committed views of `condition`, grouped by map and stratum.
fn population(rows: &[Row], condition: &str) -> BTreeMap<String, Vec<Vec<usize>>> {
    let mut out: BTreeMap<String, Vec<Vec<usize>>> = BTreeMap::new();
    for (i, r) in rows.iter().enumerate() {
        if r.condition == condition {
            out.entry(r.map.clone())
                .or_insert_with(|| vec![Vec::new(); EDGES.len() + 1])[stratum(r.inliers)]
            .push(i);
        }
    }
    out
}

/// How many views to draw from each stratum: `PER_STRATUM` each, a small stratum's shortfall
/// given to the others in turn.
fn allocation(sizes: &[usize]) -> Vec<usize> {
    let want = PER_STRATUM * sizes.len();
    let mut take: Vec<usize> = sizes.iter().map(|&n| n.min(PER_STRATUM)).collect();
    let mut left = want.saturating_sub(take.iter().sum());
    while left > 0 && take.iter().zip(sizes).any(|(t, n)| t < n) {
        for (t, n) in take.iter_mut().zip(sizes) {
            if left > 0 && *t < *n {
                *t += 1;
                left -= 1;
            }
        }
    }
    take
}

/// `k` of `items`, drawn without replacement.
fn draw(items: &[usize], k: usize, rng: &mut rand::rngs::StdRng) -> Vec<usize> {
    let mut v = items.to_vec();
    for i in 0..k.min(v.len()) {
        let j = rng.random_range(i..v.len());
        v.swap(i, j);
    }
    v.truncate(k);
    v
}

fn sample(condition: &str) {
    let layout = Layout::repository();
    let cfg: Config = config::load(&config::default_path("plan_eval"), false, &[])
        .unwrap()
        .config;
    let rows = table::read(&layout, &plan_eval::VIEWS).unwrap();
    let pop = population(&rows, condition);
    assert!(
        !pop.is_empty(),
        "no committed views of condition {condition}"
    );
    let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    let mut picked: Vec<(usize, usize)> = Vec::new(); // (row, stratum)
    for strata in pop.values() {
        let sizes: Vec<usize> = strata.iter().map(Vec::len).collect();
        for (s, k) in allocation(&sizes).into_iter().enumerate() {
            picked.extend(draw(&strata[s], k, &mut rng).into_iter().map(|i| (i, s)));
        }
    }
    let setup = Setup::new(&cfg, &layout, &[condition.to_string()]).unwrap();
    // The views of one run folder and landmark set go to the bridge together.
    let mut groups: BTreeMap<String, Vec<(usize, usize)>> = BTreeMap::new();
    for &(i, s) in &picked {
        groups
            .entry(rows[i].landmarks.clone())
            .or_default()
            .push((i, s));
    }
    let mut out = Vec::new();
    let mut n = 0usize;
    let started = std::time::Instant::now();
    for (landmarks, views) in &groups {
        let poses: Vec<fif_core::Pose> = views
            .iter()
            .map(|&(i, _)| {
                let r = &rows[i];
                let key = RunKey {
                    experiment: r.planner.clone(),
                    condition: r.condition.clone(),
                    config: r.config.clone(),
                    landmarks: r.landmarks.clone(),
                    map: MapVariant::parse(&r.map).unwrap(),
                    seed: (r.planner == "rrt").then_some(r.seed),
                };
                let file = layout.run_poses(&key);
                let all = fif_sim::read_poses(&file).unwrap();
                *all.get(r.view as usize).unwrap_or_else(|| {
                    panic!(
                        "{}: no view {} (the run folders are not the ones views.csv was \
                         computed from)",
                        file.display(),
                        r.view
                    )
                })
            })
            .collect();
        let committed = plan_eval::run::registration_for_set(&cfg, landmarks, "agreement").unwrap();
        let mut colmap = committed.clone();
        colmap.matcher = Matcher::Colmap;
        let what = format!("agreement sample, {condition} {landmarks}");
        let fail =
            |g: &fif_colmap::Registration| g.is_failure(cfg.max_position_m, cfg.max_rotation_deg);
        // In chunks, so that progress shows and a restarted run reads the finished chunks back
        // from the registration cache.
        for (c, chunk) in views.chunks(CHUNK).enumerate() {
            let at = c * CHUNK;
            let poses = &poses[at..at + chunk.len()];
            let regs =
                plan_eval::run::register(&setup, &cfg, condition, poses, &colmap, &what).unwrap();
            let recheck_at: Vec<usize> = (0..chunk.len())
                .filter(|j| (n + at + j).is_multiple_of(RECHECK_EVERY))
                .collect();
            let recheck_poses: Vec<_> = recheck_at.iter().map(|&j| poses[j]).collect();
            let again = plan_eval::run::register(
                &setup,
                &cfg,
                condition,
                &recheck_poses,
                &committed,
                &what,
            )
            .unwrap();
            let again: BTreeMap<usize, &fif_colmap::Registration> =
                recheck_at.iter().copied().zip(again.iter()).collect();
            for (j, (&(i, s), g)) in chunk.iter().zip(&regs).enumerate() {
                let r = &rows[i];
                out.push(View {
                    condition: r.condition.clone(),
                    planner: r.planner.clone(),
                    config: r.config.clone(),
                    landmarks: r.landmarks.clone(),
                    map: r.map.clone(),
                    seed: r.seed,
                    view: r.view,
                    stratum: s,
                    committed_inliers: r.inliers,
                    committed_failure: r.failure,
                    recheck: again.get(&j).map(|a| (a.num_inliers as u64, fail(a))),
                    colmap_inliers: g.num_inliers as u64,
                    colmap_failure: fail(g),
                    colmap_position_error_m: g.position_error_m,
                    colmap_rotation_error_deg: g.rotation_error_deg,
                    colmap_seconds: g.seconds,
                    recheck_seconds: again.get(&j).map(|a| a.seconds),
                });
            }
            println!(
                "{condition} {landmarks}: {} of {} views in {:.0} s",
                at + chunk.len(),
                views.len(),
                started.elapsed().as_secs_f64()
            );
        }
        n += views.len();
    }
    let file = SampleFile {
        commit: fif_report::provenance::git_revision(),
        pycolmap: pinned_pycolmap(),
        machine: host(),
        seconds: started.elapsed().as_secs_f64(),
        views: out,
    };
    let path = sample_path(&layout, condition);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    fif_report::table::write_atomic(&path, serde_json::to_string(&file).unwrap().as_bytes())
        .unwrap();
    println!("{}: {} views", path.display(), file.views.len());
}

/// A condition's sampled views (`results/registration/agreement/<condition>.json`, committed,
/// so that the conditions can be sampled in different sittings and reported together).
#[derive(Debug, Serialize, Deserialize)]
struct SampleFile {
    /// The commit that registered them.
    commit: String,
    /// pycolmap's version.
    pycolmap: String,
    /// The machine, with its clock (hosts of one kind differ).
    machine: String,
    /// Wall time of the sampling (s).
    seconds: f64,
    views: Vec<View>,
}

/// `fif_report::provenance::machine()` with the CPU clock `/proc/cpuinfo` reports.
fn host() -> String {
    let mhz = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("cpu MHz"))
                .and_then(|l| l.split(':').nth(1))
                .map(|v| format!(", {} MHz", v.trim()))
        })
        .unwrap_or_default();
    format!("{}{mhz}", fif_report::provenance::machine())
}

/// The pycolmap version `requirements.txt` pins (what `tools/setup-venv.sh` installs).
fn pinned_pycolmap() -> String {
    std::fs::read_to_string("requirements.txt")
        .unwrap()
        .lines()
        .find_map(|l| l.trim().strip_prefix("pycolmap==").map(str::to_string))
        .expect("requirements.txt pins pycolmap")
}

fn sample_path(layout: &Layout, condition: &str) -> PathBuf {
    layout
        .results("registration")
        .join("agreement")
        .join(format!("{condition}.json"))
}

/// The post-stratified share of `hit` over a cell's sampled views, with each stratum weighted by
/// `weights` (its share of the cell's population).
fn post_stratified(views: &[&View], weights: &[f64], hit: &dyn Fn(&View) -> bool) -> f64 {
    let mut sum = 0.0;
    for (s, w) in weights.iter().enumerate() {
        let in_s: Vec<_> = views.iter().filter(|v| v.stratum == s).collect();
        if !in_s.is_empty() {
            sum += w * in_s.iter().filter(|v| hit(v)).count() as f64 / in_s.len() as f64;
        }
    }
    sum
}

/// The stratified percentile bootstrap interval (95 %) of [`post_stratified`].
fn interval(
    views: &[&View],
    weights: &[f64],
    hit: &dyn Fn(&View) -> bool,
    seed: u64,
) -> (f64, f64) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let strata: Vec<Vec<&View>> = (0..weights.len())
        .map(|s| views.iter().copied().filter(|v| v.stratum == s).collect())
        .collect();
    let mut est: Vec<f64> = (0..RESAMPLES)
        .map(|_| {
            let mut draw: Vec<&View> = Vec::new();
            for st in &strata {
                for _ in 0..st.len() {
                    draw.push(st[rng.random_range(0..st.len())]);
                }
            }
            post_stratified(&draw, weights, hit)
        })
        .collect();
    est.sort_by(f64::total_cmp);
    let at = |q: f64| est[((q * (est.len() - 1) as f64).round() as usize).min(est.len() - 1)];
    (at(0.025), at(0.975))
}

fn report() {
    let layout = Layout::repository();
    let rows = table::read(&layout, &plan_eval::VIEWS).unwrap();
    let mut views: Vec<View> = Vec::new();
    let mut sampled_by = Vec::new();
    for c in ["paper-like", "dense"] {
        let f = sample_path(&layout, c);
        let text = std::fs::read_to_string(&f)
            .unwrap_or_else(|e| panic!("{}: {e} (run `sample {c}` first)", f.display()));
        let file: SampleFile = serde_json::from_str(&text).unwrap();
        sampled_by.push(format!(
            "{c} at {} on {} (pycolmap {}, {:.0} s)",
            short_commit(&file.commit),
            file.machine,
            file.pycolmap,
            file.seconds
        ));
        views.extend(file.views);
    }
    let mut cells: BTreeMap<(String, String), Vec<f64>> = BTreeMap::new();
    for r in &rows {
        cells
            .entry(cell(r))
            .or_insert_with(|| vec![0.0; EDGES.len() + 1])[stratum(r.inliers)] += 1.0;
    }
    let order = |m: &str| {
        MapVariant::PAPER
            .iter()
            .position(|p| *p == m)
            .unwrap_or(usize::MAX)
    };
    let mut keys: Vec<(String, String)> = cells.keys().cloned().collect();
    keys.sort_by_key(|(c, m)| (c != "paper-like", order(m), m.clone()));
    let agree = |v: &View| v.committed_failure == v.colmap_failure;
    let mut summary: Vec<CellSummary> = Vec::new();
    for (k, (cond, map)) in keys.iter().enumerate() {
        let counts = &cells[&(cond.clone(), map.clone())];
        let total: f64 = counts.iter().sum();
        let w: Vec<f64> = counts.iter().map(|c| c / total).collect();
        let vs: Vec<&View> = views
            .iter()
            .filter(|v| &v.condition == cond && &v.map == map)
            .collect();
        let (lo, hi) = interval(&vs, &w, &agree, k as u64);
        let rechecked: Vec<(&View, (u64, bool))> = vs
            .iter()
            .filter_map(|v| v.recheck.map(|r| (*v, r)))
            .collect();
        summary.push(CellSummary {
            condition: cond.clone(),
            map: map.clone(),
            views: total as u64,
            sampled: vs.len() as u64,
            agreement: 100.0 * post_stratified(&vs, &w, &agree),
            lo: 100.0 * lo,
            hi: 100.0 * hi,
            failure_committed: 100.0 * post_stratified(&vs, &w, &|v| v.committed_failure),
            failure_colmap: 100.0 * post_stratified(&vs, &w, &|v| v.colmap_failure),
            only_committed: vs
                .iter()
                .filter(|v| v.committed_failure && !v.colmap_failure)
                .count() as u64,
            only_colmap: vs
                .iter()
                .filter(|v| !v.committed_failure && v.colmap_failure)
                .count() as u64,
            reproduced: rechecked
                .iter()
                .filter(|(v, r)| r.1 == v.committed_failure)
                .count() as u64,
            rechecked: rechecked.len() as u64,
        });
    }
    let below: Vec<String> = summary
        .iter()
        .filter(|c| c.agreement < 100.0 * RULE)
        .map(|c| format!("{} {} ({:.1} %)", c.condition, c.map, c.agreement))
        .collect();
    let md_rows: String = summary
        .iter()
        .map(|c| {
            format!(
                "| {} | {} | {} | {} | {:.1} [{:.1}, {:.1}] | {:.1} | {:.1} | {} | {} | {} / {} |\n",
                c.condition,
                c.map,
                c.views,
                c.sampled,
                c.agreement,
                c.lo,
                c.hi,
                c.failure_committed,
                c.failure_colmap,
                c.only_committed,
                c.only_colmap,
                c.reproduced,
                c.rechecked
            )
        })
        .collect();
    let mean = |f: &dyn Fn(&View) -> Option<f64>, c: &str| {
        let v: Vec<f64> = views
            .iter()
            .filter(|v| v.condition == c)
            .filter_map(f)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let cost = ["paper-like", "dense"]
        .iter()
        .map(|c| {
            format!(
                "| {c} | {:.2} | {:.2} |\n",
                mean(&|v| v.recheck_seconds, c),
                mean(&|v| Some(v.colmap_seconds), c)
            )
        })
        .collect::<String>();
    let strata = (0..=EDGES.len())
        .map(stratum_name)
        .collect::<Vec<_>>()
        .join(", ");
    let verdict = if below.is_empty() {
        format!(
            "Every cell agrees on at least {:.0} % of its views: the committed matcher stays plan_eval's primary matcher.",
            100.0 * RULE
        )
    } else {
        format!(
            "{} of {} cells agree on fewer than {:.0} % of their views: {}. By the rule, COLMAP's pipeline (`matcher = \"colmap\"`) becomes plan_eval's primary matcher and the localization is recomputed with it.",
            below.len(),
            keys.len(),
            100.0 * RULE,
            below.join(", ")
        )
    };
    let md = format!(
        "# Registration agreement: the committed matcher against COLMAP's pipeline, per map\n\n\
         `cargo run --release -p fif-experiments --example registration_agreement` (report at \
         commit {}; sampled {}). The rule and the design are the example's doc comment, committed \
         before this run. Views: the committed `results/planning/views.csv` (both planners), \
         stratified per condition and map by the committed inlier count ({strata}; {PER_STRATUM} \
         per stratum, seeded, a short stratum's shortfall drawn from the others) and \
         post-stratified to the cell's committed distribution. A view agrees when both matchers \
         give the same failure outcome (not registered at plan_eval's floors, or beyond \
         0.5 m / 10 deg). Interval: stratified bootstrap, {RESAMPLES} resamples, each cell seeded with its row's \
         place in this table (0 for the first).\n\n\
         **Verdict.** {verdict}\n\n\
         | condition | map | views | sampled | agreement % [95 %] | failures, committed % | failures, COLMAP % | only committed fails | only COLMAP fails | committed outcome reproduced |\n\
         |---|---|---|---|---|---|---|---|---|---|\n{md_rows}\n\
         Failure rates are post-stratified estimates over the cell's views. The last column: \
         every {RECHECK_EVERY}th sampled view registered again with the committed matcher by \
         today's code, same failure outcome as committed.\n\n\
         Mean seconds per view (each condition's sampling alone on its machine, named above; \
         COLMAP's extraction on 2 threads):\n\n| condition | committed matcher | COLMAP's pipeline |\n|---|---|---|\n{cost}",
        fif_report::provenance::git_revision(),
        sampled_by.join(", "),
    );
    let dir = layout.results("registration");
    std::fs::create_dir_all(&dir).unwrap();
    fif_report::table::write_atomic(&dir.join("agreement.md"), md.as_bytes()).unwrap();
    let col = |f: &dyn Fn(&CellSummary) -> f64| Values::F64(summary.iter().map(f).collect());
    let cnt = |f: &dyn Fn(&CellSummary) -> u64| Values::U64(summary.iter().map(f).collect());
    Table::new(vec![
        (
            "condition",
            Values::Str(summary.iter().map(|c| c.condition.clone()).collect()),
        ),
        (
            "map",
            Values::Str(summary.iter().map(|c| c.map.clone()).collect()),
        ),
        ("views", cnt(&|c| c.views)),
        ("sampled", cnt(&|c| c.sampled)),
        ("agreement_pct", col(&|c| c.agreement)),
        ("agreement_lo", col(&|c| c.lo)),
        ("agreement_hi", col(&|c| c.hi)),
        ("failure_committed_pct", col(&|c| c.failure_committed)),
        ("failure_colmap_pct", col(&|c| c.failure_colmap)),
        ("only_committed_fails", cnt(&|c| c.only_committed)),
        ("only_colmap_fails", cnt(&|c| c.only_colmap)),
        ("committed_reproduced", cnt(&|c| c.reproduced)),
        ("rechecked", cnt(&|c| c.rechecked)),
    ])
    .unwrap()
    .write(&dir, "agreement")
    .unwrap();
    let s = |f: &dyn Fn(&View) -> String| Values::Str(views.iter().map(f).collect());
    let u = |f: &dyn Fn(&View) -> u64| Values::U64(views.iter().map(f).collect());
    let x = |f: &dyn Fn(&View) -> f64| Values::F64(views.iter().map(f).collect());
    let b = |f: &dyn Fn(&View) -> bool| Values::Bool(views.iter().map(f).collect());
    Table::new(vec![
        ("condition", s(&|v| v.condition.clone())),
        ("planner", s(&|v| v.planner.clone())),
        ("config", s(&|v| v.config.clone())),
        ("landmarks", s(&|v| v.landmarks.clone())),
        ("map", s(&|v| v.map.clone())),
        ("seed", u(&|v| v.seed)),
        ("view", u(&|v| v.view)),
        ("stratum", s(&|v| stratum_name(v.stratum))),
        ("committed_inliers", u(&|v| v.committed_inliers)),
        ("committed_failure", b(&|v| v.committed_failure)),
        (
            "recheck_inliers",
            x(&|v| v.recheck.map_or(f64::NAN, |r| r.0 as f64)),
        ),
        ("colmap_inliers", u(&|v| v.colmap_inliers)),
        ("colmap_failure", b(&|v| v.colmap_failure)),
        ("colmap_position_error_m", x(&|v| v.colmap_position_error_m)),
        (
            "colmap_rotation_error_deg",
            x(&|v| v.colmap_rotation_error_deg),
        ),
        ("colmap_seconds", x(&|v| v.colmap_seconds)),
    ])
    .unwrap()
    .write(&dir, "agreement_views")
    .unwrap();
    print!("{md}");
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["sample", c] => sample(c),
        ["report"] => report(),
        _ => {
            eprintln!("usage: registration_agreement sample <paper-like|dense> | report");
            std::process::exit(2);
        }
    }
}
