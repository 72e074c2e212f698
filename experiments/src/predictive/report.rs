//! The tables and the page's text of the predictive-validity experiment, made from its rows:
//! the AUC of every predictor (per landmark set and their mean), the threshold's confusion with
//! the outcome, and the claims under the config's rules.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use fif_core::Metric;
use serde::{Deserialize, Serialize};

use super::analysis::{ClaimRow, Draws, Estimate, Sample, combine, verdict_above_zero};
use super::config::Config;
use super::predictor::{BASELINES, Population, Predictor, Row};
use super::run::MatchabilityRow;
use crate::planning::MapVariant;

/// One predictor's AUC in one landmark set (or their mean, `landmarks` = `mean`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AucRow {
    /// Condition.
    pub condition: String,
    /// Planned or free.
    pub population: Population,
    /// Landmark set, or `mean` (over the sets, the claims' statistic).
    pub landmarks: String,
    /// The predictor's label.
    pub predictor: String,
    /// Views scored.
    pub views: u64,
    /// Of them registered.
    pub registered: u64,
    /// Views left out (outside the fields' region or without a value).
    pub dropped: u64,
    /// ROC AUC.
    pub auc: f64,
    /// Lower bound of its interval at the rules' level.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// The threshold's verdict (`metric >= eps_FIM`) against the outcome, per map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfusionRow {
    /// Condition.
    pub condition: String,
    /// Planned or free.
    pub population: Population,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant.
    pub map: String,
    /// `eps_FIM` on the planners' scale.
    pub epsilon: f64,
    /// Views with a value.
    pub views: u64,
    /// Views the threshold calls localizable.
    pub admitted: u64,
    /// Of them registered.
    pub admitted_registered: u64,
    /// Views the threshold refuses.
    pub refused: u64,
    /// Of them registered anyway.
    pub refused_registered: u64,
    /// How often "localizable" is right (%).
    pub admitted_registered_pct: f64,
    /// How often a refused view registers (%).
    pub refused_registered_pct: f64,
    /// All views registered (%).
    pub registered_pct: f64,
}

/// The predictors of `config`: its maps, then the baselines.
pub fn predictors(config: &Config) -> Vec<Predictor> {
    let mut p: Vec<Predictor> = config
        .all_maps()
        .unwrap_or_default()
        .into_iter()
        .map(Predictor::Map)
        .collect();
    p.extend(BASELINES);
    if config.tracks.is_some() {
        p.push(Predictor::TracksCount);
    }
    p
}

/// Everything the tables need of one condition and population.
pub struct Analysed {
    /// Condition.
    pub condition: String,
    /// Population.
    pub population: Population,
    /// Its views.
    pub sample: Sample,
    /// The bootstrap.
    pub draws: Draws,
}

/// Every condition and population of `rows` with views.
pub fn analyse(config: &Config, rows: &[Row]) -> Vec<Analysed> {
    let ps = predictors(config);
    let mut out = Vec::new();
    for c in &config.conditions {
        for pop in Population::ALL {
            let sample = Sample::new(rows, c, pop, &config.landmark_sets, &ps);
            if sample.is_empty() {
                continue;
            }
            let draws = sample.bootstrap(config.rules.resamples, config.rules.seed);
            out.push(Analysed {
                condition: c.clone(),
                population: pop,
                sample,
                draws,
            });
        }
    }
    out
}

/// The mean over sets of `f(set)`.
fn mean_over(sets: usize, f: impl Fn(usize) -> f64) -> f64 {
    (0..sets).map(f).sum::<f64>() / sets as f64
}

/// The `auc` table.
pub fn auc_rows(config: &Config, analysed: &[Analysed]) -> Vec<AucRow> {
    let level = config.rules.level;
    let mut out = Vec::new();
    for a in analysed {
        let s = &a.sample;
        let k = s.sets.len();
        for (p, pred) in s.predictors.iter().enumerate() {
            let mut total = (0, 0, 0);
            for (i, set) in s.sets.iter().enumerate() {
                let e = a.draws.estimate(level, &|g| g(i, p));
                let (views, reg) = s.outcomes(i);
                total = (total.0 + views, total.1 + reg, total.2 + s.counts[i].1);
                out.push(row(a, set, pred, (views, reg, s.counts[i].1), e));
            }
            let e = a.draws.estimate(level, &|g| mean_over(k, |i| g(i, p)));
            out.push(row(a, "mean", pred, total, e));
        }
    }
    out
}

