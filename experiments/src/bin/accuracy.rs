//! Table `tb:sim_fim_acc` (see [`fif_experiments::accuracy`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::accuracy::Accuracy>()
}
