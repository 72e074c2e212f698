//! Sec. VI-B "Trajectory Optimization" (see [`fif_experiments::trajopt`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::trajopt::TrajOpt>()
}
