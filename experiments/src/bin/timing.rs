//! Table `tb:sim_complexity` (see [`fif_experiments::timing`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::timing::Timing>()
}
