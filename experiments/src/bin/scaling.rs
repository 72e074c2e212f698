//! How the cost grows with the landmark count and the lattice (see [`fif_experiments::scaling`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::scaling::Scaling>()
}
