//! `just localize-demo` (see [`fif_experiments::localize_demo`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::localize_demo::LocalizeDemo>()
}
