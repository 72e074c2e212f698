//! Sec. VI-B "RRT*" (see [`fif_experiments::rrt`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::rrt::Rrt>()
}