fn row(a: &Analysed, set: &str, p: &Predictor, n: (usize, usize, usize), e: Estimate) -> AucRow {
    AucRow {
        condition: a.condition.clone(),
        population: a.population,
        landmarks: set.into(),
        predictor: p.label(),
        views: n.0 as u64,
        registered: n.1 as u64,
        dropped: n.2 as u64,
        auc: e.value,
        lo: e.lo,
        hi: e.hi,
    }
}

/// The `confusion` table: `epsilon[(condition, map label)]` is each map's threshold.
pub fn confusion_rows(
    config: &Config,
    rows: &[Row],
    epsilon: &BTreeMap<(String, String), f64>,
) -> Vec<ConfusionRow> {
    let mut out = Vec::new();
    for c in &config.conditions {
        for pop in Population::ALL {
            for set in &config.landmark_sets {
                for v in config.all_maps().unwrap_or_default() {
                    let Some(col) = Predictor::Map(v).column() else {
                        continue;
                    };
                    let Some(&eps) = epsilon.get(&(c.clone(), v.label())) else {
                        continue;
                    };
                    let views: Vec<(f64, bool)> = rows
                        .iter()
                        .filter(|r| &r.condition == c && r.population == pop && &r.landmarks == set)
                        .map(|r| (r.get(col), r.success))
                        .filter(|(x, _)| x.is_finite())
                        .collect();
                    if views.is_empty() {
                        continue;
                    }
                    let n = |adm: bool, reg: Option<bool>| {
                        views
                            .iter()
                            .filter(|(x, s)| (*x >= eps) == adm && reg.is_none_or(|r| r == *s))
                            .count() as u64
                    };
                    let pct = |a: u64, b: u64| 100.0 * a as f64 / b as f64;
                    let (adm, adm_reg) = (n(true, None), n(true, Some(true)));
                    let (refd, ref_reg) = (n(false, None), n(false, Some(true)));
                    out.push(ConfusionRow {
                        condition: c.clone(),
                        population: pop,
                        landmarks: set.clone(),
                        map: v.label(),
                        epsilon: eps,
                        views: views.len() as u64,
                        admitted: adm,
                        admitted_registered: adm_reg,
                        refused: refd,
                        refused_registered: ref_reg,
                        admitted_registered_pct: pct(adm_reg, adm),
                        refused_registered_pct: pct(ref_reg, refd),
                        registered_pct: pct(adm_reg + ref_reg, views.len() as u64),
                    });
                }
            }
        }
    }
    out
}

fn index(s: &Sample, p: Predictor) -> Option<usize> {
    s.predictors.iter().position(|q| *q == p)
}

/// The (det, trace) pairs of the families both of whose metrics are evaluated.
fn families(s: &Sample) -> Vec<(String, usize, usize)> {
    let fams = [
        (
            "PC",
            MapVariant::PointCloud(Metric::Det),
            MapVariant::PointCloud(Metric::Trace),
        ),
        (
            "GP",
            MapVariant::Gp(Metric::Det),
            MapVariant::Gp(Metric::Trace),
        ),
    ];
    let quad = |v: f64, metric| MapVariant::Quad { v_alpha: v, metric };
    let mut all: Vec<(String, MapVariant, MapVariant)> = fams
        .iter()
        .map(|(n, d, t)| (n.to_string(), *d, *t))
        .collect();
    for v in [0.5, 0.8] {
        all.push((
            format!("Quad-{v}"),
            quad(v, Metric::Det),
            quad(v, Metric::Trace),
        ));
    }
    all.into_iter()
        .filter_map(|(n, d, t)| {
            Some((
                n,
                index(s, Predictor::Map(d))?,
                index(s, Predictor::Map(t))?,
            ))
        })
        .collect()
}

