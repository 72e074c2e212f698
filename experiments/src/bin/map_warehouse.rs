//! The warehouse map of Sec. VI-B (see [`fif_experiments::map_warehouse`]).

fn main() -> std::process::ExitCode {
    fif_experiments::harness::main::<fif_experiments::map_warehouse::MapWarehouse>()
}
