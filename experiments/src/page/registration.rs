//! The registration-agreement section (issue 24, item 4): does the localization protocol's
//! matcher fail the same views as COLMAP's own registration pipeline, for every map? The text
//! and the per-map table are the study's own report (`results/registration/agreement.md`, made
//! from its per-view rows by `experiments/examples/registration_agreement.rs`, whose doc comment
//! holds the rule fixed before the run).

use std::path::Path;

/// The study's report, relative to the results folder.
pub const AGREEMENT_MD: &str = "registration/agreement.md";

/// The per-map agreement of the committed matcher with COLMAP's pipeline, and the rule's verdict.
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s =
        String::from("## Does the matcher's error depend on the map? (ours, issue 24 item 4)\n\n");
    match std::fs::read_to_string(dir.join(AGREEMENT_MD)) {
        // The report's own title gives way to the section's.
        Ok(text) => {
            let body = text
                .split_once('\n')
                .filter(|(first, _)| first.starts_with("# "))
                .map_or(text.as_str(), |(_, rest)| rest);
            s.push_str(body.trim_start());
            s.push_str("\n\n");
        }
        Err(_) => s.push_str(
            "_Not run (`cargo run --release -p fif-experiments --example \
             registration_agreement -- sample paper-like|dense`, then `-- report`)._\n\n",
        ),
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_is_shown_under_the_sections_title_and_its_absence_is_not_run() {
        let dir =
            std::env::temp_dir().join(format!("fif-page-registration-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let missing = section(&dir).unwrap();
        assert!(missing.contains("_Not run"), "{missing}");
        std::fs::create_dir_all(dir.join("registration")).unwrap();
        std::fs::write(
            dir.join(AGREEMENT_MD),
            "# Registration agreement\n\n**Verdict.** Every cell agrees.\n",
        )
        .unwrap();
        let shown = section(&dir).unwrap();
        assert!(shown.starts_with("## Does the matcher's error"), "{shown}");
        assert!(shown.contains("**Verdict.** Every cell agrees."), "{shown}");
        assert!(!shown.contains("# Registration agreement"), "{shown}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
