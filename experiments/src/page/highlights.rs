//! The simulation highlights: one sentence per Section VI-A experiment, generated from the
//! summaries. The results page opens with them and the repository README quotes them (a test
//! checks that the README's copy matches the committed results).

use std::path::Path;

use crate::optimal_views::claims::Summary as Views;
use crate::smoothness::claims::{ratio_text, smoother_ranges};

fn accuracy(dir: &Path) -> Option<String> {
    let t = super::load(dir, "accuracy")?;
    let (maps, ats) = (t.str_column("map").ok()?, t.str_column("at").ok()?);
    let med = t.f64_column("median_pct").ok()?;
    let get = |m: &str| {
        (0..maps.len())
            .find(|&i| maps[i] == m && ats[i] == "nearest")
            .map(|i| med[i])
    };
    let p = |m: &str| crate::paper::sim_fim_acc(m);
    Some(format!(
        "- **FIM accuracy:** G-I-70 is {:.1} % from the point-cloud FIM (paper {:.1} %). The quadratic fields are {:.0} % (v_alpha 0.5) and {:.0} % (v_alpha 0.8), against the paper's {:.0} % and {:.0} %.",
        get("G-I-70")?,
        p("G-I-70")?,
        get("Q-I-0.5")?,
        get("Q-I-0.8")?,
        p("Q-I-0.5")?,
        p("Q-I-0.8")?
    ))
}

fn optimal_views(dir: &Path) -> Option<String> {
    let d = Views::load(dir)?.ok()?;
    let r = |prefix: &str, ks: &[&str]| d.median_range(prefix, ks);
    let span = |v: [f64; 2]| format!("{:.1}-{:.1} deg", v[0], v[1]);
    let pattern = match d.v_alpha_pattern()? {
        true => "with",
        false => "without",
    };
    Some(format!(
        "- **Optimal views:** the GP fields' median optimal views land {} from the point cloud's (det {}, smallest eigenvalue {}, trace {}). The quadratic fields land {} away, {pattern} the paper's pattern of which v_alpha wins for which metric.",
        span(r("G-", &["det", "mineig", "trace"])?),
        span(r("G-", &["det"])?),
        span(r("G-", &["mineig"])?),
        span(r("G-", &["trace"])?),
        span(r("Q-", &["det", "mineig", "trace"])?),
    ))
}

fn smoothness(dir: &Path) -> Option<String> {
    let [all, gp, log_all, log_gp] = smoother_ranges(dir)?;
    Some(format!(
        "- **Smoothness:** the point cloud's roughness is {} the fields' with our linear normalisation (GP fields {}) and {} with the paper's log normalisation (GP fields {}).",
        ratio_text(all),
        ratio_text(gp),
        ratio_text(log_all),
        ratio_text(log_gp)
    ))
}

fn gp() -> Option<String> {
    Some(format!(
        "- **GP hyperparameters:** our fitted length scales are within {:.1} % of the authors'.",
        super::gp::max_length_scale_diff_pct()?
    ))
}

/// The highlight lines (Markdown bullets) of the experiments that were run.
pub fn lines(dir: &Path) -> Vec<String> {
    [accuracy(dir), optimal_views(dir), smoothness(dir), gp()]
        .into_iter()
        .flatten()
        .collect()
}

/// The page's highlights section.
pub fn section(dir: &Path) -> Result<String, String> {
    let lines = lines(dir);
    if lines.is_empty() {
        return Ok(String::new());
    }
    Ok(format!(
        "## Highlights of Section VI-A (generated; the repository README quotes them)\n\n{}\n\n",
        lines.join("\n")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_quotes_the_highlights_of_the_committed_results() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let lines = lines(&root.join("results"));
        assert_eq!(lines.len(), 4, "every simulation summary is committed");
        crate::readme_quote::assert_readme_quotes(&lines);
    }
}
