//! The predictive-validity section (issue 28): the experiment's own text (`section.md`, made
//! from its rows), its run line and figures.

use std::path::Path;

use super::run_line;

/// The page's text the predictive experiment writes to its results folder.
pub const SECTION_MD: &str = "section.md";

/// Does the information predict localization?
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from("## Does the information predict localization? (ours, issue 28)\n\n");
    s.push_str(
        "The paper's premise (Sec. V-B): a camera pose with more Fisher information is more likely\n\
         to be localized. Table `tb:rrt_fail_rate` tests it only through planners. Here every view\n\
         plan_eval localized, and an even sample of free space per condition (body positions uniform\n\
         in RRT*'s sampling bounds with the robot radius of clearance, yaw uniform, RRT*'s camera\n\
         mount; rendered and registered against each landmark set's model like the planned views),\n\
         get each map's metric at the view's camera pose on the planners' scale (the value RRT*\n\
         thresholds) and two landmark counts: in the FoV at 1-3 m (the threshold sets' definition),\n\
         and in the FoV and admitted by the maps' selection (view cone, 0.1-30 m, line of sight).\n\
         Beyond the paper, the matchability learned from the SfM tracks gives a third count and a\n\
         GP-det field built with it as the landmark selection (claim C4).\n\
         Intervals: percentile bootstrap over planned runs (within their landmark set) and free poses\n\
         (each with its views in both sets), every predictor of a drawn view with it.\n\
         `just predictive`.\n\n",
    );
    let folder = dir.join("predictive");
    match std::fs::read_to_string(folder.join(SECTION_MD)) {
        Ok(text) => s.push_str(&text),
        Err(_) => s.push_str("_Not run (`just predictive`)._\n\n"),
    }
    s.push_str(
        "Figures: `figures/predictive_roc_<condition>_<population>.png` (ROC curves, one panel per\n\
         landmark set), `figures/predictive_inliers_<condition>_<population>.png` (median inliers\n\
         per decile of each predictor).\n\n",
    );
    s.push_str(&run_line(dir, "predictive"));
    s.push_str("\n\n");
    Ok(s)
}