/// The claims of one condition and population.
fn claims_of(config: &Config, a: &Analysed) -> Vec<ClaimRow> {
    let (s, level) = (&a.sample, config.rules.level);
    let k = s.sets.len();
    let claim =
        |id: &str, term: String, decides: bool, e: Estimate, level: f64, verdict: &str| ClaimRow {
            condition: a.condition.clone(),
            population: a.population.name().into(),
            claim: id.into(),
            term,
            decides,
            estimate: e.value,
            lo: e.lo,
            hi: e.hi,
            level,
            verdict: verdict.into(),
        };
    let nan = Estimate {
        value: f64::NAN,
        lo: f64::NAN,
        hi: f64::NAN,
    };
    let mut out = Vec::new();
    // C1: every field variant above chance at the Bonferroni level.
    let fields: Vec<usize> = (0..s.predictors.len())
        .filter(|&p| s.predictors[p].is_field())
        .collect();
    let bonf = 1.0 - (1.0 - level) / fields.len().max(1) as f64;
    let mut worst = Estimate {
        value: f64::INFINITY,
        lo: f64::INFINITY,
        hi: f64::INFINITY,
    };
    for &p in &fields {
        let e = a.draws.estimate(bonf, &|g| mean_over(k, |i| g(i, p)) - 0.5);
        out.push(claim(
            "C1",
            format!("{} AUC - 0.5", s.predictors[p].label()),
            false,
            e,
            bonf,
            "",
        ));
        worst = Estimate {
            value: worst.value.min(e.value),
            lo: worst.lo.min(e.lo),
            hi: worst.hi.min(e.hi),
        };
    }
    let c1 = if fields.is_empty() { nan } else { worst };
    out.push(claim(
        "C1",
        "min over field variants of AUC - 0.5".into(),
        true,
        c1,
        bonf,
        verdict_above_zero(&c1),
    ));
    // C2: GP-det at least as good as PC-det.
    let gp = index(s, Predictor::Map(MapVariant::Gp(Metric::Det)));
    let pc = index(s, Predictor::Map(MapVariant::PointCloud(Metric::Det)));
    let c2 = match (gp, pc) {
        (Some(g), Some(p)) => a
            .draws
            .estimate(level, &|f| mean_over(k, |i| f(i, g) - f(i, p))),
        _ => nan,
    };
    let v2 = if !(c2.lo.is_finite() && c2.hi.is_finite()) {
        "inconclusive"
    } else if c2.hi >= 0.0 {
        "reproduced"
    } else {
        "not reproduced"
    };
    out.push(claim(
        "C2",
        "AUC GP-det - AUC PC-det".into(),
        true,
        c2,
        level,
        v2,
    ));
    // C3: det better than trace, over the families with both.
    let fams = families(s);
    for (name, d, t) in &fams {
        let e = a
            .draws
            .estimate(level, &|f| mean_over(k, |i| f(i, *d) - f(i, *t)));
        out.push(claim(
            "C3",
            format!("{name}: AUC det - AUC trace"),
            false,
            e,
            level,
            "",
        ));
    }
    let c3 = if fams.is_empty() {
        nan
    } else {
        a.draws.estimate(level, &|f| {
            mean_over(k, |i| {
                fams.iter()
                    .map(|(_, d, t)| f(i, *d) - f(i, *t))
                    .sum::<f64>()
                    / fams.len() as f64
            })
        })
    };
    out.push(claim(
        "C3",
        "mean over families of AUC det - AUC trace".into(),
        true,
        c3,
        level,
        verdict_above_zero(&c3),
    ));
    if let Ok(Some((tracks, against))) = config.tracks_pair() {
        out.extend(c4(a, level, tracks, against, &claim));
    }
    out
}

/// A claim row of one condition and population (see [`claims_of`]).
type ClaimOf<'a> = dyn Fn(&str, String, bool, Estimate, f64, &str) -> ClaimRow + 'a;

