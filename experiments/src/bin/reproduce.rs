//! `just reproduce`: the whole pipeline, stage by stage, resumable (see
//! [`fif_experiments::pipeline`]).

fn main() -> std::process::ExitCode {
    fif_experiments::pipeline::main()
}
