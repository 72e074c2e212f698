//! Does the information predict localization? (see [`fif_experiments::predictive`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::predictive::Predictive>()
}
