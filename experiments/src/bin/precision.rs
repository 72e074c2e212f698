//! The f32 path against f64 (see [`fif_experiments::precision`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::precision::Precision>()
}
