//! Localization of the planned motions (see [`fif_experiments::plan_eval`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::plan_eval::PlanEval>()
}
