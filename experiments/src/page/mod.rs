//! The results page (`results/README.md`): each experiment's section, from its summaries, in
//! the order of [`SECTIONS`]; each section puts our numbers beside the paper's and applies a
//! stated rule to say whether a claim is reproduced. Missing experiments are listed as not run.

mod budget;
mod gp;
pub mod highlights;
mod ompl;
mod planning;
pub mod predictive;
mod registration;

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;

use crate::harness::provenance::RunRecord;

/// A section of the page: made from the results folder.
pub type Section = fn(&Path) -> Result<String, String>;

/// The page's sections, in order: the simulation highlights, one per experiment module (its
/// `claims`), the GP fit, the planning experiments, the registration agreement, the RRT* budget
/// study, the predictive validity and the OMPL cross-check of our RRT*.
pub const SECTIONS: &[Section] = &[
    highlights::section,
    crate::accuracy::claims::section,
    crate::timing::claims::section,
    crate::scaling::claims::section,
    crate::precision::claims::section,
    crate::optimal_views::claims::section,
    crate::smoothness::claims::section,
    gp::section,
    crate::visibility_models::claims::section,
    crate::incremental::claims::section,
    planning::section,
    registration::section,
    budget::section,
    predictive::section,
    ompl::section,
];

/// The summary table of `exp` under `dir`, if it was run.
pub fn load(dir: &Path, exp: &str) -> Option<Table> {
    Table::read_csv(&dir.join(exp).join("summary.csv")).ok()
}

/// The provenance line of `exp` (`run.json`): commit, machine, the time of the run that
/// produced the data (`compute_s` where the harness recorded it), quick or not, the
/// experiment's revision, and which commits computed the rows when that is not the run's own
/// commit alone (cases resumed from earlier runs), with the stale and adopted cases counted.
pub fn run_line(dir: &Path, exp: &str) -> String {
    let Some(r) = RunRecord::read(&dir.join(exp).join(crate::layout::RUN_JSON)) else {
        return String::new();
    };
    let mut s = format!(
        "_Run: git {}, {}, {:.0} s",
        short(&r.git_revision),
        r.machine,
        r.compute_s.unwrap_or(r.duration_s)
    );
    if r.quick {
        s.push_str(", QUICK run (CI settings: fewer poses and maps)");
    }
    if let Some(revision) = r.revision {
        let _ = write!(
            s,
            "; revision {revision}, {} of {} cases computed by this run",
            r.cases_computed, r.cases
        );
        if r.cases_read() > 0 || !r.commits.keys().eq([&r.git_revision]) {
            let by: Vec<String> = r
                .commits
                .iter()
                .map(|(c, n)| format!("{} ({n} cases)", short(c)))
                .collect();
            let _ = write!(
                s,
                ", {} read from earlier runs; rows computed by {}",
                r.cases_read(),
                by.join(", ")
            );
        }
    }
    if r.cases_stale > 0 {
        let _ = write!(
            s,
            "; **{} cases STALE** (computed at an older revision, read with --keep-stale)",
            r.cases_stale
        );
    }
    if r.cases_adopted > 0 {
        let _ = write!(
            s,
            "; {} of {} cases adopted from an earlier run of a config that differs only where \
             they do not read it (their markers name it; the seconds are theirs)",
            r.cases_adopted, r.cases
        );
    }
    s.push_str("._");
    s
}

/// The first 12 characters of a commit (with `-dirty` kept).
fn short(commit: &str) -> String {
    let dirty = commit.ends_with("-dirty");
    let mut s: String = commit.chars().take(12).collect();
    if dirty && !s.ends_with("-dirty") {
        s.push_str("-dirty");
    }
    s
}

/// The checks of one rule over a set of entries (maps, queries, builds). A rule with nothing to
/// check says "not run", never "reproduced": `all` over an empty set is true, and a page that
/// called a claim reproduced because none of its maps ran would be wrong.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Checks {
    checked: usize,
    failed: usize,
}

