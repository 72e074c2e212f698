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

# --- Simulation experiments (Section VI-A); each writes results/<name>/ and figures/ ---

# Table tb:sim_fim_acc.
accuracy *ARGS:
    cargo run --release -p fif-experiments --bin accuracy -- --config experiments/config/accuracy.toml {{ARGS}}

# Table tb:sim_complexity.
timing *ARGS:
    cargo run --release -p fif-experiments --bin timing -- --config experiments/config/timing.toml {{ARGS}}

# Figs. sim_orient_boxplot and sim_viz.
optimal-views *ARGS:
    cargo run --release -p fif-experiments --bin optimal_views -- --config experiments/config/optimal_views.toml {{ARGS}}

# Fig. cont_motion_info and the smoothness numbers.
smoothness *ARGS:
    cargo run --release -p fif-experiments --bin smoothness -- --config experiments/config/smoothness.toml {{ARGS}}

# Figs. sigmoid_vis, quad_approx_eg, sim_quad_vis, 1st_order_poly, visibility_fits.
visibility-models *ARGS:
    cargo run --release -p fif-experiments --bin visibility_models -- --config experiments/config/visibility_models.toml {{ARGS}}

# Regenerate results/README.md from the summaries.
results-page:
    cargo run --release -p fif-experiments --bin results_page

# Every simulation experiment, then the results page. `--quick` gives the CI-sized run: it overwrites
# results/ and figures/ with CI-sized output (`git checkout results figures` restores the committed full runs).
sim-experiments *ARGS: (accuracy ARGS) (timing ARGS) (optimal-views ARGS) (smoothness ARGS) (visibility-models ARGS) results-page

# Fit the GP hyperparameters for every shipped N_s and overwrite crates/fif-core/data/gp/ (the command that made them).
fit-gp:
    for n in 30 50 70 100 120 150; do cargo run --release --bin fif -- fit-gp --samples $n --landmarks 1000 --seed 0 --out crates/fif-core/data/gp/gp_$n.json; done
