//! The visibility-models section of the results page: the fit errors.

use std::path::Path;

use crate::page::{load, run_line};

/// The results-page section of `visibility_models`, from `dir/visibility_models/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::new();
    s.push_str("## Visibility models (Figs. `sigmoid_vis`, `quad_approx_eg`, `sim_quad_vis`, `1st_order_poly`)\n\n");
    match load(dir, "visibility_models") {
        Some(t) => {
            s.push_str(&format!(
                "Figures: {}. Fit errors against the sigmoid (k_s = 15, alpha = 45 deg) along theta:\n\n",
                crate::figure_names::listing("visibility_models")
            ));
            s.push_str(&t.to_markdown(4));
            s.push('\n');
            s.push_str(&run_line(dir, "visibility_models"));
            s.push_str("\n\n");
        }
        None => s.push_str("Not run yet (`just visibility-models`).\n\n"),
    }
    Ok(s)
}