impl Checks {
    /// Records one entry's check.
    pub fn check(&mut self, ok: bool) {
        self.checked += 1;
        self.failed += usize::from(!ok);
    }

    /// The checks of `oks`.
    pub fn all(oks: impl IntoIterator<Item = bool>) -> Self {
        let mut c = Self::default();
        oks.into_iter().for_each(|ok| c.check(ok));
        c
    }

    /// Whether anything was checked.
    pub fn any(&self) -> bool {
        self.checked > 0
    }

    /// Reproduced when every check held, not reproduced when one failed, not run without any.
    pub fn verdict(&self) -> &'static str {
        match (self.checked, self.failed) {
            (0, _) => NOT_RUN,
            (_, 0) => verdict(true),
            _ => verdict(false),
        }
    }
}

/// The verdict of a rule that had nothing to check.
pub const NOT_RUN: &str = "**not run** (no entry to check)";

/// The verdict of a rule.
pub fn verdict(ok: bool) -> &'static str {
    if ok {
        "**reproduced**"
    } else {
        "**not reproduced**"
    }
}

/// Checks every results folder under `dir` (two levels: `results/<exp>/`, and the planners'
/// `results/planning/<planner>/`) against its run's manifest: the page is never made from the
/// parts of different runs.
fn verify_all(dir: &Path) -> Result<(), String> {
    let subdirs = |d: &Path| -> Vec<std::path::PathBuf> {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        v.sort();
        v
    };
    for d in subdirs(dir) {
        crate::harness::provenance::verify(&d)?;
        for sub in subdirs(&d) {
            crate::harness::provenance::verify(&sub)?;
        }
    }
    Ok(())
}

/// The whole page from the results in `dir`.
pub fn page(dir: &Path) -> Result<String, String> {
    let mut s = String::from(
        "# Results: the paper's experiments (Sections VI-A and VI-B), regenerated\n\n\
         Generated by `just results-page` from `results/*/summary.csv`. Do not edit by hand. Each section puts our numbers\n\
         beside the paper's and applies the rule stated there to say whether the claim is reproduced.\n\n",
    );
    verify_all(dir)?;
    for section in SECTIONS {
        s.push_str(&section(dir)?);
    }
    Ok(s)
}

/// Writes `dir/README.md`.
pub fn write(dir: &Path) -> Result<(), String> {
    let text = page(dir)?;
    fif_core::io::write_atomic_own(&dir.join("README.md"), text.as_bytes())
        .map_err(|e| e.to_string())?;
    println!("wrote {}", dir.join("README.md").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rule_with_nothing_to_check_is_not_run() {
        assert_eq!(Checks::all([]).verdict(), NOT_RUN);
        assert_eq!(Checks::all([true, true]).verdict(), verdict(true));
        assert_eq!(Checks::all([true, false]).verdict(), verdict(false));
    }

    /// Issue 29, cause 10: an accuracy summary without a quadratic map said "quadratic:
    /// reproduced" (the rule started as true and nothing made it false).
    #[test]
    fn a_page_rule_over_maps_that_did_not_run_says_not_run() {
        let dir = std::env::temp_dir().join(format!("fif-page-not-run-{}", std::process::id()));
        let row = |at: &str, paper: f64| crate::accuracy::SummaryRow {
            map: "G-I-70".into(),
            at: at.into(),
            median_pct: 9.4,
            p25_pct: 5.0,
            p75_pct: 14.0,
            n: 10,
            paper_median_pct: paper,
        };
        // Written as the accuracy experiment writes it (through its row type).
        crate::harness::table::table(&[row("nearest", 9.5), row("trilinear", f64::NAN)])
            .unwrap()
            .write(&dir.join("accuracy"), "summary")
            .unwrap();
        let s = crate::accuracy::claims::section(&dir).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(s.contains("GP: **reproduced**"), "{s}");
        assert!(s.contains(&format!("quadratic: {NOT_RUN}")), "{s}");
    }
}
