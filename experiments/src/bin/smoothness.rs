//! Fig. `cont_motion_info` and the smoothness numbers (see [`fif_experiments::smoothness`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::smoothness::Smoothness>()
}
