//! The exploration replay of Sec. VI-C (see [`fif_experiments::incremental`]). Not named
//! `incremental`: cargo's `target/<profile>/incremental/` folder takes that name.

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::incremental::Incremental>()
}
