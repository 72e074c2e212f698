//! The one table of the simulation experiments' figure files: every figure is named through
//! [`stem`] from a row of [`SIM_FIGURES`], the results page lists them from it, and the quick
//! test checks that the files written are exactly the table's.

use crate::harness::{HarnessError, Result};

/// The figures of Section VI-A.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureKind {
    /// Fig. `sim_orient_boxplot`, per metric.
    OrientBoxplot,
    /// Fig. `sim_viz`, per layout, metric and map.
    Viz,
    /// Fig. `cont_motion_info`, per trajectory and metric.
    ContMotionInfo,
    /// Fig. `sigmoid_vis`.
    SigmoidVis,
    /// Fig. `quad_approx_eg`, varying v_alpha.
    QuadApproxValpha,
    /// Fig. `quad_approx_eg`, varying alpha.
    QuadApproxAlpha,
    /// Fig. `sim_quad_vis`.
    SimQuadVis,
    /// Fig. `1st_order_poly`.
    FirstOrderPoly,
    /// The GP and polynomial fits of the sigmoid (ours).
    VisibilityFits,
    /// Query time against the landmark count (issue 15, ours).
    ScalingQuery,
    /// Build time and memory against landmarks and lattice points (issue 15, ours).
    ScalingBuild,
    /// Top views of the growing block field at moments of the replay (Sec. VI-C, ours).
    IncrementalTop,
    /// Update time and memory over the replay (Sec. VI-C, ours).
    IncrementalCost,
}

/// One row: the experiment writing the figure, its file-stem pattern (each `{}` a part, in
/// the order [`stem`] takes them) and the paper's figure label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureName {
    /// The kind.
    pub kind: FigureKind,
    /// The experiment that writes it.
    pub experiment: &'static str,
    /// The stem, `{}` standing for a part.
    pub pattern: &'static str,
    /// The paper's label (`-` for ours).
    pub paper: &'static str,
}

const fn row(
    kind: FigureKind,
    experiment: &'static str,
    pattern: &'static str,
    paper: &'static str,
) -> FigureName {
    FigureName {
        kind,
        experiment,
        pattern,
        paper,
    }
}

/// Every figure of the simulation experiments.
pub const SIM_FIGURES: [FigureName; 13] = [
    row(
        FigureKind::OrientBoxplot,
        "optimal_views",
        "sim_orient_boxplot_{}",
        "fig:sim_orient_boxplot",
    ),
    row(
        FigureKind::Viz,
        "optimal_views",
        "sim_viz_{}_{}_{}",
        "fig:sim_viz",
    ),
    row(
        FigureKind::ContMotionInfo,
        "smoothness",
        "cont_motion_info_{}_{}",
        "fig:cont_motion_info",
    ),
    row(
        FigureKind::SigmoidVis,
        "visibility_models",
        "sigmoid_vis",
        "fig:sigmoid_vis",
    ),
    row(
        FigureKind::QuadApproxValpha,
        "visibility_models",
        "quad_approx_eg_valpha",
        "fig:quad_approx_eg",
    ),
    row(
        FigureKind::QuadApproxAlpha,
        "visibility_models",
        "quad_approx_eg_alpha",
        "fig:quad_approx_eg",
    ),
    row(
        FigureKind::SimQuadVis,
        "visibility_models",
        "sim_quad_vis",
        "fig:sim_quad_vis",
    ),
    row(
        FigureKind::FirstOrderPoly,
        "visibility_models",
        "1st_order_poly",
        "fig:1st_order_poly",
    ),
    row(
        FigureKind::VisibilityFits,
        "visibility_models",
        "visibility_fits",
        "-",
    ),
    row(FigureKind::ScalingQuery, "scaling", "scaling_query", "-"),
    row(FigureKind::ScalingBuild, "scaling", "scaling_build", "-"),
    row(
        FigureKind::IncrementalTop,
        "incremental",
        "incremental_top_{}",
        "subsec:inc_update",
    ),
    row(
        FigureKind::IncrementalCost,
        "incremental",
        "incremental_cost",
        "subsec:inc_update",
    ),
];

fn entry(kind: FigureKind) -> &'static FigureName {
    SIM_FIGURES
        .iter()
        .find(|f| f.kind == kind)
        .unwrap_or(&SIM_FIGURES[0])
}

/// The stem of a `kind` figure with `parts` filling its pattern's `{}` in order (an error when
/// their number differs or a part is empty).
pub fn stem(kind: FigureKind, parts: &[&str]) -> Result<String> {
    let f = entry(kind);
    let pieces: Vec<&str> = f.pattern.split("{}").collect();
    if pieces.len() != parts.len() + 1 || parts.iter().any(|p| p.is_empty()) {
        return Err(HarnessError::Experiment(format!(
            "figure {}: {} parts given ({parts:?}), the pattern takes {}",
            f.pattern,
            parts.len(),
            pieces.len() - 1
        )));
    }
    let mut s = pieces[0].to_string();
    for (part, piece) in parts.iter().zip(&pieces[1..]) {
        s.push_str(part);
        s.push_str(piece);
    }
    Ok(s)
}

/// Whether `stem` is a file of `pattern` (each `{}` matching a non-empty text).
pub fn matches(pattern: &str, stem: &str) -> bool {
    let pieces: Vec<&str> = pattern.split("{}").collect();
    let Some(rest) = stem.strip_prefix(pieces[0]) else {
        return false;
    };
    if pieces.len() == 1 {
        return rest.is_empty();
    }
    let mut rest = rest;
    for (k, piece) in pieces[1..].iter().enumerate() {
        let last = k + 2 == pieces.len();
        let found = if last {
            rest.len()
                .checked_sub(piece.len())
                .filter(|&i| i > 0 && rest.ends_with(piece))
        } else {
            rest.get(1..).and_then(|r| r.find(piece)).map(|i| i + 1)
        };
        match found {
            Some(i) => rest = &rest[i + piece.len()..],
            None => return false,
        }
    }
    rest.is_empty()
}

/// The figure files of `experiment` as the page lists them: `figures/<pattern>.png`, with
/// `{}` shown as `*`.
pub fn listing(experiment: &str) -> String {
    SIM_FIGURES
        .iter()
        .filter(|f| f.experiment == experiment)
        .map(|f| format!("`figures/{}.png`", f.pattern.replace("{}", "*")))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stems_are_made_and_recognised_from_the_table() {
        let s = stem(FigureKind::Viz, &["two_walls", "det", "Q-I-0.5"]).expect("three parts");
        assert_eq!(s, "sim_viz_two_walls_det_Q-I-0.5");
        assert!(matches("sim_viz_{}_{}_{}", &s));
        assert!(stem(FigureKind::Viz, &["two_walls"]).is_err());
        assert!(stem(FigureKind::SigmoidVis, &[]).is_ok_and(|s| s == "sigmoid_vis"));
        assert!(matches("sigmoid_vis", "sigmoid_vis"));
        assert!(!matches("sigmoid_vis", "sigmoid_vis_old"));
        assert!(!matches("sim_orient_boxplot_{}", "sim_orient_boxplot_"));
        assert!(!matches(
            "cont_motion_info_{}_{}",
            "cont_motion_info_rotation"
        ));
        assert!(listing("smoothness").contains("cont_motion_info_*_*.png"));
        for f in SIM_FIGURES {
            assert_eq!(entry(f.kind).pattern, f.pattern);
        }
    }
}
