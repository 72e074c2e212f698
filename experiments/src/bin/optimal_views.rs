//! Figs. `sim_orient_boxplot` and `sim_viz` (see [`fif_experiments::optimal_views`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::optimal_views::OptimalViews>()
}
