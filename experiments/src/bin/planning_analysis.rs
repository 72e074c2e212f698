//! Section VI-B's claims and tables under the analysis plan (see
//! [`fif_experiments::planning_analysis`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::planning_analysis::PlanningAnalysis>()
}