/// C4, the tracks' matchability predicts better than the view cone: AUC(tracks variant) -
/// AUC(`against`) above 0; beside it, the same for the two landmark counts.
fn c4(
    a: &Analysed,
    level: f64,
    tracks: MapVariant,
    against: MapVariant,
    claim: &ClaimOf<'_>,
) -> Vec<ClaimRow> {
    let (s, k) = (&a.sample, a.sample.sets.len());
    let diff = |x: Option<usize>, y: Option<usize>| match (x, y) {
        (Some(x), Some(y)) => a
            .draws
            .estimate(level, &|f| mean_over(k, |i| f(i, x) - f(i, y))),
        _ => Estimate {
            value: f64::NAN,
            lo: f64::NAN,
            hi: f64::NAN,
        },
    };
    let e = diff(
        index(s, Predictor::Map(tracks)),
        index(s, Predictor::Map(against)),
    );
    let counts = diff(
        index(s, Predictor::TracksCount),
        index(s, Predictor::SelectedCount),
    );
    vec![
        claim(
            "C4",
            format!("AUC {} - AUC {}", tracks.label(), against.label()),
            true,
            e,
            level,
            verdict_above_zero(&e),
        ),
        claim(
            "C4",
            "AUC tracks count - AUC selected count".into(),
            false,
            counts,
            level,
            "",
        ),
    ]
}

/// The claims `config` decides: C1-C3, and C4 with the tracks.
pub fn claim_ids(config: &Config) -> Vec<(&'static str, &'static str)> {
    let n = if config.tracks.is_some() { 4 } else { 3 };
    CLAIMS[..n].to_vec()
}

/// The `claims` table: each population's rows, then each condition's verdict (`both`).
pub fn claim_rows(config: &Config, analysed: &[Analysed]) -> Vec<ClaimRow> {
    let mut out: Vec<ClaimRow> = analysed.iter().flat_map(|a| claims_of(config, a)).collect();
    for c in &config.conditions {
        for (id, _) in claim_ids(config) {
            let verdicts: Vec<&str> = Population::ALL
                .iter()
                .map(|p| {
                    out.iter()
                        .find(|r| {
                            &r.condition == c
                                && r.population == p.name()
                                && r.claim == id
                                && r.decides
                        })
                        .map_or("not run", |r| r.verdict.as_str())
                })
                .collect();
            let v = combine(&verdicts);
            out.push(ClaimRow {
                condition: c.clone(),
                population: "both".into(),
                claim: id.into(),
                term: "the condition's verdict".into(),
                decides: true,
                estimate: f64::NAN,
                lo: f64::NAN,
                hi: f64::NAN,
                level: config.rules.level,
                verdict: v.into(),
            });
        }
    }
    out
}

/// The claims' wording.
pub const CLAIMS: [(&str, &str); 4] = [
    (
        "C1",
        "the FIF's metric predicts registration better than chance (every field variant)",
    ),
    ("C2", "GP-det predicts at least as well as PC-det"),
    ("C3", "the determinant predicts better than the trace"),
    (
        "C4",
        "matchability learned from the tracks predicts better than the view cone",
    ),
];

fn interval(r: &ClaimRow) -> String {
    if r.estimate.is_finite() {
        format!("{:.3} [{:.3}, {:.3}]", r.estimate, r.lo, r.hi)
    } else {
        "-".into()
    }
}

/// The learned matchability's paragraph and table.
fn matchability_text(config: &Config, fits: &[MatchabilityRow]) -> String {
    let map = config.tracks.as_ref().map_or("", |t| t.map.as_str());
    let mut s = format!(
        "Matchability learned from the SfM tracks (`fif_colmap::matchability`): a landmark is \
         admitted from a camera position within the learned width of a direction from which a \
         mapping view matched it, at a distance within the learned factor of its matched \
         distances (with the distance range and the line of sight of the geometric selection). \
         Width and factor maximise Youden's J over every (mapping view, landmark in its image with \
         line of sight) pair, each pair's own view left out of the track. {map} is GP-det built \
         with this selection; `tracks count` counts the landmarks it admits in the FoV.\n\n\
         | condition | landmarks | mapping views | width | distance factor | J | TPR | FPR | matched / unmatched pairs |\n\
         |---|---|---|---|---|---|---|---|---|\n"
    );
    for f in fits {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} deg | {} | {:.3} | {:.3} | {:.3} | {} / {} |",
            f.condition,
            f.landmarks,
            f.views,
            f.width_deg,
            f.scale,
            f.youden_j,
            f.tpr,
            f.fpr,
            f.matched_pairs,
            f.unmatched_pairs
        );
    }
    s.push('\n');
    s
}

