//! The visibility-model figures (see [`fif_experiments::visibility_models`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::visibility_models::VisibilityModels>()
}
