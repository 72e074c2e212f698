# fif: Fisher Information Field. `just --list` shows the recipes.

set shell := ["bash", "-euo", "pipefail", "-c"]

# The small default job: simulated paper landmarks -> field -> queries vs the point cloud.
default: demo

# Build the `fif` binary (target/release/fif).
build:
    cargo build --release --bin fif

# Run the default job end to end (writes out/demo/).
demo:
    cargo run --release --bin fif -- demo

# The test suite (the command CI runs).
test:
    cargo test --release --workspace

# Build and query timings of the core in the paper's setting (divan).
bench-core:
    cargo bench -p fif-core

# Formatting and lints.
check:
    cargo fmt --all --check
    cargo clippy --release --workspace --all-targets