/// The page's text, from the tables.
pub fn markdown(
    config: &Config,
    aucs: &[AucRow],
    claims: &[ClaimRow],
    conf: &[ConfusionRow],
    fits: &[MatchabilityRow],
) -> String {
    let mut s = String::new();
    s.push_str(
        "Claims (rules in `experiments/config/predictive.toml`, written before the run; estimates are means over the landmark sets, C1 at the Bonferroni level over the field variants):\n\n\
         | condition | claim | planned views | free sample | verdict |\n|---|---|---|---|---|\n",
    );
    for c in &config.conditions {
        for (id, text) in claim_ids(config) {
            let cell = |pop: &str| {
                claims
                    .iter()
                    .find(|r| {
                        &r.condition == c && r.population == pop && r.claim == id && r.decides
                    })
                    .map_or("not run".to_string(), |r| {
                        format!("{} {}", interval(r), r.verdict)
                    })
            };
            let v = claims
                .iter()
                .find(|r| &r.condition == c && r.population == "both" && r.claim == id)
                .map_or("not run", |r| r.verdict.as_str());
            let _ = writeln!(
                s,
                "| {c} | {id}: {text} | {} | {} | **{v}** |",
                cell("planned"),
                cell("free")
            );
        }
    }
    s.push_str("\nAUC of each predictor for registration success, mean over the landmark sets, with its interval (views scored / registered):\n\n");
    let cols: Vec<(String, Population)> = config
        .conditions
        .iter()
        .flat_map(|c| Population::ALL.map(|p| (c.clone(), p)))
        .filter(|(c, p)| aucs.iter().any(|r| &r.condition == c && r.population == *p))
        .collect();
    let _ = write!(s, "| predictor |");
    for (c, p) in &cols {
        let n = aucs
            .iter()
            .find(|r| &r.condition == c && r.population == *p && r.landmarks == "mean");
        let _ = write!(
            s,
            " {c} {} ({} / {}) |",
            p.name(),
            n.map_or(0, |r| r.views),
            n.map_or(0, |r| r.registered)
        );
    }
    let _ = writeln!(s, "\n|---|{}", "---|".repeat(cols.len()));
    for pred in predictors(config) {
        let _ = write!(s, "| {} |", pred.label());
        for (c, p) in &cols {
            let r = aucs.iter().find(|r| {
                &r.condition == c
                    && r.population == *p
                    && r.landmarks == "mean"
                    && r.predictor == pred.label()
            });
            let _ = match r {
                Some(r) if r.auc.is_finite() => {
                    write!(s, " {:.3} [{:.3}, {:.3}] |", r.auc, r.lo, r.hi)
                }
                _ => write!(s, " - |"),
            };
        }
        s.push('\n');
    }
    s.push_str("\nThe rows beside the deciding ones (C1 per field variant at the Bonferroni level, C3 per family, C4 for the landmark counts; they decide nothing):\n\n| condition | claim | term | planned views | free sample |\n|---|---|---|---|---|\n");
    for c in &config.conditions {
        let terms: Vec<(&str, &str)> = claims
            .iter()
            .filter(|r| &r.condition == c && !r.decides)
            .map(|r| (r.claim.as_str(), r.term.as_str()))
            .fold(Vec::new(), |mut v, t| {
                if !v.contains(&t) {
                    v.push(t);
                }
                v
            });
        for (id, term) in terms {
            let cell = |pop: &str| {
                claims
                    .iter()
                    .find(|r| {
                        &r.condition == c && r.population == pop && r.claim == id && r.term == term
                    })
                    .map_or("-".to_string(), interval)
            };
            let _ = writeln!(
                s,
                "| {c} | {id} | {term} | {} | {} |",
                cell("planned"),
                cell("free")
            );
        }
    }
    s.push_str("\nThe AUC per landmark set: `results/predictive/summary.csv`.\n\n");
    if !fits.is_empty() {
        s.push_str(&matchability_text(config, fits));
    }
    s.push_str("The threshold `metric >= eps_FIM` (RRT*'s, Sec. V-B) as a classifier, free sample (how often \"localizable\" registers; how often a refused view registers anyway):\n\n| condition | landmarks | map | admitted | registered of admitted | refused | registered of refused |\n|---|---|---|---|---|---|---|\n");
    for r in conf.iter().filter(|r| r.population == Population::Free) {
        let pct = |x: f64| {
            if x.is_finite() {
                format!("{x:.1} %")
            } else {
                "-".into()
            }
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            r.condition,
            r.landmarks,
            r.map,
            r.admitted,
            pct(r.admitted_registered_pct),
            r.refused,
            pct(r.refused_registered_pct)
        );
    }
    s.push_str("\nThe same for the planned views: `results/predictive/confusion.csv`.\n\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn config() -> Config {
        let path = crate::harness::config::default_path("predictive");
        let mut c: Config = crate::harness::config::load(&path, false, &[])
            .expect("the shipped config loads")
            .config;
        c.conditions = vec!["paper-like".into()];
        c.rules.resamples = 300;
        c
    }

    /// Views of both sets and populations whose registration follows `signal`: GP-det and the
    /// other determinants rise with it, PC-det falls with it; the traces follow their determinant
    /// under noise.
    fn rows(n: usize) -> Vec<Row> {
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let mut out = Vec::new();
        for pop in Population::ALL {
            for set in ["r2-a20", "r1-a30"] {
                for i in 0..n {
                    let signal: f64 = rng.random_range(0.0..1.0);
                    let success = rng.random_range(0.0..1.0) < signal;
                    let mut r = Row {
                        condition: "paper-like".into(),
                        landmarks: set.into(),
                        population: pop,
                        unit: format!("u{}", i / 4),
                        view: i as u64,
                        x: 0.0,
                        y: 0.0,
                        z: 0.0,
                        yaw_deg: 0.0,
                        inside: i % 50 != 0,
                        success,
                        inliers: 0,
                        rejected_by: "none".into(),
                        pc_det: -signal,
                        pc_trace: 0.0,
                        gp_det: signal,
                        gp_trace: 0.0,
                        quad_det_05: signal,
                        quad_trace_05: 0.0,
                        quad_det_08: signal,
                        quad_trace_08: 0.0,
                        fov_count: (10.0 * signal) as u64,
                        selected_count: 3,
                        gp_det_tracks: signal,
                        tracks_count: 3,
                    };
                    let mut rng2 = rand::rngs::StdRng::seed_from_u64(i as u64);
                    r.pc_trace = -0.5 * signal - rng2.random_range(0.0..1.0);
                    r.gp_trace = 0.5 * signal + rng2.random_range(0.0..1.0);
                    r.quad_trace_05 = 0.5 * signal + rng2.random_range(0.0..1.0);
                    r.quad_trace_08 = 0.5 * signal + rng2.random_range(0.0..1.0);
                    out.push(r);
                }
            }
        }
        out
    }

    fn verdict(claims: &[ClaimRow], pop: &str, id: &str) -> String {
        claims
            .iter()
            .find(|r| r.population == pop && r.claim == id && r.decides)
            .map(|r| r.verdict.clone())
            .unwrap_or_default()
    }

    #[test]
    fn c4_compares_the_tracks_variant_with_the_view_cone_on_the_same_views() {
        let c = config();
        let mut rows = rows(400);
        // The same values: no better (the paired difference is 0 in every resample).
        let claims = claim_rows(&c, &analyse(&c, &rows));
        assert_eq!(verdict(&claims, "planned", "C4"), "not reproduced");
        // GP-det blurred by noise: the tracks variant predicts better, in both populations.
        let mut rng = rand::rngs::StdRng::seed_from_u64(9);
        for r in &mut rows {
            r.gp_det += rng.random_range(0.0..2.0);
        }
        let claims = claim_rows(&c, &analyse(&c, &rows));
        for pop in ["planned", "free", "both"] {
            assert_eq!(verdict(&claims, pop, "C4"), "reproduced", "{pop}");
        }
        // Without [tracks] there is no C4.
        let mut bare = c.clone();
        bare.tracks = None;
        let claims = claim_rows(&bare, &analyse(&bare, &rows));
        assert!(claims.iter().all(|r| r.claim != "C4"));
    }

    #[test]
    fn the_claims_follow_the_data_they_are_computed_from() {
        let c = config();
        let rows = rows(400);
        let analysed = analyse(&c, &rows);
        assert_eq!(analysed.len(), 2, "planned and free");
        let claims = claim_rows(&c, &analysed);
        for pop in ["planned", "free"] {
            // Every field metric rises with the outcome's probability: above chance.
            assert_eq!(verdict(&claims, pop, "C1"), "reproduced", "{pop}");
            // PC-det is its reverse, so GP-det predicts better.
            assert_eq!(verdict(&claims, pop, "C2"), "reproduced", "{pop}");
            // The traces carry less of it: the determinant predicts better.
            assert_eq!(verdict(&claims, pop, "C3"), "reproduced", "{pop}");
        }
        assert_eq!(verdict(&claims, "both", "C1"), "reproduced");
        // The AUC table: GP-det well above, PC-det well below one half; dropped views counted.
        let aucs = auc_rows(&c, &analysed);
        let get = |p: &str| {
            aucs.iter()
                .find(|r| {
                    r.predictor == p && r.landmarks == "mean" && r.population == Population::Free
                })
                .expect("a mean row")
        };
        assert!(get("GP-det").auc > 0.7 && get("PC-det").auc < 0.3);
        assert!((get("GP-det").auc + get("PC-det").auc - 1.0).abs() < 1e-12);
        assert_eq!(
            get("GP-det").dropped,
            16,
            "every 50th view is outside the fields"
        );
        assert_eq!(get("GP-det").views, 800 - 16);
    }

    #[test]
    fn a_reversed_predictor_is_not_reproduced_and_a_missing_population_is_not_run() {
        let c = config();
        let mut rows = rows(400);
        rows.retain(|r| r.population == Population::Planned);
        for r in &mut rows {
            r.gp_det = -r.gp_det;
            r.quad_det_05 = -r.quad_det_05;
        }
        let claims = claim_rows(&c, &analyse(&c, &rows));
        assert_eq!(verdict(&claims, "planned", "C1"), "not reproduced");
        // GP-det reversed equals PC-det: the difference is 0, inside its interval.
        assert_eq!(verdict(&claims, "planned", "C2"), "reproduced");
        assert_eq!(verdict(&claims, "both", "C1"), "not run", "no free views");
    }

    /// The README quotes the committed claims table (the first table of the section).
    #[test]
    fn the_readme_quotes_the_committed_claims() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let md = root
            .join("results/predictive")
            .join(crate::page::predictive::SECTION_MD);
        let section = std::fs::read_to_string(&md).expect("the committed section");
        let lines: Vec<&str> = section
            .lines()
            .skip_while(|l| !l.starts_with("| "))
            .take_while(|l| l.starts_with("| ") || l.starts_with("|---"))
            .filter(|l| l.starts_with("| "))
            .collect();
        assert!(
            lines.len() >= 9,
            "header and 4 claims x 2 conditions: {lines:?}"
        );
        crate::readme_quote::assert_readme_quotes(&lines);
    }

    #[test]
    fn the_threshold_confusion_counts_every_view_once() {
        let c = config();
        let rows = rows(100);
        let eps: BTreeMap<(String, String), f64> = c
            .maps
            .iter()
            .map(|m| (("paper-like".to_string(), m.clone()), 0.5))
            .collect();
        let conf = confusion_rows(&c, &rows, &eps);
        assert_eq!(conf.len(), 2 * 2 * 8);
        for r in &conf {
            assert_eq!(r.admitted + r.refused, r.views);
            assert!(r.admitted_registered <= r.admitted && r.refused_registered <= r.refused);
        }
        let gp = conf.iter().find(|r| r.map == "GP-det").expect("GP-det");
        assert!(gp.admitted_registered_pct > gp.refused_registered_pct);
    }
}
